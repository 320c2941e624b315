#include "core/run.hpp"

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/drive.hpp"
#include "core/layer_summary.hpp"
#include "core/live_file.hpp"
#include "core/phase_profile.hpp"
#include "core/progress.hpp"
#include "core/run_fields.hpp"
#include "core/run_outputs.hpp"
#include "core/spring_dashpot.hpp"
#include "core/xyz_io.hpp"

namespace shaker {

namespace {

std::atomic<int> g_stop_signal{0};

std::string serialize_scene(const Scene& s) {
  std::string out;
  for (const auto& [k, v] : s.raw) out += k + "=" + v + "\n";
  return out;
}

// Format 7: the layout below (6 had no cluster observer, 5 no rate counters from before the run, 4 no slot
// within the cycle). The physics version and the writer's revision follow it in the header.
constexpr int kCheckpointFormat = 8;
std::string checkpoint_format() {
  return "shaker checkpoint " + std::to_string(kCheckpointFormat);
}

// A uniform number in [0, 1) for sample slot `slot` of a run with this seed: the dithered phase of its state
// sample. A hash, not a stream, so that a resumed run draws the same phases without storing a generator.
double slot_dither(std::uint64_t seed, std::uint64_t slot) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + slot + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

// The loop of a run, with everything it accumulates, so that a checkpoint can carry it.
struct RunLoop {
  const Scene& scene;
  Backend& backend;
  const RunOptions& options;
  Drive drive;
  int K;
  double period, t0;
  long eq_cycles, avg_cycles, total_cycles, next_cycle = 0;
  double wall_before = 0;
  VelocityObserver obs;
  LayerObserver layer;
  PhaseProfile phases;
  KineticIntegrals integrals_before;  // at the end of the last interval taken
  // The rate counters (work_rates) of a backend that had run before this run started: its rates are its own.
  Counters work_before;
  std::vector<CycleRow> rows;
  // A stop inside a cycle: the slot to go on from and what the cycle had gathered by then (a long cycle, as
  // at N = 10^6, takes many seconds: a signal is honoured at the next slot, not at the cycle's end).
  int next_slot = 0;
  KineticIntegrals partial_cycle;
  double partial_zmax = -1e300;

  RunLoop(Backend& b, const Scene& s, const RunOptions& o)
      : scene(s),
        backend(b),
        options(o),
        drive(s),
        K(s.samples_per_cycle),
        period(1.0 / s.nu),
        t0(b.time()),
        eq_cycles(std::lround(s.equilibrate_cycles)),
        avg_cycles(std::lround(s.average_cycles)),
        total_cycles(eq_cycles + avg_cycles),
        obs(static_cast<int>(K * avg_cycles)),
        layer(s, static_cast<int>(K * avg_cycles)),
        phases(K),
        // A run on a backend that has already run (a ramp's later windows, a continued simulation) averages
        // from here, not from the backend's start.
        integrals_before(b.kinetic_integrals()) {
    rows.reserve(total_cycles);
    const Counters before = b.counters();
    for (const WorkRate& rate : work_rates())
      if (auto it = before.find(rate.counter); it != before.end() && it->second != 0)
        work_before[rate.counter] = it->second;
  }

  void save(ArchiveWriter& a) const {
    a.put("format", checkpoint_format());
    a.put("physics", kPhysicsVersion);
    a.put("revision", std::string(git_revision()));
    a.put("scene", serialize_scene(scene));
    a.put("backend", backend.name());
    a.put("command", options.command_line);
    a.put("options", std::vector<double>{options.snapshot_every_cycles, options.checkpoint_every_cycles,
                                         double(options.trace_positions), double(options.trajectory)});
    // The run's start, in the header: resume builds the backend at it, so t0 = backend.time() holds again.
    a.put("start_time", t0);
    a.put("run.next_cycle", next_cycle);
    a.put("run.wall_before", wall_before);
    a.put("run.initial_speed_bound", initial_speed_bound);
    a.put("run.rows", rows);
    a.put("run.integrals_before", integrals_before.values());
    a.put("run.next_slot", next_slot);
    a.put("run.partial_cycle", partial_cycle.values());
    a.put("run.partial_zmax", partial_zmax);
    std::vector<double> before;
    for (const WorkRate& rate : work_rates())
      before.push_back(work_before.count(rate.counter) ? work_before.at(rate.counter) : 0.0);
    a.put("run.work_before", before);
    obs.save(a);
    layer.save(a);
    phases.save(a);
    backend.save(a);
  }

