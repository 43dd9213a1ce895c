// cdbcm-mill: grinding of breakable pentagons by unbreakable balls in a rotating drum, the main
// job of cdbcm (docs/mill.md). It builds the sample (placement, settling, tessellation), runs the
// drum for the configured revolutions and writes, in the run folder:
//   manifest.json        resolved config, derived numbers, builder report, policies, version
//   timeseries.csv       `output.samples` rows: sizes, specific surface, fragments, energies
//   breakage_events.csv  every bonded point that broke: time, revolution, drum-frame position
//   frames/*.vtp, run.pvd   ParaView snapshots (cells with damage and fragment ids, contacts)
//   summary.json         the end state and the wall time
//   checkpoint.bin       restart state every output.checkpoint_interval and on Ctrl-C (--resume)
// Usage: cdbcm-mill --help (docs/mill.md, "Running").
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "cdbcm/io/atomic_file.hpp"
#include "cdbcm/io/checkpoint.hpp"
#include "cdbcm/io/progress_bar.hpp"
#include "cdbcm/io/vtk_writer.hpp"
#include "cdbcm/mill/mill_config.hpp"
#include "cdbcm/mill/sample_builder.hpp"
#include "cdbcm/version.hpp"
#include "common/cli.hpp"
#include "config_file.hpp"

namespace {
using namespace cdbcm;
namespace fs = std::filesystem;

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) {
  interrupted = true;
}

// Contact classes of the energy budget.
enum contact_class { ball_ball, ball_powder, powder_powder, wall_ball, wall_powder, bond, class_count };
constexpr const char* class_names[class_count] = {"ball_ball", "ball_powder", "powder_powder",
                                                  "wall_ball", "wall_powder", "bond_breakage"};

struct options {
  std::string preset = "demo";
  std::vector<std::string> configs, overrides;
  fs::path output_dir;
  bool build_only = false;
  bool resume = false;
  std::uint64_t stop_after_steps = 0, crash_after_steps = 0, crash_during_checkpoint = 0;
};

