#pragma once
// The one command-line convention of cdbcm's programs and examples (docs/decisions.md, "One
// command-line convention"), on CLI11. Every program builds a CLI::App, calls setup(), adds its
// options (the shared ones through add_output_dir and add_seed, so they are spelled and
// described alike) and parses with parse():
//   --help and --version print to standard output and exit 0;
//   `--opt value` and `--opt=value` are both accepted;
//   a mistake (unknown option, missing value, value of the wrong type or out of range) prints
//   one line naming the option and the value on standard error and exits with status 2.
// This header belongs to the programs, never to the library: nothing under include/ includes it,
// so a user of the headers does not need CLI11.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "cdbcm/version.hpp"

namespace cdbcm::cli {

/// Exit status of a bad command line or bad input, the same for every program.
inline constexpr int exit_bad_input = 2;

/// The --help layout: `--name TYPE   what it is, in its unit (default: X)`. CLI11's own layout
/// puts the validators' text and `=default` in the type column (`INT:INT in [1 - 1e9]=50`);
/// the default belongs in the sentence, where a reader looks for it.
class formatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    std::string out;
    if (opt->get_type_size() != 0) {
      const std::string type = opt->get_type_name().substr(0, opt->get_type_name().find(':'));
      if (!type.empty()) out += " " + get_label(type);
      if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
      if (opt->get_required()) out += " " + get_label("REQUIRED");
    }
    return out;
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    std::string text = opt->get_description();
    if (opt->get_type_size() != 0 && !opt->get_default_str().empty())
      text += " (default: " + opt->get_default_str() + ")";
    return text;
  }
};

/// Shared settings: defaults shown in --help, --version with the library version.
inline void setup(CLI::App& app) {
  app.option_defaults()->always_capture_default();
  app.formatter(std::make_shared<formatter>());
  app.set_version_flag("--version", app.get_name() + " (cdbcm " + std::string(version_string) + ")");
  app.get_formatter()->column_width(36);
}

/// Parses argv. Returns the exit status when the program must stop now (0 after --help or
/// --version, exit_bad_input after a mistake), nothing when it goes on.
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11 gives each kind of error its own status (105, 109, ...); a script only needs to
    // tell "bad input" from "failed", so every mistake exits with the same status.
    std::cerr << app.get_name() << ": " << e.what() << "\nRun with --help for more information.\n";
    return exit_bad_input;
  }
}

namespace detail {

/// A validator of a finite number for which `ok(v)` holds, else "<option>: <why>, got <text>".
template <class Ok>
CLI::Validator number_check(std::string name, std::string why, Ok ok) {
  return CLI::Validator(
             [why, ok](std::string& text) -> std::string {
               double v = 0;
               if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v))
                 return "expected a finite number, got '" + text + "'";
               if (!ok(v)) return why + ", got " + text;
               return {};
             },
             "")
      .name(std::move(name));
}

inline std::string shortest(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace detail

/// A value that must be > 0 (a count, a duration, a size).
inline const CLI::Validator positive =
    detail::number_check("positive", "must be > 0", [](double v) { return v > 0; });

/// A value that must be >= 0.
inline const CLI::Validator non_negative =
    detail::number_check("non_negative", "must be >= 0", [](double v) { return v >= 0; });

/// A value in the closed interval [lo, hi].
inline CLI::Validator interval(double lo, double hi) {
  return detail::number_check("interval",
                              "must lie in [" + detail::shortest(lo) + ", " + detail::shortest(hi) + "]",
                              [lo, hi](double v) { return v >= lo && v <= hi; });
}

/// A value in the open interval (lo, hi).
inline CLI::Validator open_interval(double lo, double hi) {
  return detail::number_check("open_interval",
                              "must lie in (" + detail::shortest(lo) + ", " + detail::shortest(hi) + ")",
                              [lo, hi](double v) { return v > lo && v < hi; });
}

/// Rejects a leading minus sign: CLI11 2.1 reads "-1" into an unsigned integer as its
/// wrapped-around value (18446744073709551615 for a seed), which is never what was meant.
inline const CLI::Validator no_minus_sign = CLI::Validator(
                                                [](std::string& text) -> std::string {
                                                  const auto first = text.find_first_not_of(" \t");
                                                  if (first != std::string::npos && text[first] == '-')
                                                    return "must not be negative, got " + text;
                                                  return {};
                                                },
                                                "")
                                                .name("no_minus_sign");

/// --output-dir DIR: the folder a program writes into (created if missing).
inline CLI::Option* add_output_dir(CLI::App& app, std::filesystem::path& dir) {
  return app.add_option("--output-dir", dir, "output folder, created if missing")->type_name("DIR");
}

/// --seed S: the seed of every random draw of the run (64 bits; the same seed gives the same
/// run, bit for bit).
inline CLI::Option* add_seed(CLI::App& app, std::uint64_t& seed) {
  return app.add_option("--seed", seed, "seed of the random draws (same seed, same run)")
      ->type_name("UINT")
      ->check(no_minus_sign);
}

}  // namespace cdbcm::cli
