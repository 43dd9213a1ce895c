#include "cdbcm/io/vtk_writer.hpp"

#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "scratch_dir.hpp"

using cdbcm::input_error;
using cdbcm::io::line_frame;
using cdbcm::io::polygon_frame;
using cdbcm::io::pvd_series;
using cdbcm::io::write_vtp;

namespace {

namespace fs = std::filesystem;

using scratch = cdbcm::testing::scratch_dir;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// --- a small XML reader, enough for the files written here ------------------------------------

// Empty when every start tag has its end tag, in order, under a single root after the <?xml?>
// declaration; otherwise what was wrong.
std::string xml_structure_problem(const std::string& doc) {
  if (doc.rfind("<?xml", 0) != 0) return "does not start with <?xml";
  std::vector<std::string> open;
  int roots = 0;
  std::size_t at = doc.find("?>");
  if (at == std::string::npos) return "unterminated declaration";
  at += 2;
  while ((at = doc.find('<', at)) != std::string::npos) {
    const std::size_t close = doc.find('>', at);
    if (close == std::string::npos) return "unterminated tag at " + std::to_string(at);
    const std::string tag = doc.substr(at + 1, close - at - 1);
    if (tag.find('<') != std::string::npos) return "'<' inside a tag at " + std::to_string(at);
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return "unbalanced quotes in <" + tag + ">";
    if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return "unexpected </" + tag.substr(1) + ">";
      open.pop_back();
    } else {
      if (open.empty()) ++roots;
      const std::string name = tag.substr(0, tag.find_first_of(" \n/"));
      if (tag.back() != '/') open.push_back(name);
    }
    at = close + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> is not closed";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return "";
}

// The value of `attribute` in the first start tag `<element ...>` at or after `from`.
std::string attribute(const std::string& doc, const std::string& element, const std::string& name,
                      std::size_t from = 0) {
  const std::size_t start = doc.find("<" + element + " ", from);
  REQUIRE_MESSAGE(start != std::string::npos, "no <" << element << ">");
  const std::size_t end = doc.find('>', start);
  const std::string tag = doc.substr(start, end - start);
  const std::size_t key = tag.find(" " + name + "=\"");
  REQUIRE_MESSAGE(key != std::string::npos, "<" << element << "> has no " << name);
  const std::size_t value = key + name.size() + 3;
  return tag.substr(value, tag.find('"', value) - value);
}

// The text inside the first <DataArray> whose start tag contains `marker`, after `from`.
std::string data_array_text(const std::string& doc, const std::string& marker, std::size_t from = 0) {
  std::size_t start = from;
  while ((start = doc.find("<DataArray", start)) != std::string::npos) {
    const std::size_t end = doc.find('>', start);
    if (doc.substr(start, end - start).find(marker) != std::string::npos) {
      const std::size_t close = doc.find("</DataArray>", end);
      return doc.substr(end + 1, close - end - 1);
    }
    start = end;
  }
  FAIL("no DataArray with " << marker);
  return "";
}

// Every number in the text, read with strtod (what VTK's ASCII reader does).
std::vector<double> numbers(const std::string& text) {
  std::vector<double> values;
  const char* p = text.c_str();
  for (;;) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) break;
    values.push_back(v);
    p = end;
  }
  // Only white space may be left: a stray character would mean a malformed array.
  CHECK(std::string(p).find_first_not_of(" \n") == std::string::npos);
  return values;
}

// Bitwise equality: == would accept 0 for -0.
bool same_bits(double a, double b) {
  return std::signbit(a) == std::signbit(b) && a == b;
}

void check_same_bits(const std::vector<double>& read, const std::vector<double>& written) {
  REQUIRE(read.size() == written.size());
  for (std::size_t k = 0; k < read.size(); ++k) CHECK_MESSAGE(same_bits(read[k], written[k]), "value " << k);
}

// A triangle then a unit square, with values that need all 17 digits (or are extreme).
polygon_frame two_polygons() {
  polygon_frame f;
  f.x = {0.1, 0.1 + 0.2, 1.0 / 3.0, 2.0, 3.0, 3.0, 2.0};
  f.y = {0.0, -0.0, 1e-300, 0.0, 0.0, 1.0, 1.0};
  f.offsets = {3, 7};
  f.scalars = {
      {"pressure", {0.1, 2.0 / 3.0}},
      {"extremes", {std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::max()}}};
  f.vectors = {{"velocity", {{0.1, -0.7, 0.0}, {1e-17, 123456789.123456789, 0.0}}}};
  return f;
}

