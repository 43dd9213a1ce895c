#pragma once
// Frames for ParaView: VTK XML PolyData files (.vtp) of polygons (the bodies) or of line
// segments (the contacts), and the .pvd collection that orders them in time.
//
// The files are ASCII (version 0.1, LittleEndian as VTK's own writer declares), with every
// number printed by std::to_chars in its shortest form that reads back to the same double,
// so a frame is an exact record of the state and not only a picture. One value per cell:
// per polygon or per line. Points are 3D with z = 0, as VTK has no 2D points.
//
// Every file goes through write_file_atomically, so ParaView watching a running simulation,
// or a run killed midway, never meets a half-written frame or collection. The .pvd is
// rewritten whole after each add (its size grows with the number of frames, which stays small
// next to the frames themselves).
//
// A frame is validated before anything is written; a bad one raises cdbcm::input_error naming
// the field (for example `polygon_frame.offsets[2]` or `line_frame.scalars["normal_impulse"]`)
// and the sizes or the value found.

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/io/atomic_file.hpp"

namespace cdbcm::io {

/// A named cell field with one value per polygon (or line); ParaView lists it by its name.
using scalar_field = std::pair<std::string, std::vector<double>>;
/// A named cell field with one 3-vector per polygon (or line); use z = 0 for 2D vectors.
using vector_field = std::pair<std::string, std::vector<std::array<double, 3>>>;

/// Polygons as flat arrays, in VTK's own layout: the vertices of every polygon one after the
/// other in (x, y), and offsets[k] the end of polygon k in them (polygon k is the vertices
/// offsets[k - 1] .. offsets[k] - 1, with offsets[-1] = 0).
struct polygon_frame {
  std::vector<double> x;               ///< vertex x coordinates, polygon after polygon (m)
  std::vector<double> y;               ///< vertex y coordinates (m)
  std::vector<std::uint32_t> offsets;  ///< end of each polygon's vertices in x and y
  std::vector<scalar_field> scalars;   ///< cell fields, one value per polygon
  std::vector<vector_field> vectors;   ///< cell fields, one 3-vector per polygon

  /// Number of polygons.
  std::size_t polygon_count() const noexcept { return offsets.size(); }
  /// Throws input_error unless the arrays describe polygons of >= 3 vertices with one value
  /// of each field per polygon, all finite, and every field named once.
  void validate() const;
};

/// Line segments, one per contact for example: line k runs from (x0[k], y0[k]) to
/// (x1[k], y1[k]). A frame without lines is valid (a step without contacts).
struct line_frame {
  std::vector<double> x0;             ///< start x of each line (m)
  std::vector<double> y0;             ///< start y (m)
  std::vector<double> x1;             ///< end x (m)
  std::vector<double> y1;             ///< end y (m)
  std::vector<scalar_field> scalars;  ///< cell fields, one value per line
  std::vector<vector_field> vectors;  ///< cell fields, one 3-vector per line

  /// Number of lines.
  std::size_t line_count() const noexcept { return x0.size(); }
  /// Throws input_error unless the four coordinate arrays have one finite value per line and
  /// every field one finite value per line under a name of its own.
  void validate() const;
};

namespace detail {

inline std::string count_text(std::size_t n) {
  return std::to_string(n);
}

inline std::string field_name(std::string_view frame, std::string_view member, const std::string& name) {
  return std::string(frame) + "." + std::string(member) + "[\"" + name + "\"]";
}

// The per-element check is the cheap isfinite; the field name is built only for the message.
inline void require_all_finite(const std::string& field, const std::vector<double>& values) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k])) require_finite(field + "[" + count_text(k) + "]", values[k]);
}