  void load(ArchiveReader& a) {
    a.get("run.next_cycle", next_cycle);
    a.get("run.wall_before", wall_before);
    a.get("run.initial_speed_bound", initial_speed_bound);
    a.get("run.rows", rows);
    if (next_cycle < 0 || next_cycle > total_cycles || rows.size() != static_cast<size_t>(next_cycle))
      a.fail("run progress disagrees with the scene's cycles");
    integrals_before = get_integrals(a, "run.integrals_before");
    a.get("run.next_slot", next_slot);
    if (next_slot < 0 || next_slot >= K || (next_slot > 0 && next_cycle >= total_cycles))
      a.fail("run slot disagrees with the scene's samples_per_cycle");
    partial_cycle = get_integrals(a, "run.partial_cycle");
    a.get("run.partial_zmax", partial_zmax);
    std::vector<double> before;
    a.get("run.work_before", before);
    if (before.size() != work_rates().size()) a.fail("run work counters have the wrong length");
    work_before.clear();
    for (size_t k = 0; k < before.size(); ++k)
      if (before[k] != 0) work_before[work_rates()[k].counter] = before[k];
    obs.load(a);
    layer.load(a);
    phases.load(a);
    backend.load(a);
    if (!a.at_end()) a.fail("trailing data");
    // The backend must stand where the loop left it: the end of slot next_slot - 1 of cycle next_cycle (the
    // loop's own expression for it).
    double expected = t0 + (next_cycle + static_cast<double>(next_slot) / K) * period;
    if (backend.time() != expected) a.fail("backend time disagrees with the run's progress");
  }

  static KineticIntegrals get_integrals(ArchiveReader& a, const char* tag) {
    std::vector<double> v;
    a.get(tag, v);
    KineticIntegrals k;
    if (!k.assign(v)) a.fail(std::string(tag) + " has the wrong length");
    return k;
  }

  void checkpoint(const std::string& name = kCheckpointFile) const {
    ArchiveWriter a;
    save(a);
    // The previous checkpoint stays in place until the new one is complete (rename is atomic).
    write_atomically(options.out_dir + "/" + name, [&](std::ostream& out) { out << seal(a.bytes()); });
  }

  // Backend-independent watchdogs on every sample: non-finite values, a speed the drive cannot explain, a
  // sphere through the plate. The run stops with IntegrityError; the last periodic checkpoint stays in place.
  void check_sample(const State& s, double t) const {
    // Without a plate nothing holds the layer up: free fall gains g t, which is no error of the integration.
    const double free_fall = scene.plate ? 0.0 : scene.g * (t - t0);
    const double speed_limit =
        std::max({1.0, 100 * drive.max_amplitude() * drive.omega(), 10 * initial_speed_bound}) + free_fall;
    const double floor = scene.plate ? drive.plate_height(t) - scene.R : -INFINITY;
    const double limit2 = speed_limit * speed_limit;
    auto passes = [&](int i) {
      const double v2 = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
      return std::abs(v2 + s.x[i] + s.y[i] + s.z[i]) <= DBL_MAX && v2 <= limit2 && s.z[i] >= floor;  // finite
    };
    // A branch-free count first (it vectorises); the loop that names the sphere runs only on a failure.
    int failures = 0;
    for (int i = 0; i < s.size(); ++i) failures += !passes(i);
    if (failures == 0) return;
    for (int i = 0; i < s.size(); ++i) {
      if (passes(i)) continue;
      const double v2 = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
      const bool finite = std::isfinite(v2 + s.x[i] + s.y[i] + s.z[i]);
      std::ostringstream
          msg;  // only on the way out: a stream per sphere per sample costs more than the physics
      msg << std::setprecision(4) << "watchdog: sphere " << i << " at t = " << t << " s ";
      if (!finite)
        msg << "has a non-finite position or velocity; the integration is unstable (soft: lower dt)";
      else if (v2 > limit2)
        msg << "moves at " << std::sqrt(v2) << " m/s, beyond the " << speed_limit
            << " m/s the drive can explain (100 A omega" << (scene.plate ? "" : " plus free fall g t")
            << "); the integration gains energy: lower dt (soft) or "
               "check e <= 1";
      else
        msg << "is below the plate by " << (floor - s.z[i]) / scene.R + 1
            << " R: it passed through the plate; raise Y or lower dt (soft), or report a prediction failure "
               "(ed)";
      throw IntegrityError(msg.str());
    }
  }
  double initial_speed_bound = 0;