line_frame two_lines() {
  line_frame f;
  f.x0 = {0.0, 1.0 / 7.0};
  f.y0 = {0.5, -2.0};
  f.x1 = {1.0, 2.5e-8};
  f.y1 = {0.5, 3.0};
  f.scalars = {{"normal_impulse", {0.25, 1.0 / 9.0}}, {"tangent_impulse", {-0.125, 0.0}}};
  return f;
}

// Checks that `write` throws input_error for field `field`, with the field and every piece of
// `mentions` in what(), and that nothing was written.
void check_rejected(const fs::path& file, const std::function<void()>& write, const std::string& field,
                    const std::vector<std::string>& mentions = {}) {
  CAPTURE(field);
  try {
    write();
    FAIL("accepted");
  } catch (const input_error& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(e.field() == field);
    CHECK(what.find(field) != std::string::npos);
    for (const auto& m : mentions) CHECK_MESSAGE(what.find(m) != std::string::npos, "mentions " << m);
  }
  CHECK_FALSE(fs::exists(file));
}

}  // namespace

TEST_CASE("a polygon frame is well-formed PolyData with the counts, cells and points written") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path file = dir.path / "bodies.vtp";
  const polygon_frame frame = two_polygons();
  write_vtp(file, frame);
  const std::string doc = slurp(file);
  CHECK(xml_structure_problem(doc) == "");
  CHECK(attribute(doc, "VTKFile", "type") == "PolyData");
  CHECK(attribute(doc, "VTKFile", "version") == "0.1");
  CHECK(attribute(doc, "VTKFile", "byte_order") == "LittleEndian");
  CHECK(attribute(doc, "Piece", "NumberOfPoints") == "7");
  CHECK(attribute(doc, "Piece", "NumberOfPolys") == "2");
  CHECK(attribute(doc, "Piece", "NumberOfLines") == "0");
  CHECK(attribute(doc, "CellData", "Scalars") == "pressure");
  CHECK(attribute(doc, "CellData", "Vectors") == "velocity");

  const std::size_t polys = doc.find("<Polys>");
  REQUIRE(polys != std::string::npos);
  CHECK(doc.find("<Lines>") == std::string::npos);
  CHECK(numbers(data_array_text(doc, "Name=\"connectivity\"", polys)) ==
        std::vector<double>{0, 1, 2, 3, 4, 5, 6});
  CHECK(numbers(data_array_text(doc, "Name=\"offsets\"", polys)) == std::vector<double>{3, 7});

  const std::size_t points = doc.find("<Points>");
  REQUIRE(points != std::string::npos);
  CHECK(attribute(doc, "DataArray", "NumberOfComponents", points) == "3");
  CHECK(attribute(doc, "DataArray", "type", points) == "Float64");
  std::vector<double> expected_points;
  for (std::size_t i = 0; i < frame.x.size(); ++i)
    expected_points.insert(expected_points.end(), {frame.x[i], frame.y[i], 0.0});
  check_same_bits(numbers(data_array_text(doc, "NumberOfComponents=\"3\"", points)), expected_points);
}

TEST_CASE("cell data of a polygon frame round-trips bitwise through strtod") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path file = dir.path / "bodies.vtp";
  const polygon_frame frame = two_polygons();
  write_vtp(file, frame);
  const std::string doc = slurp(file);
  const std::size_t cell_data = doc.find("<CellData");
  REQUIRE(cell_data != std::string::npos);
  for (const auto& scalar : frame.scalars) {
    // Not a structured binding: Clang 14 cannot capture one in CAPTURE's lambda.
    const auto& name = scalar.first;
    const auto& values = scalar.second;
    CAPTURE(name);
    check_same_bits(numbers(data_array_text(doc, "Name=\"" + name + "\"", cell_data)), values);
  }
  CHECK(attribute(doc, "DataArray type=\"Float64\" Name=\"velocity\"", "NumberOfComponents") == "3");
  std::vector<double> velocity;
  for (const auto& v : frame.vectors[0].second) velocity.insert(velocity.end(), v.begin(), v.end());
  check_same_bits(numbers(data_array_text(doc, "Name=\"velocity\"", cell_data)), velocity);
}

