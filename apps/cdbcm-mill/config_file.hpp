#pragma once
// The JSON side of cdbcm-mill's configuration: reading a config file on top of a base config
// (the defaults or a preset), `--set group.key=value` overrides, and writing the config and its
// derived numbers into the run manifest.
//
// A file holds any subset of the keys, grouped as in mill_config:
//   {"drum": {"rpm": 40}, "balls": {"count": 20, "diameter": 0.01}, "seed": 7}
// Keys not given keep the base value. Every error is a cdbcm::input_error that names the dotted
// key, so a typo in a 9-day run's config fails at start-up, not silently.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>

#include "cdbcm/error.hpp"
#include "cdbcm/mill/mill_config.hpp"

namespace cdbcm::mill_app {

using mill::mill_config;
using mill::mill_derived;

namespace detail {

inline std::string dotted(std::string_view group, std::string_view key) {
  return group.empty() ? std::string(key) : std::string(group) + "." + std::string(key);
}

/// The keys of one group ("" for the top level, whose keys are the groups and "seed").
inline std::string valid_keys(std::string_view group) {
  std::string out;
  auto add = [&](std::string_view k) { out += (out.empty() ? "" : ", ") + std::string(k); };
  if (group.empty())
    for (const auto g : mill::group_names) add(g);
  const mill_config probe;
  mill::for_each_field(probe, [&](std::string_view g, std::string_view k, const auto&) {
    if (g == group) add(k);
  });
  return out;
}

inline bool is_group(std::string_view name) {
  for (const auto g : mill::group_names)
    if (g == name) return true;
  return false;
}

/// How a JSON value reads to a user: its type and, for scalars, its text.
inline std::string describe(const nlohmann::json& v) {
  std::string type;
  if (v.is_boolean())
    type = "a boolean";
  else if (v.is_string())
    type = "a string";
  else if (v.is_number_float())
    type = "a floating-point number";
  else if (v.is_number())
    type = "an integer";
  else if (v.is_null())
    type = "null";
  else if (v.is_array())
    return "an array";
  else if (v.is_object())
    return "an object";
  return type + " (" + v.dump() + ")";
}

[[noreturn]] inline void wrong_type(const std::string& key, std::string_view expected,
                                    const nlohmann::json& v) {
  throw input_error(key, "expected " + std::string(expected) + ", got " + describe(v));
}

inline void assign(const std::string& key, double& member, const nlohmann::json& v) {
  if (!v.is_number()) wrong_type(key, "a number", v);
  member = v.get<double>();
}

/// Integers accept an integral floating-point value too (1e3 for 1000), never a fraction.
inline void assign(const std::string& key, int& member, const nlohmann::json& v) {
  constexpr auto lo = static_cast<double>(std::numeric_limits<int>::min());
  constexpr auto hi = static_cast<double>(std::numeric_limits<int>::max());
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      wrong_type(key, "an integer that fits in int", v);
    member = static_cast<int>(v.get<std::uint64_t>());
  } else if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max())
      wrong_type(key, "an integer that fits in int", v);
    member = static_cast<int>(i);
  } else if (v.is_number_float()) {
    const double x = v.get<double>();
    if (!(x == std::floor(x)) || x < lo || x > hi) wrong_type(key, "an integer", v);
    member = static_cast<int>(x);
  } else {
    wrong_type(key, "an integer", v);
  }
}

inline void assign(const std::string& key, std::uint64_t& member, const nlohmann::json& v) {
  // The seed is 64 bits: only exact integers, since a double cannot hold every seed.
  if (!v.is_number_unsigned()) wrong_type(key, "a non-negative integer", v);
  member = v.get<std::uint64_t>();
}

/// A string key takes a JSON string only, so that a number given by mistake is reported.
inline void assign(const std::string& key, std::string& member, const nlohmann::json& v) {
  if (!v.is_string()) wrong_type(key, "a string", v);
  member = v.get<std::string>();
}

/// Sets group.key from v; throws naming the key if it does not exist or v has the wrong type.
inline void set_field(mill_config& c, std::string_view group, std::string_view key, const nlohmann::json& v) {
  bool found = false;
  mill::for_each_field(c, [&](std::string_view g, std::string_view k, auto& member) {
    if (g != group || k != key) return;
    found = true;
    assign(dotted(g, k), member, v);
  });
  if (found) return;
  if (group.empty() && is_group(key))
    throw input_error(std::string(key), "is a group, not a value; its keys: " + valid_keys(key));
  // A misspelt group has no keys to list: the top-level names are the useful hint.
  if (!group.empty() && !is_group(group))
    throw input_error(dotted(group, key), "unknown key: there is no group '" + std::string(group) +
                                              "'; valid top-level keys: " + valid_keys(""));
  throw input_error(dotted(group, key),
                    group.empty()
                        ? "unknown key; valid top-level keys: " + valid_keys(group)
                        : "unknown key; valid keys of " + std::string(group) + ": " + valid_keys(group));
}