inline void validate_fields(std::string_view frame, std::string_view cells, std::size_t cell_count,
                            const std::vector<scalar_field>& scalars,
                            const std::vector<vector_field>& vectors) {
  std::vector<std::string_view> seen;
  const auto check_name = [&](std::string_view member, std::size_t index, const std::string& name) {
    if (name.empty())
      throw input_error(std::string(frame) + "." + std::string(member) + "[" + count_text(index) + "]",
                        "the field has an empty name; ParaView lists fields by name");
    for (const auto other : seen)
      if (other == name)
        throw input_error(field_name(frame, member, name),
                          "the name is used by an earlier field; each field needs its own");
    seen.push_back(name);
  };
  const auto check_size = [&](std::string_view member, const std::string& name, std::size_t size) {
    if (size != cell_count)
      throw input_error(field_name(frame, member, name),
                        "has " + count_text(size) + " values, expected one per " + std::string(cells) + ": " +
                            count_text(cell_count));
  };
  for (std::size_t f = 0; f < scalars.size(); ++f) {
    const auto& [name, values] = scalars[f];
    check_name("scalars", f, name);
    check_size("scalars", name, values.size());
    require_all_finite(field_name(frame, "scalars", name), values);
  }
  for (std::size_t f = 0; f < vectors.size(); ++f) {
    const auto& [name, values] = vectors[f];
    check_name("vectors", f, name);
    check_size("vectors", name, values.size());
    for (std::size_t k = 0; k < values.size(); ++k)
      for (std::size_t c = 0; c < 3; ++c)
        if (!std::isfinite(values[k][c]))
          require_finite(
              field_name(frame, "vectors", name) + "[" + count_text(k) + "][" + count_text(c) + "]",
              values[k][c]);
  }
}

inline void require_same_size(std::string_view field, std::size_t size, std::string_view reference,
                              std::size_t reference_size, std::string_view why) {
  if (size != reference_size)
    throw input_error(std::string(field), "has " + count_text(size) + " values but " +
                                              std::string(reference) + " has " + count_text(reference_size) +
                                              "; " + std::string(why));
}

// XML attribute text: a field or file name may hold any character.
inline std::string xml_escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Shortest text that reads back (strtod, VTK's reader) to the same double.
inline void put_number(std::ostream& out, double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  out.write(text, result.ptr - text);
}

inline void put_number(std::ostream& out, std::uint64_t value) {
  char text[24];
  const auto result = std::to_chars(text, text + sizeof text, value);
  out.write(text, result.ptr - text);
}

inline void begin_piece(std::ostream& out, std::size_t points, std::size_t lines, std::size_t polys) {
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <PolyData>\n"
         "    <Piece NumberOfPoints=\""
      << points << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << lines
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << polys << "\">\n";
}

inline void end_piece(std::ostream& out) {
  out << "    </Piece>\n"
         "  </PolyData>\n"
         "</VTKFile>\n";
}

inline void write_cell_data(std::ostream& out, const std::vector<scalar_field>& scalars,
                            const std::vector<vector_field>& vectors) {
  out << "      <CellData";
  // The first field of each kind is the active one ParaView colours by at first.
  if (!scalars.empty()) out << " Scalars=\"" << xml_escaped(scalars.front().first) << '"';
  if (!vectors.empty()) out << " Vectors=\"" << xml_escaped(vectors.front().first) << '"';
  out << ">\n";
  for (const auto& [name, values] : scalars) {
    out << "        <DataArray type=\"Float64\" Name=\"" << xml_escaped(name) << "\" format=\"ascii\">\n";
    for (const double v : values) {
      out << "          ";
      put_number(out, v);
      out << '\n';
    }
    out << "        </DataArray>\n";
  }
  for (const auto& [name, values] : vectors) {
    out << "        <DataArray type=\"Float64\" Name=\"" << xml_escaped(name)
        << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& v : values) {
      out << "          ";
      put_number(out, v[0]);
      out << ' ';
      put_number(out, v[1]);
      out << ' ';
      put_number(out, v[2]);
      out << '\n';
    }
    out << "        </DataArray>\n";
  }
  out << "      </CellData>\n";
}

inline void begin_points(std::ostream& out) {
  out << "      <Points>\n"
         "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
}