TEST_CASE("a line frame is well-formed PolyData with one two-point line per entry") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path file = dir.path / "contacts.vtp";
  const line_frame frame = two_lines();
  write_vtp(file, frame);
  const std::string doc = slurp(file);
  CHECK(xml_structure_problem(doc) == "");
  CHECK(attribute(doc, "Piece", "NumberOfPoints") == "4");
  CHECK(attribute(doc, "Piece", "NumberOfLines") == "2");
  CHECK(attribute(doc, "Piece", "NumberOfPolys") == "0");
  CHECK(attribute(doc, "CellData", "Scalars") == "normal_impulse");
  CHECK(doc.find("Vectors=") == std::string::npos);
  const std::size_t lines = doc.find("<Lines>");
  REQUIRE(lines != std::string::npos);
  CHECK(doc.find("<Polys>") == std::string::npos);
  CHECK(numbers(data_array_text(doc, "Name=\"connectivity\"", lines)) == std::vector<double>{0, 1, 2, 3});
  CHECK(numbers(data_array_text(doc, "Name=\"offsets\"", lines)) == std::vector<double>{2, 4});
  check_same_bits(numbers(data_array_text(doc, "NumberOfComponents=\"3\"", doc.find("<Points>"))),
                  {frame.x0[0], frame.y0[0], 0, frame.x1[0], frame.y1[0], 0,  //
                   frame.x0[1], frame.y0[1], 0, frame.x1[1], frame.y1[1], 0});
  for (const auto& scalar : frame.scalars) {
    // Not a structured binding: Clang 14 cannot capture one in CAPTURE's lambda.
    const auto& name = scalar.first;
    const auto& values = scalar.second;
    CAPTURE(name);
    check_same_bits(numbers(data_array_text(doc, "Name=\"" + name + "\"")), values);
  }
}

TEST_CASE("frames without cells (a step without contacts) are valid files") {
  scratch dir("cdbcm_vtk_writer");
  line_frame no_contacts;
  no_contacts.scalars = {{"normal_impulse", {}}};
  write_vtp(dir.path / "contacts.vtp", no_contacts);
  const std::string lines = slurp(dir.path / "contacts.vtp");
  CHECK(xml_structure_problem(lines) == "");
  CHECK(attribute(lines, "Piece", "NumberOfPoints") == "0");
  CHECK(attribute(lines, "Piece", "NumberOfLines") == "0");
  CHECK(numbers(data_array_text(lines, "Name=\"normal_impulse\"")).empty());

  write_vtp(dir.path / "bodies.vtp", polygon_frame{});
  const std::string polys = slurp(dir.path / "bodies.vtp");
  CHECK(xml_structure_problem(polys) == "");
  CHECK(attribute(polys, "Piece", "NumberOfPolys") == "0");
}

TEST_CASE("field names are escaped for XML") {
  scratch dir("cdbcm_vtk_writer");
  polygon_frame frame = two_polygons();
  frame.scalars[0].first = "a<b & \"c\"";
  write_vtp(dir.path / "bodies.vtp", frame);
  const std::string doc = slurp(dir.path / "bodies.vtp");
  CHECK(xml_structure_problem(doc) == "");
  CHECK(attribute(doc, "CellData", "Scalars") == "a&lt;b &amp; &quot;c&quot;");
  check_same_bits(numbers(data_array_text(doc, "Name=\"a&lt;b &amp; &quot;c&quot;\"")),
                  frame.scalars[0].second);
}