inline void apply_json(mill_config& c, const nlohmann::json& doc) {
  if (!doc.is_object()) wrong_type("config", "a JSON object at the top level", doc);
  for (const auto& [name, value] : doc.items()) {
    if (!is_group(name)) {
      set_field(c, "", name, value);
      continue;
    }
    if (!value.is_object()) wrong_type(name, "an object of keys (" + valid_keys(name) + ")", value);
    for (const auto& [key, v] : value.items()) set_field(c, name, key, v);
  }
}

}  // namespace detail

/// Reads path on top of base and validates the result. Errors: "config" for a file that cannot
/// be opened, is not JSON (the message gives the byte position) or is not an object; otherwise
/// the dotted key (unknown key, wrong type, or out of range).
inline mill_config load_config(const std::filesystem::path& path, const mill_config& base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error("config", "cannot open '" + path.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw input_error("config", "'" + path.string() + "' is not valid JSON at byte " +
                                    std::to_string(e.byte) + ": " + e.what());
  }
  mill_config c = base;
  detail::apply_json(c, doc);
  c.validate();
  return c;
}

/// The value of one --set: a JSON scalar (`40`, `0.3`, `true`, `"rigid"`), or else the text
/// itself as a string, so that a string key takes a bare word (`--set group.key=rigid`) without
/// the shell-quoted JSON quotes a user would have to type otherwise. A number key given a word
/// then fails in set_field with "expected a number, got a string (\"fast\")".
inline nlohmann::json override_value(std::string_view key, std::string_view text) {
  if (text.empty()) throw input_error(std::string(key), "--set needs a value after '='");
  const nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
  if (value.is_discarded()) return std::string(text);
  if (value.is_structured())
    throw input_error(std::string(key), "value of --set must be a scalar, got " + detail::describe(value));
  return value;
}

/// Applies one `group.key=value` (or `seed=value`); the value is read by override_value, so
/// numbers are written as in the file (`drum.rpm=40`, `material.alpha=0.3`, `seed=7`). Does not
/// validate: several overrides may only make sense together (d_min and d_max), so the caller
/// validates after the last one.
inline void apply_override(mill_config& c, std::string_view key_equals_value) {
  const auto eq = key_equals_value.find('=');
  if (eq == std::string_view::npos)
    throw input_error("--set", "expected group.key=value, got '" + std::string(key_equals_value) + "'");
  const std::string_view key = key_equals_value.substr(0, eq);
  const std::string_view text = key_equals_value.substr(eq + 1);
  if (key.empty()) throw input_error("--set", "no key before '=' in '" + std::string(key_equals_value) + "'");
  const nlohmann::json value = override_value(key, text);
  const auto dot = key.find('.');
  if (dot == std::string_view::npos)
    detail::set_field(c, "", key, value);
  else
    detail::set_field(c, key.substr(0, dot), key.substr(dot + 1), value);
}

/// Every key of the config, grouped as in the file (load_config reads it back to an equal config).
inline nlohmann::json to_json(const mill_config& c) {
  nlohmann::json out = nlohmann::json::object();
  mill::for_each_field(c, [&](std::string_view group, std::string_view key, const auto& member) {
    if (group.empty())
      out[std::string(key)] = member;
    else
      out[std::string(group)][std::string(key)] = member;
  });
  return out;
}

/// The derived numbers, for the manifest. Lengths in m, areas in m^2; an infinite value (U
/// without balls) is written as null, since JSON has no infinity.
inline nlohmann::json to_json(const mill_derived& d) {
  return {
      {"drum_area", d.drum_area},
      {"omega", d.omega},
      {"duration", d.duration},
      {"time_steps", d.time_steps},
      {"froude_number", d.froude_number},
      {"critical_speed_fraction", d.critical_speed_fraction},
      {"balls", d.balls},
      {"ball_area", d.ball_area},
      {"ball_mass", d.ball_mass},
      {"balls_area", d.balls_area},
      {"powder_area", d.powder_area},
      {"powder_mass", d.powder_mass},
      {"ball_to_powder_ratio", d.ball_to_powder_ratio},
      {"d0_number_mean", d.d0_number_mean},
      {"d0_area_weighted", d.d0_area_weighted},
      {"drum_to_ball_diameter", d.drum_to_ball_diameter},
      {"ball_to_d0", d.ball_to_d0},
      {"table2_vb_vp_column", d.table2_vb_vp_column},
      {"table2_U", std::isfinite(d.table2_U) ? nlohmann::json(d.table2_U) : nlohmann::json(nullptr)},
      {"filling_degree", d.filling_degree},
      {"mean_particle_area", d.mean_particle_area},
      {"particles_expected", d.particles_expected},
      {"cells_expected", d.cells_expected},
  };
}

}  // namespace cdbcm::mill_app