  std::string interrupted_message() const {
    if (options.out_dir.empty()) return "interrupted; no run directory, nothing to resume";
    std::string where = "at cycle " + std::to_string(next_cycle) + " of " + std::to_string(total_cycles);
    if (next_slot > 0)
      where = "in cycle " + std::to_string(next_cycle + 1) + " of " + std::to_string(total_cycles) +
              " (slot " + std::to_string(next_slot) + " of " + std::to_string(K) + ")";
    return "interrupted " + where + "; continue with: shaker resume " + options.out_dir;
  }
  // The finished run's state for resume --more-cycles, with the whole run's wall time, so that an
  // extension's rate counts every step it reports.
  void save_for_extension(double wall_seconds) {
    const double saved = wall_before;
    wall_before = wall_seconds;
    checkpoint(kExtendFile);
    wall_before = saved;
  }
  // A stop between two slots of a cycle: checkpoint there (next_slot and the partial cycle set) and leave.
  [[noreturn]] void stop_here(ProgressLine& progress) {
    if (!options.out_dir.empty()) {
      double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
      wall_before += elapsed, wall_start_ = std::chrono::steady_clock::now();
      checkpoint();
    }
    progress.finish();
    throw RunInterrupted(interrupted_message());
  }
  std::chrono::steady_clock::time_point wall_start_;