TEST_CASE("every inconsistent polygon frame is rejected naming the field, and nothing is written") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path file = dir.path / "bodies.vtp";
  const auto rejects = [&](const std::function<void(polygon_frame&)>& spoil, const std::string& field,
                           const std::vector<std::string>& mentions = {}) {
    polygon_frame frame = two_polygons();
    spoil(frame);
    CHECK_THROWS_AS(frame.validate(), input_error);
    check_rejected(
        file, [&] { write_vtp(file, frame); }, field, mentions);
  };
  rejects([](polygon_frame& f) { f.y.pop_back(); }, "polygon_frame.y", {"6", "7"});
  rejects([](polygon_frame& f) { f.offsets = {3, 3, 7}; }, "polygon_frame.offsets[1]", {"previous offset 3"});
  rejects([](polygon_frame& f) { f.offsets = {4, 3}; }, "polygon_frame.offsets[1]");
  rejects([](polygon_frame& f) { f.offsets = {2, 7}; }, "polygon_frame.offsets[0]", {"2 vertices"});
  rejects([](polygon_frame& f) { f.offsets = {3, 5}; }, "polygon_frame.offsets[1]", {"2 vertices"});
  rejects([](polygon_frame& f) { f.offsets = {3, 6}; }, "polygon_frame.offsets", {"6", "7 vertices"});
  rejects(
      [](polygon_frame& f) {
        f.offsets.clear();
        f.scalars.clear();
        f.vectors.clear();
      },
      "polygon_frame.offsets", {"7"});
  rejects([](polygon_frame& f) { f.scalars[0].second.push_back(1.0); }, "polygon_frame.scalars[\"pressure\"]",
          {"3 values", "2"});
  rejects([](polygon_frame& f) { f.vectors[0].second.pop_back(); }, "polygon_frame.vectors[\"velocity\"]",
          {"1 values", "2"});
  rejects([](polygon_frame& f) { f.scalars[1].first.clear(); }, "polygon_frame.scalars[1]", {"empty name"});
  rejects([](polygon_frame& f) { f.vectors[0].first = "pressure"; }, "polygon_frame.vectors[\"pressure\"]");
  rejects([](polygon_frame& f) { f.scalars[1].first = "pressure"; }, "polygon_frame.scalars[\"pressure\"]");
}

TEST_CASE("non-finite numbers in a polygon frame are rejected with their index") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path file = dir.path / "bodies.vtp";
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  const auto rejects = [&](const std::function<void(polygon_frame&)>& spoil, const std::string& field) {
    polygon_frame frame = two_polygons();
    spoil(frame);
    check_rejected(file, [&] { write_vtp(file, frame); }, field, {"finite"});
  };
  rejects([&](polygon_frame& f) { f.x[4] = nan; }, "polygon_frame.x[4]");
  rejects([&](polygon_frame& f) { f.y[0] = -inf; }, "polygon_frame.y[0]");
  rejects([&](polygon_frame& f) { f.scalars[0].second[1] = inf; }, "polygon_frame.scalars[\"pressure\"][1]");
  rejects([&](polygon_frame& f) { f.vectors[0].second[0][2] = nan; },
          "polygon_frame.vectors[\"velocity\"][0][2]");
}

TEST_CASE("every inconsistent or non-finite line frame is rejected naming the field") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path file = dir.path / "contacts.vtp";
  const auto rejects = [&](const std::function<void(line_frame&)>& spoil, const std::string& field,
                           const std::vector<std::string>& mentions = {}) {
    line_frame frame = two_lines();
    spoil(frame);
    check_rejected(
        file, [&] { write_vtp(file, frame); }, field, mentions);
  };
  rejects([](line_frame& f) { f.y0.pop_back(); }, "line_frame.y0", {"1 values", "2"});
  rejects([](line_frame& f) { f.x1.push_back(0); }, "line_frame.x1", {"3 values", "2"});
  rejects([](line_frame& f) { f.y1.clear(); }, "line_frame.y1");
  rejects([](line_frame& f) { f.scalars[0].second.pop_back(); }, "line_frame.scalars[\"normal_impulse\"]",
          {"1 values", "one per line: 2"});
  rejects([](line_frame& f) { f.vectors = {{"normal", {{1, 0, 0}}}}; }, "line_frame.vectors[\"normal\"]");
  rejects([](line_frame& f) { f.scalars[1].first = "normal_impulse"; },
          "line_frame.scalars[\"normal_impulse\"]");
  rejects([](line_frame& f) { f.x0[1] = std::nan(""); }, "line_frame.x0[1]", {"finite"});
  rejects([](line_frame& f) { f.y1[0] = std::numeric_limits<double>::infinity(); }, "line_frame.y1[0]",
          {"finite"});
  rejects([](line_frame& f) { f.scalars[0].second[0] = std::nan(""); },
          "line_frame.scalars[\"normal_impulse\"][0]", {"finite"});
}

TEST_CASE("a rejected frame leaves the previous file of that name untouched") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path file = dir.path / "bodies.vtp";
  write_vtp(file, two_polygons());
  const std::string before = slurp(file);
  polygon_frame bad = two_polygons();
  bad.x[0] = std::nan("");
  CHECK_THROWS_AS(write_vtp(file, bad), input_error);
  CHECK(slurp(file) == before);
}