// Fills `o` from the command line; returns the exit status when the program must stop (--help,
// --version, --list-presets: 0; a mistake: 2).
std::optional<int> parse(int argc, char** argv, options& o) {
  CLI::App app{
      "Grinds breakable pentagons with unbreakable balls in a rotating drum (docs/mill.md). The\n"
      "config is the preset, then each --config file, then each --set, validated before any work.",
      "cdbcm-mill"};
  cli::setup(app);
  app.footer(
      "Exit status: 0 when the run is done, 130 when interrupted (Ctrl-C, SIGTERM, --stop-after-steps;\n"
      "a checkpoint is written, --resume continues), 2 on a bad option, key or value.\n");
  bool list_presets = false;
  app.add_option("--preset", o.preset, "start from a preset (see --list-presets)")->type_name("NAME");
  app.add_option("--config", o.configs, "JSON config read on top of the preset (docs/mill.md); repeatable")
      ->type_name("FILE")
      ->allow_extra_args(false)
      ->default_str("");
  app.add_option("--set", o.overrides, "override one key after the files (drum.rpm=40, seed=7); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)
      ->default_str("");
  cli::add_output_dir(app, o.output_dir)->default_str("mill_runs/<preset>");
  // --seed S is --set seed=S, spelt as in the examples; it goes before the --set list, so an
  // explicit --set seed=... still wins, as a later --set always does.
  std::uint64_t seed = 0;
  CLI::Option* seed_option = cli::add_seed(app, seed)->default_str("the preset's, 1");
  app.add_flag("--resume", o.resume, "continue the run in --output-dir from its checkpoint (same options)");
  app.add_flag("--build-only", o.build_only, "build the sample, print the builder report as JSON and exit");
  app.add_flag("--list-presets", list_presets, "print the names of the presets and exit");
  const std::string aids = "Test aids";
  const auto steps = CLI::Range(std::uint64_t{1}, std::numeric_limits<std::uint64_t>::max());
  app.add_option("--stop-after-steps", o.stop_after_steps,
                 "stop as Ctrl-C does after step N (checkpoint, exit 130)")
      ->type_name("N")
      ->check(cli::no_minus_sign & steps)
      ->default_str("")
      ->group(aids);
  app.add_option("--crash-after-steps", o.crash_after_steps,
                 "die (exit 137) after step N without writing anything")
      ->type_name("N")
      ->check(cli::no_minus_sign & steps)
      ->default_str("")
      ->group(aids);
  app.add_option("--crash-during-checkpoint", o.crash_during_checkpoint,
                 "die (exit 137) half-way through checkpoint K (1-based)")
      ->type_name("K")
      ->check(cli::no_minus_sign & steps)
      ->default_str("")
      ->group(aids);
  if (const auto status = cli::parse(app, argc, argv)) return status;
  if (list_presets) {
    for (const auto name : mill::preset_names()) std::printf("%.*s\n", int(name.size()), name.data());
    return 0;
  }
  if (*seed_option) o.overrides.insert(o.overrides.begin(), "seed=" + std::to_string(seed));
  if (o.output_dir.empty()) o.output_dir = fs::path("mill_runs") / o.preset;
  return std::nullopt;
}

nlohmann::json report_json(const mill::mill_derived& d, const mill::build_report& r) {
  nlohmann::json j = mill_app::to_json(d);
  j["particles"] = r.particles;
  j["cells"] = r.cells;
  j["bonds"] = r.bonds;
  j["balls"] = r.balls;
  j["powder_area"] = r.powder_area;
  j["ball_area"] = r.ball_area;
  j["ball_to_powder_ratio"] = r.powder_area > 0 ? r.ball_area / r.powder_area : 0.0;
  j["d0_number_mean"] = r.d0_number_mean;
  j["d0_area_weighted"] = r.d0_area_weighted;
  // Table 2's D_b/<d0> from the analytic area-weighted <d0>; the measured one from the sample.
  j["ball_to_d0_measured"] =
      r.d0_area_weighted > 0 ? d.ball_to_d0 * d.d0_area_weighted / r.d0_area_weighted : 0.0;
  j["specific_surface_0"] = r.s0;
  j["settled"] = r.settled;
  j["settle_time"] = r.settle_time;
  j["settle_steps"] = r.settle_steps;
  j["settle_kinetic_ratio"] = r.settle_kinetic_ratio;
  j["placement_fraction"] = r.placement_fraction;
  j["placement_lid"] = r.placement_lid;
  j["placement_passes"] = r.placement_passes;
  j["bed_surface"] = r.bed_surface;
  j["bed_level"] = r.bed_level;
  j["bed_packing_fraction"] = r.bed_packing_fraction;
  j["bed_filling_degree"] = r.bed_filling_degree;
  // J = (V_b + V_p) / (phi A_drum) with the measured phi instead of 0.8.
  j["filling_degree_measured"] = r.bed_packing_fraction > 0
                                     ? (r.ball_area + r.powder_area) / (r.bed_packing_fraction * d.drum_area)
                                     : 0.0;
  j["max_overlap"] = r.max_overlap;
  j["max_wall_overlap"] = r.max_wall_overlap;
  j["placement_seconds"] = r.placement_seconds;
  j["settle_seconds"] = r.settle_seconds;
  return j;
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The program's own state between steps, saved in the checkpoint beside the simulation's.
struct run_state {
  double dissipated[class_count] = {0, 0, 0, 0, 0, 0};
  double drum_work = 0;
  std::uint64_t broken_points = 0, unconverged = 0, iterations_sum = 0, steps_in_sample = 0;
  int iterations_max = 0;
  std::uint64_t unlocks = 0;  // rigid fragments unlocked so far (numerics.fragments = rigid)
  double residual = 0;
  std::size_t events_written = 0;
  bcm::sample_measures m0;
  int sample_index = 0;
  int frame_index = 0;
  double next_frame = 0;
  double next_checkpoint = 0;
  step_report last;
  // The .pvd collection so far (time, part, file), rebuilt on resume.
  std::vector<double> pvd_times;
  std::vector<unsigned> pvd_parts;
  std::vector<std::vector<char>> pvd_files;
  // Sizes of the CSV files when the checkpoint was written: resume truncates them back.
  std::uint64_t series_bytes = 0, events_bytes = 0;

  template <class Archive>
  void serialize(Archive& ar) {
    ar.io(dissipated);
    ar.io(drum_work);
    ar.io(broken_points);
    ar.io(unconverged);
    ar.io(iterations_sum);
    ar.io(steps_in_sample);
    ar.io(iterations_max);
    ar.io(unlocks);
    ar.io(residual);
    ar.io(events_written);
    ar.io(m0);
    ar.io(sample_index);
    ar.io(frame_index);
    ar.io(next_frame);
    ar.io(next_checkpoint);
    ar.io(last);
    ar.io(pvd_times);
    ar.io(pvd_parts);
    ar.io(pvd_files);
    ar.io(series_bytes);
    ar.io(events_bytes);
  }
};

constexpr const char* checkpoint_tag = "cdbcm-mill checkpoint";

// Leftovers of a checkpoint write that was killed half-way (write_file_atomically's temporaries).
void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().filename().string().rfind("checkpoint.bin.tmp.", 0) == 0) fs::remove(entry.path(), ec);
}

