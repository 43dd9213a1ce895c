#include "cdbcm-mill/config_file.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

using cdbcm::input_error;
using cdbcm::mill::mill_config;
using cdbcm::mill_app::apply_override;
using cdbcm::mill_app::load_config;
using cdbcm::mill_app::to_json;

namespace {

bool contains(const std::string& text, std::string_view part) {
  return text.find(part) != std::string::npos;
}

/// A file under the system temp directory, removed when the test ends.
class temp_file {
 public:
  explicit temp_file(const std::string& text) {
    static std::atomic<int> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() /
            ("cdbcm_mill_config_" + std::to_string(stamp) + "_" + std::to_string(counter++) + ".json");
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~temp_file() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  temp_file(const temp_file&) = delete;
  temp_file& operator=(const temp_file&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct caught {
  std::string field;
  std::string what;
};

template <class F>
caught catch_input_error(F&& f) {
  try {
    f();
  } catch (const input_error& e) {
    return {e.field(), e.what()};
  }
  return {"(no throw)", ""};
}

caught load_error(const std::string& text) {
  const temp_file f(text);
  return catch_input_error([&] { (void)load_config(f.path(), mill_config{}); });
}

caught override_error(std::string_view arg) {
  mill_config c;
  return catch_input_error([&] { apply_override(c, arg); });
}

}  // namespace

TEST_CASE("a file sets the keys it has and keeps the base for the others") {
  const temp_file f(R"({"drum": {"rpm": 40}, "balls": {"count": 20, "diameter": 0.01}, "seed": 7})");
  const mill_config base = cdbcm::mill::preset("ball_number_50");
  const mill_config c = load_config(f.path(), base);
  CHECK(c.drum.rpm == 40);
  CHECK(c.balls.count == 20);
  CHECK(c.balls.diameter == 0.01);
  CHECK(c.seed == 7);
  mill_config expected = base;
  expected.drum.rpm = 40;
  expected.balls.count = 20;
  expected.balls.diameter = 0.01;
  expected.seed = 7;
  CHECK(c == expected);
  // an empty object is the base
  const temp_file empty("{}");
  CHECK(load_config(empty.path(), base) == base);
}

TEST_CASE("missing file") {
  const auto missing = std::filesystem::temp_directory_path() / "cdbcm_mill_no_such_config.json";
  const auto e = catch_input_error([&] { (void)load_config(missing, mill_config{}); });
  CHECK(e.field == "config");
  CHECK(contains(e.what, "cannot open '" + missing.string() + "'"));
}

TEST_CASE("malformed JSON gives the byte position") {
  // A comma is missing after 40: the parser reports the end of the unexpected token "x", byte 23.
  const std::string text = R"({"drum": {"rpm": 40 "x": true}})";
  const auto e = load_error(text);
  CHECK(e.field == "config");
  CHECK(contains(e.what, "not valid JSON at byte "));
  CHECK(contains(e.what, "byte 23"));
  CHECK(contains(load_error("").what, "not valid JSON"));
  CHECK(load_error("[1, 2]").field == "config");  // valid JSON, but not an object
}

TEST_CASE("unknown keys name the dotted key and the valid keys of the group") {
  auto e = load_error(R"({"drum": {"rmp": 40}})");
  CHECK(e.field == "drum.rmp");
  CHECK(contains(e.what, "valid keys of drum: diameter, rpm, revolutions, wall_mu"));
  e = load_error(R"({"balls": {"number": 3}})");
  CHECK(e.field == "balls.number");
  CHECK(contains(e.what, "diameter, count, ball_to_powder_ratio, density, sides"));
  e = load_error(R"({"drums": {}})");
  CHECK(e.field == "drums");
  CHECK(contains(e.what, "drum, powder, material, balls, numerics, output, seed"));
}

TEST_CASE("wrong types name the key, the expected type and what was found") {
  auto e = load_error(R"({"drum": {"rpm": "fast"}})");
  CHECK(e.field == "drum.rpm");
  CHECK(contains(e.what, "expected a number, got a string (\"fast\")"));
  e = load_error(R"({"balls": {"count": 2.5}})");
  CHECK(e.field == "balls.count");
  CHECK(contains(e.what, "expected an integer, got a floating-point number (2.5)"));
  e = load_error(R"({"output": {"samples": true}})");
  CHECK(e.field == "output.samples");
  CHECK(contains(e.what, "got a boolean (true)"));
  e = load_error(R"({"seed": -3})");
  CHECK(e.field == "seed");
  CHECK(contains(e.what, "expected a non-negative integer, got an integer (-3)"));
  e = load_error(R"({"balls": {"count": 3000000000}})");
  CHECK(e.field == "balls.count");
  CHECK(contains(e.what, "fits in int"));
  e = load_error(R"({"drum": 0.15})");
  CHECK(e.field == "drum");
  CHECK(contains(e.what, "expected an object"));
  e = load_error(R"({"material": {"mu": [0.4]}})");
  CHECK(e.field == "material.mu");
  CHECK(contains(e.what, "got an array"));
  e = load_error(R"({"seed": {}})");
  CHECK(e.field == "seed");
  e = load_error(R"({"material": {"mu": null}})");
  CHECK(contains(e.what, "got null"));
  // an integral floating-point value is an integer
  const temp_file f(R"({"output": {"samples": 1e3}, "balls": {"count": 20.0}})");
  const auto c = load_config(f.path(), mill_config{});
  CHECK(c.output.samples == 1000);
  CHECK(c.balls.count == 20);
}

TEST_CASE("out of range values are caught by validate after loading") {
  auto e = load_error(R"({"material": {"alpha": 1.5}})");
  CHECK(e.field == "material.alpha");
  CHECK(contains(e.what, "1.5"));
  e = load_error(R"({"powder": {"d_min": 0.004}})");
  CHECK(e.field == "powder.d_min");
  CHECK(contains(e.what, "0.004 > powder.d_max 0.003"));
  e = load_error(R"({"balls": {"count": 100}})");
  CHECK(e.field == "filling_degree");
}

TEST_CASE("--set overrides") {
  mill_config c;
  apply_override(c, "drum.rpm=40");
  apply_override(c, "seed=7");
  apply_override(c, "material.alpha=0.3");
  apply_override(c, "balls.count=-1");
  CHECK(c.drum.rpm == 40);
  CHECK(c.seed == 7);
  CHECK(c.material.alpha == 0.3);
  CHECK(c.balls.count == -1);
  CHECK_NOTHROW(c.validate());
  // a later --set wins
  apply_override(c, "drum.rpm=45.5");
  CHECK(c.drum.rpm == 45.5);
}

TEST_CASE("bad --set syntax, unknown keys and wrong types") {
  auto e = override_error("drum.rpm");
  CHECK(e.field == "--set");
  CHECK(contains(e.what, "expected group.key=value, got 'drum.rpm'"));
  e = override_error("=40");
  CHECK(e.field == "--set");
  e = override_error("drum.rpm=");
  CHECK(e.field == "drum.rpm");
  CHECK(contains(e.what, "needs a value"));
  // A bare word is read as a string, which a number key rejects naming both.
  e = override_error("drum.rpm=fast");
  CHECK(e.field == "drum.rpm");
  CHECK(contains(e.what, "expected a number, got a string (\"fast\")"));
  e = override_error("drum.rpm=\"fast\"");
  CHECK(e.field == "drum.rpm");
  CHECK(contains(e.what, "expected a number, got a string"));
  e = override_error("drum.rpm=[40]");
  CHECK(e.field == "drum.rpm");
  CHECK(contains(e.what, "must be a scalar"));
  e = override_error("drum.speed=40");
  CHECK(e.field == "drum.speed");
  CHECK(contains(e.what, "valid keys of drum"));
  e = override_error("rpm=40");
  CHECK(e.field == "rpm");
  CHECK(contains(e.what, "valid top-level keys"));
  e = override_error("drum=40");
  CHECK(e.field == "drum");
  CHECK(contains(e.what, "is a group"));
  e = override_error("numerics.max_iterations=10.5");
  CHECK(e.field == "numerics.max_iterations");
  CHECK(contains(e.what, "expected an integer"));
  e = override_error("seed=1.5");
  CHECK(e.field == "seed");
}

TEST_CASE("an unknown group lists the top-level keys, not the empty keys of the group") {
  // issue 17: `--set nosuch.key=1` said "valid keys of nosuch:" and nothing after it.
  const auto e = override_error("nosuch.key=1");
  CHECK(e.field == "nosuch.key");
  CHECK(contains(e.what, "no group 'nosuch'"));
  CHECK(contains(e.what, "valid top-level keys: drum, powder, material, balls, numerics, output, seed"));
  CHECK(!contains(e.what, "valid keys of nosuch"));
  // A file with the misspelt group as an object says the same.
  const auto f = load_error(R"({"nosuch": {"key": 1}})");
  CHECK(f.field == "nosuch");
  CHECK(contains(f.what, "valid top-level keys"));
}

TEST_CASE("--set values: JSON scalars, and a bare word as a string") {
  using cdbcm::mill_app::override_value;
  CHECK(override_value("k", "40") == nlohmann::json(40));
  CHECK(override_value("k", "0.3") == nlohmann::json(0.3));
  CHECK(override_value("k", "true") == nlohmann::json(true));
  CHECK(override_value("k", "rigid") == nlohmann::json("rigid"));      // unquoted string
  CHECK(override_value("k", "\"rigid\"") == nlohmann::json("rigid"));  // JSON-quoted string
  CHECK(override_value("k", "\"40\"") == nlohmann::json("40"));        // a quoted number stays text
  CHECK(override_value("k", "a b=c") == nlohmann::json("a b=c"));
  // A string key takes a string and names the key when given another type.
  std::string member;
  cdbcm::mill_app::detail::assign("numerics.fragments", member,
                                  override_value("numerics.fragments", "rigid"));
  CHECK(member == "rigid");
  try {
    cdbcm::mill_app::detail::assign("numerics.fragments", member, override_value("numerics.fragments", "3"));
    FAIL("a number was taken by a string key");
  } catch (const cdbcm::input_error& err) {
    CHECK(contains(err.what(), "numerics.fragments"));
    CHECK(contains(err.what(), "expected a string, got an integer (3)"));
  }
}

TEST_CASE("to_json has every key, and a written config reads back equal") {
  for (const auto name : cdbcm::mill::preset_names()) {
    CAPTURE(name);
    mill_config c = cdbcm::mill::preset(name);
    c.seed = 0xFEDCBA9876543210ull;  // beyond int64: the seed must stay exact
    c.material.alpha = 0.1 + 0.2;    // not a short decimal
    const auto j = to_json(c);
    int keys = 0;
    for (const auto& [group, value] : j.items())
      keys += value.is_object() ? static_cast<int>(value.size()) : 1;
    CHECK(keys == 48);
    CHECK(j["material"].contains("drift_correction"));
    CHECK(j["material"]["drift_stage"] == "position");
    const temp_file f(j.dump(2));
    CHECK(load_config(f.path(), mill_config{}) == c);
  }
}

TEST_CASE("to_json of the derived numbers") {
  const auto d = cdbcm::mill::derive(mill_config{});
  const auto j = to_json(d);
  for (const char* key :
       {"particles_expected", "cells_expected", "powder_area", "ball_area", "ball_to_powder_ratio",
        "filling_degree", "froude_number", "d0_number_mean", "d0_area_weighted", "drum_to_ball_diameter",
        "ball_to_d0", "table2_vb_vp_column", "table2_U", "balls"}) {
    CAPTURE(key);
    CHECK(j.contains(key));
  }
  CHECK(j["balls"].get<int>() == 35);
  CHECK(j["froude_number"].get<double>() == d.froude_number);
  // without balls U is infinite, which JSON writes as null
  mill_config no_balls;
  no_balls.balls.count = 0;
  CHECK(to_json(cdbcm::mill::derive(no_balls))["table2_U"].is_null());
}