namespace {

struct dataset {
  std::string timestep, part, file;
  bool operator==(const dataset&) const = default;
};

std::vector<dataset> datasets(const std::string& doc) {
  std::vector<dataset> out;
  for (std::size_t at = 0; (at = doc.find("<DataSet ", at)) != std::string::npos; ++at) {
    CHECK(attribute(doc, "DataSet", "group", at) == "");
    out.push_back({attribute(doc, "DataSet", "timestep", at), attribute(doc, "DataSet", "part", at),
                   attribute(doc, "DataSet", "file", at)});
  }
  return out;
}

std::size_t occurrences(const std::string& doc, const std::string& text) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = doc.find(text, at)) != std::string::npos; at += text.size()) ++n;
  return n;
}

}  // namespace

TEST_CASE("the pvd lists every step and part in order and is valid after each add") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path pvd = dir.path / "run.pvd";
  pvd_series series(pvd);
  CHECK_FALSE(fs::exists(pvd));
  std::vector<dataset> expected;
  const std::vector<double> times = {0.0, 0.1, 0.1 + 0.2, 2.5};
  for (std::size_t step = 0; step < times.size(); ++step) {
    const std::string stem = "frames/step_" + std::to_string(step);
    series.add(times[step], stem + "_bodies.vtp");
    series.add(times[step], fs::path(stem + "_contacts.vtp"), 1);
    expected.push_back({"", "0", stem + "_bodies.vtp"});
    expected.push_back({"", "1", stem + "_contacts.vtp"});

    const std::string doc = slurp(pvd);
    CAPTURE(doc);
    CHECK(xml_structure_problem(doc) == "");
    CHECK(doc.rfind("<?xml", 0) == 0);
    CHECK(attribute(doc, "VTKFile", "type") == "Collection");
    CHECK(occurrences(doc, "<Collection>") == 1);
    CHECK(occurrences(doc, "</Collection>") == 1);
    const std::vector<dataset> listed = datasets(doc);
    REQUIRE(listed.size() == 2 * (step + 1));
    for (std::size_t k = 0; k < listed.size(); ++k) {
      CHECK(listed[k].part == expected[k].part);
      CHECK(listed[k].file == expected[k].file);
      // Time stamps read back exactly, in order.
      CHECK(std::strtod(listed[k].timestep.c_str(), nullptr) == times[k / 2]);
    }
  }
  CHECK(series.size() == 8);
  CHECK(series.file() == pvd);
}

TEST_CASE("pvd_series rejects bad entries, keeps the file unchanged, and rolls back a failed write") {
  scratch dir("cdbcm_vtk_writer");
  const fs::path pvd = dir.path / "run.pvd";
  pvd_series series(pvd);
  series.add(1.0, "a.vtp");
  const std::string before = slurp(pvd);
  const auto rejects = [&](const std::function<void()>& add, const std::string& field) {
    CAPTURE(field);
    try {
      add();
      FAIL("accepted");
    } catch (const input_error& e) {
      CHECK(e.field() == field);
      CHECK(std::string(e.what()).find(field) != std::string::npos);
    }
    CHECK(series.size() == 1);
    CHECK(slurp(pvd) == before);
  };
  rejects([&] { series.add(0.5, "b.vtp"); }, "pvd_series.time");
  rejects([&] { series.add(std::nan(""), "b.vtp"); }, "pvd_series.time");
  rejects([&] { series.add(std::numeric_limits<double>::infinity(), "b.vtp"); }, "pvd_series.time");
  rejects([&] { series.add(1.0, "b.vtp"); }, "pvd_series.part");
  rejects([&] { series.add(2.0, ""); }, "pvd_series.file");
  series.add(1.0, "b.vtp", 1);  // another part of the same step is fine
  CHECK(series.size() == 2);

  CHECK_THROWS_AS(pvd_series(dir.path / ""), input_error);

  pvd_series elsewhere(dir.path / "missing" / "run.pvd");
  CHECK_THROWS_AS(elsewhere.add(0.0, "a.vtp"), input_error);
  CHECK(elsewhere.size() == 0);
}

TEST_CASE("file names in the pvd are escaped for XML and use forward slashes") {
  scratch dir("cdbcm_vtk_writer");
  pvd_series series(dir.path / "run.pvd");
  series.add(0.0, fs::path("out") / "a&b.vtp");
  const std::string doc = slurp(dir.path / "run.pvd");
  CHECK(xml_structure_problem(doc) == "");
  CHECK(attribute(doc, "DataSet", "file") == "out/a&amp;b.vtp");
}