inline void put_point(std::ostream& out, double x, double y) {
  out << "          ";
  put_number(out, x);
  out << ' ';
  put_number(out, y);
  out << " 0\n";
}

inline void end_points(std::ostream& out) {
  out << "        </DataArray>\n"
         "      </Points>\n";
}

// Cell k uses points offsets[k - 1] .. offsets[k] - 1 (points are stored cell after cell), so
// the connectivity is 0 .. n - 1, printed one cell per line.
template <class EndOffset>
void write_cells(std::ostream& out, std::string_view element, std::size_t cells, EndOffset end_offset) {
  out << "      <" << element << ">\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  std::uint64_t begin = 0;
  for (std::size_t k = 0; k < cells; ++k) {
    const std::uint64_t end = end_offset(k);
    out << "          ";
    for (std::uint64_t i = begin; i < end; ++i) {
      if (i != begin) out << ' ';
      put_number(out, i);
    }
    out << '\n';
    begin = end;
  }
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < cells; ++k) {
    out << "          ";
    put_number(out, static_cast<std::uint64_t>(end_offset(k)));
    out << '\n';
  }
  out << "        </DataArray>\n"
      << "      </" << element << ">\n";
}

}  // namespace detail

inline void polygon_frame::validate() const {
  detail::require_same_size("polygon_frame.y", y.size(), "polygon_frame.x", x.size(),
                            "each vertex needs both coordinates");
  std::uint64_t previous = 0;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    const auto field = [k] { return "polygon_frame.offsets[" + detail::count_text(k) + "]"; };
    if (offsets[k] <= previous)
      throw input_error(field(), "must exceed the previous offset " + detail::count_text(previous) +
                                     ", got " + detail::count_text(offsets[k]) +
                                     " (offsets are the ends of the polygons, strictly increasing)");
    if (offsets[k] < previous + 3)
      throw input_error(field(), "polygon " + detail::count_text(k) + " has " +
                                     detail::count_text(offsets[k] - previous) + " vertices (offsets " +
                                     detail::count_text(previous) + " to " + detail::count_text(offsets[k]) +
                                     "), a polygon needs at least 3");
    previous = offsets[k];
  }
  if (previous != x.size())
    throw input_error(
        "polygon_frame.offsets",
        offsets.empty() ? "is empty (no polygons) but there are " + detail::count_text(x.size()) + " vertices"
                        : "the last offset is " + detail::count_text(previous) + " but there are " +
                              detail::count_text(x.size()) + " vertices; it must equal the vertex count");
  detail::require_all_finite("polygon_frame.x", x);
  detail::require_all_finite("polygon_frame.y", y);
  detail::validate_fields("polygon_frame", "polygon", polygon_count(), scalars, vectors);
}

inline void line_frame::validate() const {
  const std::string_view why = "each line needs both end points";
  detail::require_same_size("line_frame.y0", y0.size(), "line_frame.x0", x0.size(), why);
  detail::require_same_size("line_frame.x1", x1.size(), "line_frame.x0", x0.size(), why);
  detail::require_same_size("line_frame.y1", y1.size(), "line_frame.x0", x0.size(), why);
  detail::require_all_finite("line_frame.x0", x0);
  detail::require_all_finite("line_frame.y0", y0);
  detail::require_all_finite("line_frame.x1", x1);
  detail::require_all_finite("line_frame.y1", y1);
  detail::validate_fields("line_frame", "line", line_count(), scalars, vectors);
}

/// Writes the polygons as a .vtp file (a <Polys> piece), replacing `file` atomically.
inline void write_vtp(const std::filesystem::path& file, const polygon_frame& frame) {
  frame.validate();
  write_file_atomically(file, [&](std::ostream& out) {
    detail::begin_piece(out, frame.x.size(), 0, frame.polygon_count());
    detail::write_cell_data(out, frame.scalars, frame.vectors);
    detail::begin_points(out);
    for (std::size_t i = 0; i < frame.x.size(); ++i) detail::put_point(out, frame.x[i], frame.y[i]);
    detail::end_points(out);
    detail::write_cells(out, "Polys", frame.polygon_count(), [&](std::size_t k) { return frame.offsets[k]; });
    detail::end_piece(out);
  });
}