  RunSummary run() {
    wall_start_ = std::chrono::steady_clock::now();
    if (next_cycle == 0) {
      const State& s0 = backend.state();
      initial_speed_bound = std::sqrt((s0.vx.square() + s0.vy.square() + s0.vz.square()).maxCoeff());
    }
    const double t_end = t0 + total_cycles * period;
    LiveFile trace;
    std::string trace_path = options.out_dir + "/positions.csv";
    if (options.trace_positions && !options.out_dir.empty()) {
      trace.open(trace_path + ".partial");
      trace << "cycle,x_m,y_m\n" << std::setprecision(8);
    }
    LiveFile live_rows;  // the rows so far (all of them again after a resume), flushed each cycle
    if (!options.out_dir.empty()) {
      live_rows.open(options.out_dir + "/observables.csv.partial");
      write_observables_header(live_rows);
      for (const auto& row : rows) write_observables_row(live_rows, row);
      live_rows.flush();
    }
    std::ofstream trajectory;
    const long snapshot_every =
        options.snapshot_every_cycles > 0 ? std::max(1L, std::lround(options.snapshot_every_cycles)) : 0;
    if (options.trajectory && snapshot_every && !options.out_dir.empty())
      trajectory = open_trajectory(options.out_dir + "/trajectory.xyz", next_cycle / snapshot_every, scene.N);
    ProgressLine progress(!options.quiet, period, options.progress_every_seconds);
    const long every =
        options.checkpoint_every_cycles > 0 ? std::max(1L, std::lround(options.checkpoint_every_cycles)) : 0;
    const int n = scene.N;
    const double slot_length = period / K, grid = backend.stop_grid();
    for (long c = next_cycle; c < total_cycles; ++c) {
      const bool averaging = c >= eq_cycles;
      // A cycle a checkpoint stopped inside goes on from its slot with what it had gathered.
      KineticIntegrals cycle = next_slot > 0 ? partial_cycle : KineticIntegrals{};
      double zmax = next_slot > 0 ? partial_zmax : -1e300;
      const int first_slot = next_slot;
      next_slot = 0, partial_cycle = {}, partial_zmax = -1e300;
      for (int k = first_slot; k < K; ++k) {
        const double slot_start = t0 + (c + static_cast<double>(k) / K) * period;
        const double slot_end = t0 + (c + static_cast<double>(k + 1) / K) * period;
        if (averaging) phases.add_strobe(k, backend.state());
        // The state sample at a dithered phase within the slot (on the backend's step grid, so that stopping
        // does not change the trajectory): fixed phases alias a layer moving in step with the plate.
        const double u = slot_dither(scene.seed, static_cast<std::uint64_t>(c) * K + k);
        const double t = grid > 0 ? slot_start + std::floor(u * std::round(slot_length / grid)) * grid
                                  : slot_start + u * slot_length;
        backend.advance_to(t);
        const State& s = backend.state();
        check_sample(s, t);
        for (int i = 0; i < s.size(); ++i) zmax = std::max(zmax, s.z[i]);
        if (averaging) {
          obs.sample(s, drive.plate_velocity(t));
          layer.sample(s, drive.plate_height(t), drive.plate_velocity(t), k == 0);
          if (trace.is_open() && k == 0)
            for (int i = 0; i < s.size(); ++i) trace << c << "," << s.x[i] << "," << s.y[i] << "\n";
        }
        // The time averages: the backend's exact integrals over the slot.
        backend.advance_to(slot_end);
        const KineticIntegrals now = backend.kinetic_integrals(), slot = now - integrals_before;
        integrals_before = now;
        cycle += slot;
        if (averaging) {
          const double duration = slot_end - slot_start;
          obs.add_interval(slot, duration, n);
          layer.add_interval(slot, duration, n);
          phases.add_interval(k, slot, duration, n);
        }
        if (k + 1 < K && g_stop_signal.load() != 0) {
          next_cycle = c, next_slot = k + 1, partial_cycle = cycle, partial_zmax = zmax;
          stop_here(progress);
        }
      }
      const double sphere_seconds = n * period, components = 2 * sphere_seconds;
      const double m2 = cycle.horizontal_square / components, m4 = cycle.horizontal_fourth / components;
      rows.push_back({double(c), t0 + c * period, drive.gamma(t0 + c * period),
                      cycle.horizontal_square / sphere_seconds, 2 * cycle.vertical_square / sphere_seconds,
                      m2 > 0 ? m4 / (m2 * m2) : 0.0, cycle.with_plate_time / sphere_seconds, zmax,
                      averaging});
      if (live_rows.is_open()) write_observables_row(live_rows, rows.back()), live_rows.flush();
      if (!options.out_dir.empty() && snapshot_every && (c + 1) % snapshot_every == 0) {
        if (trajectory.is_open()) {
          write_xyz(trajectory, backend.state(), frame_comment(drive, scene.nu, backend.time()));
          trajectory.flush();
        } else {
          std::ostringstream name;
          name << options.out_dir << "/snapshot_" << std::setw(7) << std::setfill('0') << (c + 1) << ".xyz";
          write_xyz_file(name.str(), backend.state(), frame_comment(drive, scene.nu, backend.time()));
        }
      }
      next_cycle = c + 1;
      const bool stop = g_stop_signal.load() != 0;
      if (!options.out_dir.empty() &&
          ((every && next_cycle % every == 0 && next_cycle < total_cycles) || stop)) {
        double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
        wall_before += elapsed, wall_start_ = std::chrono::steady_clock::now();
        checkpoint();
      }
      if (stop) {
        progress.finish();
        throw RunInterrupted(interrupted_message());
      }
      progress.update(backend.time(), t_end, drive.gamma(backend.time()), backend.counters());
    }
    backend.advance_to(t_end);
    progress.finish();
    live_rows.close();  // write_outputs writes observables.csv whole, through the same .partial name
    RunSummary r;
    // Gamma at the middle of the averaging window, from the drive (so that an extended run reports the
    // window it now has); 0 without one.
    r.gamma = avg_cycles > 0 ? drive.gamma(t0 + (eq_cycles + 0.5 * avg_cycles) * period) : 0.0;
    r.T_H = obs.horizontal_temperature();
    r.T_V = obs.vertical_temperature();
    r.kurtosis = obs.kurtosis();
    r.max_height = obs.max_height();
    r.samples = obs.samples();
    read_layer(layer, rows, n, r);
    r.vx_histogram = obs.vx_histogram();
    r.vz_histogram = obs.vz_histogram();
    if (trace.is_open()) {
      trace.close();
      std::filesystem::rename(trace_path + ".partial", trace_path);
    }
    r.counters = backend.counters();
    for (const auto& [name, value] : work_before) r.counters[name + "_before_run"] = value;
    r.simulated_seconds = t_end - t0;
    r.wall_seconds =
        wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    if (!options.out_dir.empty()) {
      // The finished run's complete state, before summary.json marks the directory complete: what
      // resume --more-cycles continues from.
      if (options.extendable && !options.trace_positions) save_for_extension(r.wall_seconds);
      write_outputs(options.out_dir, backend, scene, r, obs, phases, rows, options);
      std::filesystem::remove(options.out_dir + "/" + kCheckpointFile);
    }
    return r;
  }
};

}  // namespace

void request_stop(int signal_number) {
  g_stop_signal.store(signal_number);
}
int stop_signal() {
  return g_stop_signal.load();
}

RunSummary run_scene(Backend& backend, const Scene& scene, const RunOptions& options) {
  if (!options.out_dir.empty()) std::filesystem::create_directories(options.out_dir);
  RunLoop loop(backend, scene, options);
  return loop.run();
}

CheckpointHeader read_checkpoint_header(ArchiveReader& a) {
  CheckpointHeader h;
  std::string format, scene;
  a.get("format", format);
  if (format != checkpoint_format())
    a.fail("its format is '" + format + "', this shaker reads '" + checkpoint_format() +
           "' (the file layout changed; finish the run with the shaker that wrote it)");
  int physics = 0;
  std::string revision;
  a.get("physics", physics);
  a.get("revision", revision);
  if (physics != kPhysicsVersion)
    a.fail("written by revision " + revision + " with physics version " + std::to_string(physics) +
           ", this shaker has physics version " + std::to_string(kPhysicsVersion) +
           " (the dynamics changed, so resuming would not continue the same trajectory; finish the run with "
           "the shaker that wrote it)");
  a.get("scene", scene);
  a.get("backend", h.backend);
  a.get("command", h.command_line);
  std::vector<double> o;
  a.get("options", o);
  if (o.size() != 4) a.fail("options field has the wrong length");
  h.options.snapshot_every_cycles = o[0], h.options.checkpoint_every_cycles = o[1],
  h.options.trace_positions = o[2] != 0, h.options.trajectory = o[3] != 0;
  h.options.command_line = h.command_line;
  a.get("start_time", h.start_time);
  std::istringstream lines(scene);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) h.scene_overrides.push_back(line);
  return h;
}

RunSummary resume_scene(Backend& backend, const Scene& scene, const RunOptions& options,
                        ArchiveReader& rest) {
  RunLoop loop(backend, scene, options);
  loop.load(rest);
  return loop.run();
}

}  // namespace shaker
