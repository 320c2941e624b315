// The run loop: equilibrate, then average, slot by slot and cycle by cycle, with checkpoints at cycle and
// slot boundaries (core/run_loop.hpp lists what it carries).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "core/layer_summary.hpp"
#include "core/run_fields.hpp"
#include "core/run_loop.hpp"
#include "core/sample_watchdog.hpp"
#include "core/spring_dashpot.hpp"
#include "core/xyz_io.hpp"

namespace shaker {

namespace {

std::atomic<int> g_stop_signal{0};

// A uniform number in [0, 1) for sample slot `slot` of a run with this seed: the dithered phase of its state
// sample. A hash, not a stream, so that a resumed run draws the same phases without storing a generator.
double slot_dither(std::uint64_t seed, std::uint64_t slot) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + slot + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace

RunLoop::RunLoop(Backend& b, const Scene& s, const RunOptions& o)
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
  long_slots = s.N * (period / K) / time_step(s) > 1e7;
  const Counters before = b.counters();
  for (const WorkRate& rate : work_rates())
    if (auto it = before.find(rate.counter); it != before.end() && it->second != 0)
      work_before[rate.counter] = it->second;
}

std::string RunLoop::interrupted_message() const {
  if (options.out_dir.empty()) return "interrupted; no run directory, nothing to resume";
  std::string where = "at cycle " + std::to_string(next_cycle) + " of " + std::to_string(total_cycles);
  if (next_slot > 0 || slot_stage > 0)
    where = "in cycle " + std::to_string(next_cycle + 1) + " of " + std::to_string(total_cycles) +
            (slot_stage > 0 ? " (inside slot " + std::to_string(next_slot + 1)
                            : " (slot " + std::to_string(next_slot)) +
            " of " + std::to_string(K) + ")";
  return "interrupted " + where + "; continue with: shaker resume " + options.out_dir;
}

void RunLoop::add_wall_time() {
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  wall_before += elapsed, wall_start = std::chrono::steady_clock::now();
}

void RunLoop::stop_here() {
  if (!options.out_dir.empty()) {
    add_wall_time();
    checkpoint();
  }
  if (progress) progress->finish();
  throw RunInterrupted(interrupted_message());
}

void RunLoop::open_files(RunFiles& files) const {
  files.trace_path = options.out_dir + "/positions.csv";
  if (options.trace_positions && !options.out_dir.empty()) {
    files.trace.open(files.trace_path + ".partial");
    files.trace << "cycle,x_m,y_m\n" << std::setprecision(8);
  }
  if (!options.out_dir.empty()) {  // the rows so far (all of them again after a resume), flushed each cycle
    files.live_rows.open(options.out_dir + "/observables.csv.partial");
    write_observables_header(files.live_rows);
    for (const auto& row : rows) write_observables_row(files.live_rows, row);
    files.live_rows.flush();
  }
  files.snapshot_every =
      options.snapshot_every_cycles > 0 ? std::max(1L, std::lround(options.snapshot_every_cycles)) : 0;
  if (options.trajectory && files.snapshot_every && !options.out_dir.empty())
    files.trajectory =
        open_trajectory(options.out_dir + "/trajectory.xyz", next_cycle / files.snapshot_every, scene.N);
}

bool RunLoop::advance_watching(double slot_start, double target) {
  if (!long_slots) {
    backend.advance_to(target);
    return true;
  }
  const double grid = backend.stop_grid(), slot_length = period / K;
  const double piece =
      grid > 0 ? std::max(1.0, std::floor(std::round(slot_length / grid) / 16)) * grid : slot_length / 16;
  for (long j = 1;; ++j) {
    const double boundary = slot_start + static_cast<double>(j) * piece;
    if (boundary >= target) break;
    if (boundary <= backend.time()) continue;
    backend.advance_to(boundary);
    if (g_stop_signal.load() != 0) return false;
    report_progress();
  }
  backend.advance_to(target);
  return true;
}

bool RunLoop::run_slot(long c, int k, int stage, KineticIntegrals& cycle, double& zmax, RunFiles& files) {
  const bool averaging = c >= eq_cycles;
  const int n = scene.N;
  const double slot_length = period / K, grid = backend.stop_grid();
  const double slot_start = t0 + (c + static_cast<double>(k) / K) * period;
  const double slot_end = t0 + (c + static_cast<double>(k + 1) / K) * period;
  if (stage == 0 && averaging) phases.add_strobe(k, backend.state());
  if (stage < 2) {
    // The state sample at a dithered phase within the slot (on the backend's step grid, so that stopping
    // does not change the trajectory): fixed phases alias a layer moving in step with the plate.
    const double u = slot_dither(scene.seed, static_cast<std::uint64_t>(c) * K + k);
    const double t = grid > 0 ? slot_start + std::floor(u * std::round(slot_length / grid)) * grid
                              : slot_start + u * slot_length;
    if (!advance_watching(slot_start, t)) return slot_stage = 1, false;
    const State& s = backend.state();
    SampleWatchdog{scene, drive, t0, initial_speed_bound}.check(s, t);
    for (int i = 0; i < s.size(); ++i) zmax = std::max(zmax, s.z[i]);
    if (averaging) {
      obs.sample(s, drive.plate_velocity(t));
      layer.sample(s, drive.plate_height(t), drive.plate_velocity(t), k == 0);
      if (files.trace.is_open() && k == 0)
        for (int i = 0; i < s.size(); ++i) files.trace << c << "," << s.x[i] << "," << s.y[i] << "\n";
    }
  }
  // The time averages: the backend's exact integrals over the slot.
  if (!advance_watching(slot_start, slot_end)) return slot_stage = 2, false;
  const KineticIntegrals now = backend.kinetic_integrals(), slot = now - integrals_before;
  integrals_before = now;
  cycle += slot;
  if (averaging) {
    const double duration = slot_end - slot_start;
    obs.add_interval(slot, duration, n);
    layer.add_interval(slot, duration, n);
    phases.add_interval(k, slot, duration, n);
  }
  report_progress();
  return true;
}

void RunLoop::report_progress() const {
  if (progress) progress->update(backend.time(), t_end, drive.gamma(backend.time()), backend.counters());
}

bool RunLoop::end_cycle(long c, const KineticIntegrals& cycle, double zmax, RunFiles& files) {
  const double sphere_seconds = scene.N * period, components = 2 * sphere_seconds;
  const double m2 = cycle.horizontal_square / components, m4 = cycle.horizontal_fourth / components;
  rows.push_back({double(c), t0 + c * period, drive.gamma(t0 + c * period),
                  cycle.horizontal_square / sphere_seconds, 2 * cycle.vertical_square / sphere_seconds,
                  m2 > 0 ? m4 / (m2 * m2) : 0.0, cycle.with_plate_time / sphere_seconds, zmax,
                  c >= eq_cycles});
  if (files.live_rows.is_open()) write_observables_row(files.live_rows, rows.back()), files.live_rows.flush();
  if (!options.out_dir.empty() && files.snapshot_every && (c + 1) % files.snapshot_every == 0) {
    if (files.trajectory.is_open()) {
      write_xyz(files.trajectory, backend.state(), frame_comment(drive, scene.nu, backend.time()));
      files.trajectory.flush();
    } else {
      std::ostringstream name;
      name << options.out_dir << "/snapshot_" << std::setw(7) << std::setfill('0') << (c + 1) << ".xyz";
      write_xyz_file(name.str(), backend.state(), frame_comment(drive, scene.nu, backend.time()));
    }
  }
  next_cycle = c + 1;
  const bool stop = g_stop_signal.load() != 0;
  const long every =
      options.checkpoint_every_cycles > 0 ? std::max(1L, std::lround(options.checkpoint_every_cycles)) : 0;
  if (!options.out_dir.empty() && ((every && next_cycle % every == 0 && next_cycle < total_cycles) || stop)) {
    add_wall_time();
    checkpoint();
  }
  return !stop;
}

RunSummary RunLoop::run() {
  wall_start = std::chrono::steady_clock::now();
  if (next_cycle == 0) {
    const State& s0 = backend.state();
    initial_speed_bound = std::sqrt((s0.vx.square() + s0.vy.square() + s0.vz.square()).maxCoeff());
  }
  t_end = t0 + total_cycles * period;
  RunFiles files;
  open_files(files);
  ProgressLine line(!options.quiet, period, options.progress_every_seconds);
  progress = &line;
  struct Forget {
    ProgressLine*& line;
    ~Forget() { line = nullptr; }
  } forget{progress};
  report_progress();  // the rates' start: the first line can come within the first slot
  for (long c = next_cycle; c < total_cycles; ++c) {
    // A cycle a checkpoint stopped inside goes on from its slot, and within it, with what it had gathered.
    const bool inside = next_slot > 0 || slot_stage > 0;
    KineticIntegrals cycle = inside ? partial_cycle : KineticIntegrals{};
    double zmax = inside ? partial_zmax : -1e300;
    const int first_slot = next_slot, first_stage = slot_stage;
    next_slot = 0, slot_stage = 0, partial_cycle = {}, partial_zmax = -1e300;
    for (int k = first_slot; k < K; ++k) {
      // A stop inside the slot goes on from within it (slot_stage set), one between slots from the next.
      const bool inside_slot = !run_slot(c, k, k == first_slot ? first_stage : 0, cycle, zmax, files);
      if (inside_slot || (k + 1 < K && g_stop_signal.load() != 0)) {
        next_cycle = c, next_slot = inside_slot ? k : k + 1, partial_cycle = cycle, partial_zmax = zmax;
        stop_here();
      }
    }
    if (!end_cycle(c, cycle, zmax, files)) {
      line.finish();
      throw RunInterrupted(interrupted_message());
    }
    report_progress();
  }
  backend.advance_to(t_end);
  line.finish();
  files.live_rows.close();  // write_outputs writes observables.csv whole, through the same .partial name
  return summarize(files);
}

RunSummary RunLoop::summarize(RunFiles& files) {
  RunSummary r;
  // Gamma at the middle of the averaging window, from the drive (so that an extended run reports the window
  // it now has); 0 without one.
  r.gamma = avg_cycles > 0 ? drive.gamma(t0 + (eq_cycles + 0.5 * avg_cycles) * period) : 0.0;
  r.T_H = obs.horizontal_temperature();
  r.T_V = obs.vertical_temperature();
  r.kurtosis = obs.kurtosis();
  r.max_height = obs.max_height();
  r.samples = obs.samples();
  read_layer(layer, rows, scene.N, r);
  r.vx_histogram = obs.vx_histogram();
  r.vz_histogram = obs.vz_histogram();
  if (files.trace.is_open()) {
    files.trace.close();
    std::filesystem::rename(files.trace_path + ".partial", files.trace_path);
  }
  r.counters = backend.counters();
  r.diagnostics = backend.diagnostics();
  r.law = backend.law_parameters();
  for (const auto& [name, value] : work_before) r.counters[name + "_before_run"] = value;
  r.simulated_seconds = (t0 + total_cycles * period) - t0;  // the loop's own end, as the backend reached it
  r.wall_seconds =
      wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (!options.out_dir.empty()) {
    // The finished run's complete state, before summary.json marks the directory complete: what resume
    // --more-cycles continues from.
    if (options.extendable && !options.trace_positions) save_for_extension(r.wall_seconds);
    write_outputs(options.out_dir, backend, scene, r, obs, phases, rows, options);
    std::filesystem::remove(options.out_dir + "/" + kCheckpointFile);
  }
  return r;
}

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

}  // namespace shaker