/// Writes the segments as a .vtp file (a <Lines> piece; line k joins points 2k and 2k + 1),
/// replacing `file` atomically.
inline void write_vtp(const std::filesystem::path& file, const line_frame& frame) {
  frame.validate();
  write_file_atomically(file, [&](std::ostream& out) {
    detail::begin_piece(out, 2 * frame.line_count(), frame.line_count(), 0);
    detail::write_cell_data(out, frame.scalars, frame.vectors);
    detail::begin_points(out);
    for (std::size_t k = 0; k < frame.line_count(); ++k) {
      detail::put_point(out, frame.x0[k], frame.y0[k]);
      detail::put_point(out, frame.x1[k], frame.y1[k]);
    }
    detail::end_points(out);
    detail::write_cells(out, "Lines", frame.line_count(), [](std::size_t k) { return 2 * (k + 1); });
    detail::end_piece(out);
  });
}

/// A ParaView time series: the .pvd collection listing, per time step, the frame file of each
/// part (for example part 0 the bodies, part 1 the contacts). Frame files are named relative
/// to the .pvd's directory, which is how ParaView resolves them.
class pvd_series {
 public:
  /// A series that will write `pvd_file`; nothing is written until the first add().
  explicit pvd_series(std::filesystem::path pvd_file) : pvd_file_(std::move(pvd_file)) {
    if (pvd_file_.filename().empty())
      throw input_error("pvd_series.pvd_file", "must name a file, got '" + pvd_file_.string() + "'");
  }

  /// Appends `file` as part `part` of the step at `time` and rewrites the .pvd at once (a run
  /// killed later still leaves a valid collection of every frame added). Times must not
  /// decrease, and a (time, part) pair can be added only once. If the rewrite throws, the
  /// entry is not kept, so the series stays what the file on disk says.
  void add(double time, const std::filesystem::path& file, unsigned part = 0) {
    require_finite("pvd_series.time", time);
    if (file.empty()) throw input_error("pvd_series.file", "must name a frame file, got an empty path");
    if (!entries_.empty() && time < entries_.back().time)
      throw input_error("pvd_series.time", "must not decrease: got " + cdbcm::detail::format_value(time) +
                                               " after " + cdbcm::detail::format_value(entries_.back().time));
    for (auto it = entries_.rbegin(); it != entries_.rend() && it->time == time; ++it)
      if (it->part == part)
        throw input_error("pvd_series.part", "part " + std::to_string(part) + " of time " +
                                                 cdbcm::detail::format_value(time) + " was already added");
    entries_.push_back({time, part, file.generic_string()});
    try {
      write();
    } catch (...) {
      entries_.pop_back();
      throw;
    }
  }

  /// Writes the collection of every entry added so far, replacing the .pvd atomically.
  void write() const {
    write_file_atomically(pvd_file_, [&](std::ostream& out) {
      out << "<?xml version=\"1.0\"?>\n"
             "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
             "  <Collection>\n";
      for (const auto& e : entries_) {
        out << "    <DataSet timestep=\"";
        detail::put_number(out, e.time);
        out << "\" group=\"\" part=\"" << e.part << "\" file=\"" << detail::xml_escaped(e.file) << "\"/>\n";
      }
      out << "  </Collection>\n"
             "</VTKFile>\n";
    });
  }

  /// The .pvd file this series writes.
  const std::filesystem::path& file() const noexcept { return pvd_file_; }
  /// Number of (time, part) entries.
  std::size_t size() const noexcept { return entries_.size(); }

 private:
  struct entry {
    double time;
    unsigned part;
    std::string file;
  };
  std::filesystem::path pvd_file_;
  std::vector<entry> entries_;
};

}  // namespace cdbcm::io