// Makes what was written to `file` durable before a checkpoint records its size.
void sync_file(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot sync '" + file.string() +
                             "': " + std::generic_category().message(error));
  }
  ::close(fd);
}

// Cuts `file` back to `size` bytes (what it held at the checkpoint).
void truncate_to(const fs::path& file, std::uint64_t size) {
  if (!fs::exists(file))
    throw input_error("--resume", "'" + file.string() + "' is missing: the run folder is incomplete");
  const std::uint64_t now = fs::file_size(file);
  if (now < size)
    throw input_error("--resume", "'" + file.string() + "' holds " + std::to_string(now) +
                                      " bytes, fewer than the " + std::to_string(size) +
                                      " it had at the checkpoint: it was changed, cannot resume");
  fs::resize_file(file, size);
}

}  // namespace

int main(int argc, char** argv) {
  options opt;
  if (const auto status = parse(argc, argv, opt)) return *status;
  try {
    mill::mill_config config = mill::preset(opt.preset);
    for (const auto& file : opt.configs) config = mill_app::load_config(file, config);
    for (const auto& o : opt.overrides) mill_app::apply_override(config, o);
    config.validate();
    const mill::mill_derived derived = mill::derive(config);

    if (opt.build_only) {
      const auto sample = mill::build_sample(config, {}, false);
      std::cout << report_json(derived, sample.report).dump(2) << '\n';
      return 0;
    }

    fs::create_directories(opt.output_dir / "frames");
    const fs::path checkpoint_path = opt.output_dir / "checkpoint.bin";
    const fs::path series_path = opt.output_dir / "timeseries.csv";
    const fs::path events_path = opt.output_dir / "breakage_events.csv";
    // The checkpoint belongs to this config: its JSON text is the fingerprint load checks.
    const std::string fingerprint = mill_app::to_json(config).dump();
    remove_stale_temporaries(opt.output_dir);
    if (opt.resume) {
      if (!fs::exists(checkpoint_path))
        throw input_error("--resume", "no checkpoint in '" + opt.output_dir.string() +
                                          "' (none written yet: start the run again without --resume)");
      std::ifstream manifest_file(opt.output_dir / "manifest.json");
      if (manifest_file) {
        const nlohmann::json old = nlohmann::json::parse(manifest_file, nullptr, false);
        if (old.is_discarded() || !old.contains("config") || old["config"] != mill_app::to_json(config))
          throw input_error("--resume",
                            "the run in '" + opt.output_dir.string() +
                                "' was made with another config (manifest.json differs from "
                                "these options): resume with the same --preset, --config and --set");
      }
    } else {
      // A fresh run: an old checkpoint here would describe other files.
      fs::remove(checkpoint_path);
    }
    std::fprintf(
        stderr, "cdbcm-mill %s: preset %s, %d balls of %.0f mm, powder %.3g m^2, %.3g revolutions%s\n",
        std::string(version_string).c_str(), opt.preset.c_str(), derived.balls, 1e3 * config.balls.diameter,
        config.powder.area, config.drum.revolutions, opt.resume ? " (resuming)" : "");
    // Two bars: the placement's (the radius scale squared, i.e. the disc area grown, then the
    // deepest overlap left at full size), ended when settling starts, and the settling's.
    io::progress_bar place_bar;
    std::optional<io::progress_bar> settle_started;
    const auto on_place = [&](double scale, double overlap) {
      place_bar.update(scale * scale, "placing: scale " + number(scale) + ", deepest overlap " +
                                          number(1e6 * std::max(overlap, 0.0)) + " um");
    };
    const auto on_settle = [&](double t, double ratio) {
      if (!settle_started) {
        place_bar.finish("placed");
        settle_started.emplace();
      }
      settle_started->update(t / config.output.settle_max_time,
                             "settling: t " + number(t) + " s, E_kin/E_released " + number(ratio));
    };
    // On resume the sample is built without settling: the checkpoint replaces all its state
    // (bodies, bonds, particle set, balls).
    auto sample = opt.resume ? mill::build_sample(config, {}, false)
                             : mill::build_sample(config, on_settle, true, on_place);
    io::progress_bar& settle_bar = settle_started ? *settle_started : place_bar;
    if (!opt.resume)
      settle_bar.finish("settled in " + number(sample.report.settle_time) + " s (" +
                        (sample.report.settled ? "at rest" : "time limit reached") + ")");
    auto& sim = sample.sim;
    auto& particles = sample.particles;
    const mill::build_report& rep = sample.report;
    run_state st;
    if (opt.resume) {
      io::checkpoint_reader in(checkpoint_path, fingerprint);
      std::string tag;
      in.io(tag);
      if (tag != checkpoint_tag) in.fail("was not written by cdbcm-mill");
      in.io(sim);
      in.io(particles);
      in.io(sample.balls);
      in.io(st);
      in.finish();
      std::fprintf(stderr, "resuming at t = %s s (step %llu) from %s\n", number(sim.time()).c_str(),
                   static_cast<unsigned long long>(sim.step_count()), checkpoint_path.string().c_str());
    } else {
      std::fprintf(
          stderr,
          "sample: %u particles, %u cells, %u bonds, %u balls; <d0> = %.3f mm (area-weighted %.3f mm)\n",
          rep.particles, rep.cells, rep.bonds, rep.balls, 1e3 * rep.d0_number_mean,
          1e3 * rep.d0_area_weighted);

      nlohmann::json manifest;
      manifest["program"] = "cdbcm-mill";
      manifest["version"] = std::string(version_string);
      manifest["preset"] = opt.preset;
      manifest["config"] = mill_app::to_json(config);
      manifest["builder_report"] = report_json(derived, rep);
      manifest["policies"] = {{"contact_law", std::string(mill::mill_simulation_config::contact_law::name)},
                              {"restitution", std::string(mill::mill_simulation_config::restitution::name)},
                              {"sweep_order", config.numerics.sweep},
                              {"tessellation", std::string(tessellation::voronoi::name)}};
      manifest["build"] = {{"compiler", __VERSION__},
#ifdef NDEBUG
                           {"assertions", false},
#else
                           {"assertions", true},
#endif
#ifdef CDBCM_BUILD_FP_CONTRACT
                           {"fp_contract", CDBCM_BUILD_FP_CONTRACT},
                           {"cxx_flags", CDBCM_BUILD_CXX_FLAGS}};
#else
                           {"fp_contract", "unknown"}};
#endif
      io::write_file_atomically(opt.output_dir / "manifest.json", manifest.dump(2) + "\n");
    }

    std::vector<std::uint8_t> is_ball(sim.bodies().size(), 0);
    for (const auto b : sample.balls) is_ball[b] = 1;

    if (opt.resume) {
      // Rows written after the checkpoint (or half written by a kill) go away.
      truncate_to(series_path, st.series_bytes);
      truncate_to(events_path, st.events_bytes);
    }
    std::ofstream series(series_path, opt.resume ? std::ios::app : std::ios::trunc | std::ios::out);
    std::ofstream events_csv(events_path, opt.resume ? std::ios::app : std::ios::trunc | std::ios::out);
    if (!series || !events_csv)
      throw std::runtime_error("cannot open the CSV files in " + opt.output_dir.string());
    if (!opt.resume) {
      series << "time,revolutions,mean_size_ratio,mean_size_ratio_area_weighted,specific_surface_ratio,"
                "fragments,"
                "broken_bonds,broken_points,mean_damage,kinetic_energy";
      for (const char* n : class_names) series << ",dissipated_" << n;
      series
          << ",drum_work,iterations_mean,iterations_max,unconverged_steps,residual,contacts,locked_fragments,"
             "unlocks\n";
      events_csv << "time,revolution,x_drum,y_drum,parent,cell_i,cell_j,mode\n";
    }

    const double h = config.numerics.time_step;
    const double duration = derived.duration;
    const auto total_steps = static_cast<std::uint64_t>(std::llround(duration / h));
    const double omega = derived.omega;
    if (!opt.resume) {
      st.m0 = particles.measure(sim);
      st.next_checkpoint = config.output.checkpoint_interval;
    }
    auto& dissipated = st.dissipated;
    auto& drum_work = st.drum_work;
    auto& broken_points = st.broken_points;
    auto& unconverged = st.unconverged;
    auto& iterations_sum = st.iterations_sum;
    auto& steps_in_sample = st.steps_in_sample;
    auto& iterations_max = st.iterations_max;
    auto& residual = st.residual;
    auto& events_written = st.events_written;
    const bcm::sample_measures& m0 = st.m0;
    auto& sample_index = st.sample_index;
    auto& frame_index = st.frame_index;
    auto& next_frame = st.next_frame;
    io::pvd_series pvd(opt.output_dir / "run.pvd");
    for (std::size_t k = 0; k < st.pvd_times.size(); ++k)
      pvd.add(st.pvd_times[k], std::string(st.pvd_files[k].begin(), st.pvd_files[k].end()), st.pvd_parts[k]);
    const auto add_to_pvd = [&](double time, const char* file, unsigned part) {
      pvd.add(time, file, part);
      st.pvd_times.push_back(time);
      st.pvd_parts.push_back(part);
      st.pvd_files.emplace_back(file, file + std::strlen(file));
    };

    std::uint64_t checkpoints_started = 0;
    auto write_checkpoint = [&]() {
      series.flush();
      events_csv.flush();
      if (!series || !events_csv)
        throw std::runtime_error("cannot write the CSV files in " + opt.output_dir.string());
      sync_file(series_path);
      sync_file(events_path);
      st.series_bytes = fs::file_size(series_path);
      st.events_bytes = fs::file_size(events_path);
      io::checkpoint_writer out(fingerprint);
      out.io(std::string(checkpoint_tag));
      out.io(sim);
      out.io(particles);
      out.io(sample.balls);
      out.io(st);
      const bool crash = ++checkpoints_started == opt.crash_during_checkpoint;
      io::write_file_atomically(checkpoint_path, [&](std::ostream& os) {
        if (crash) {  // test aid: a kill in the middle of the write
          out.write_partial(os, out.size() / 2);
          os.flush();
          std::_Exit(137);
        }
        out.finish(os);
      });
    };

    auto write_row = [&](const step_report* last) {
      const bcm::sample_measures m = particles.measure(sim);
      std::uint32_t dead = 0;
      for (std::uint32_t k = 0; k < sim.bond_count(); ++k) dead += !sim.bond_alive(k);
      series << number(sim.time()) << ',' << number(sim.time() * config.drum.rpm / 60) << ','
             << number(m.number_mean_size / m0.number_mean_size) << ','
             << number(m.area_weighted_mean_size / m0.area_weighted_mean_size) << ','
             << number(m.specific_surface / m0.specific_surface) << ',' << m.fragments << ',' << dead << ','
             << broken_points << ',' << number(m.mean_damage) << ',' << number(sim.kinetic_energy());
      for (double e : dissipated) series << ',' << number(e);
      series << ',' << number(drum_work) << ','
             << number(steps_in_sample ? double(iterations_sum) / double(steps_in_sample) : 0.0) << ','
             << iterations_max << ',' << unconverged << ',' << number(residual) << ','
             << (last ? last->contacts : 0u) << ',' << (last ? last->fragments.locked : 0u) << ','
             << st.unlocks << '\n';
      series.flush();
      iterations_sum = 0;
      steps_in_sample = 0;
      iterations_max = 0;
    };
    auto write_frame = [&]() {
      io::polygon_frame cells;
      std::vector<double> damage, fragment, parent, kind;
      std::vector<std::array<double, 3>> velocity;
      const auto& b = sim.bodies();
      for (body::body_index k = 0; k < b.size(); ++k) {
        const auto poly = b.world_polygon(k);
        for (const auto& v : poly) {
          cells.x.push_back(v.x());
          cells.y.push_back(v.y());
        }
        cells.offsets.push_back(static_cast<std::uint32_t>(cells.x.size()));
        const bcm::parent_index p = particles.parent_of(k);
        damage.push_back(p == bcm::no_parent ? 0.0 : particles.damage(sim, p));
        fragment.push_back(static_cast<double>(particles.fragment_of(k)));
        parent.push_back(p == bcm::no_parent ? -1.0 : static_cast<double>(p));
        kind.push_back(is_ball[k] ? 1.0 : 0.0);
        velocity.push_back({b.velocity(k).x(), b.velocity(k).y(), 0.0});
      }
      cells.scalars = {{"damage", damage}, {"fragment", fragment}, {"parent", parent}, {"kind", kind}};
      cells.vectors = {{"velocity", velocity}};
      io::line_frame lines;
      std::vector<double> impulse, klass;
      const auto rows = sim.contacts();
      const auto infos = sim.contact_infos();
      for (std::size_t a = 0; a < rows.size(); ++a) {
        if (rows[a].r_n <= 0) continue;
        const geometry::vec2 xi = b.position(rows[a].i);
        const geometry::vec2 xj =
            infos[a].source == contact_source::drum ? infos[a].position : b.position(rows[a].j);
        lines.x0.push_back(xi.x());
        lines.y0.push_back(xi.y());
        lines.x1.push_back(xj.x());
        lines.y1.push_back(xj.y());
        impulse.push_back(rows[a].r_n);
        klass.push_back(static_cast<double>(infos[a].source));
      }
      lines.scalars = {{"normal_impulse", impulse}, {"source", klass}};
      char name[64];
      std::snprintf(name, sizeof name, "frames/cells_%05d.vtp", frame_index);
      io::write_vtp(opt.output_dir / name, cells);
      add_to_pvd(sim.time(), name, 0);
      std::snprintf(name, sizeof name, "frames/contacts_%05d.vtp", frame_index);
      io::write_vtp(opt.output_dir / name, lines);
      add_to_pvd(sim.time(), name, 1);
      ++frame_index;
    };

    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    if (!opt.resume) {
      write_row(nullptr);
      if (config.output.vtk_interval > 0) {
        write_frame();
        next_frame = config.output.vtk_interval;
      }
    }
    // A resumed run's rate and time left count the steps of this process only.
    const std::uint64_t first_step = sim.step_count();
    const double first_revolution = sim.time() * config.drum.rpm / 60;
    io::progress_bar bar(stderr, 0.25, double(first_step) / double(total_steps));
    step_report& r = st.last;
    for (std::uint64_t s = sim.step_count(); s < total_steps && !interrupted; ++s) {
      r = sim.step();
      iterations_sum += static_cast<std::uint64_t>(r.solve.iterations);
      iterations_max = std::max(iterations_max, r.solve.iterations);
      ++steps_in_sample;
      unconverged += !r.solve.converged;
      st.unlocks += r.fragments.unlocks;
      residual = r.solve.mean_change;
      drum_work += r.wall_work;
      const auto rows = sim.contacts();
      const auto infos = sim.contact_infos();
      const auto work = sim.contact_work();
      for (std::size_t a = 0; a < rows.size(); ++a) {
        if (work[a] == 0) continue;
        int c;
        switch (infos[a].source) {
          case contact_source::bond:
            c = bond;
            break;
          case contact_source::drum:
            c = is_ball[rows[a].i] ? wall_ball : wall_powder;
            break;
          default: {
            const int balls_in = is_ball[rows[a].i] + is_ball[rows[a].j];
            c = balls_in == 2 ? ball_ball : balls_in == 1 ? ball_powder : powder_powder;
          }
        }
        dissipated[c] -= work[a];
      }
      if (r.broken_points > 0) {
        broken_points += r.broken_points;
        particles.update(sim);
        const auto ev = sim.breakage_events();
        for (; events_written < ev.size(); ++events_written) {
          const auto& e = ev[events_written];
          const geometry::vec2 x = geometry::rotation(-omega * e.time) * e.position;
          events_csv << number(e.time) << ',' << number(e.time * config.drum.rpm / 60) << ',' << number(x.x())
                     << ',' << number(x.y()) << ',' << particles.parent_of(e.cell_i) << ',' << e.cell_i << ','
                     << e.cell_j << ',' << (e.mode == breakage_mode::tension ? "tension" : "shear") << '\n';
        }
        events_csv.flush();
      }
      const double t = sim.time();
      while (sample_index < config.output.samples &&
             t >= (sample_index + 1) * duration / config.output.samples - 0.5 * h) {
        ++sample_index;
        write_row(&r);
      }
      if (config.output.vtk_interval > 0 && t >= next_frame - 0.5 * h) {
        write_frame();
        next_frame += config.output.vtk_interval;
      }
      if (config.output.checkpoint_interval > 0 && t >= st.next_checkpoint - 0.5 * h) {
        st.next_checkpoint += config.output.checkpoint_interval;  // saved as the next one due
        write_checkpoint();
      }
      if (s + 1 == opt.crash_after_steps) std::_Exit(137);    // test aid: as kill -9
      if (s + 1 == opt.stop_after_steps) interrupted = true;  // as Ctrl-C
      const double rev = t * config.drum.rpm / 60;
      bar.update(
          double(s + 1) / double(total_steps),
          "rev " + number(std::round(rev * 100) / 100) + "/" + number(config.drum.revolutions) + "  t " +
              number(std::round(t * 1e3) / 1e3) + " s  broken " + std::to_string(broken_points) + "  " +
              number(
                  std::round((rev - first_revolution) / std::max(bar.elapsed_seconds(), 1e-9) * 3600 * 10) /
                  10) +
              " rev/h");
    }
    bar.finish(interrupted ? "interrupted" : "done");
    // The checkpoint holds the state before the partial row below, which resume removes.
    if (interrupted) write_checkpoint();
    if (interrupted && steps_in_sample > 0) write_row(&r);

    const bcm::sample_measures m = particles.measure(sim);
    nlohmann::json summary = {
        {"completed", !interrupted.load()},
        {"time", sim.time()},
        {"revolutions", sim.time() * config.drum.rpm / 60},
        {"steps", sim.step_count()},
        {"wall_seconds", bar.elapsed_seconds()},
        {"mean_size_ratio", m.number_mean_size / m0.number_mean_size},
        {"mean_size_ratio_area_weighted", m.area_weighted_mean_size / m0.area_weighted_mean_size},
        {"specific_surface_ratio", m.specific_surface / m0.specific_surface},
        {"fragments", m.fragments},
        {"broken_points", broken_points},
        {"mean_damage", m.mean_damage},
        {"powder_area_initial", m0.powder_area},
        {"powder_area_final", m.powder_area},
        {"unconverged_steps", unconverged}};
    io::write_file_atomically(opt.output_dir / "summary.json", summary.dump(2) + "\n");
    std::fprintf(
        stderr,
        "%s after %.3g revolutions in %s: <d>/<d0> = %.4f, S/S0 = %.4f, %u fragments, %llu broken points, "
        "%llu unconverged steps\noutputs in %s\n",
        interrupted ? "stopped" : "finished", sim.time() * config.drum.rpm / 60,
        io::progress_bar::format_duration(bar.elapsed_seconds()).c_str(),
        m.number_mean_size / m0.number_mean_size, m.specific_surface / m0.specific_surface, m.fragments,
        static_cast<unsigned long long>(broken_points), static_cast<unsigned long long>(unconverged),
        opt.output_dir.string().c_str());
    return interrupted ? 130 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdbcm-mill: %s\n", e.what());
    return cli::exit_bad_input;
  }
}
