#include "core/sweep.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/archive.hpp"
#include "core/atomic_file.hpp"
#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/input_file.hpp"
#include "core/json_records.hpp"
#include "core/live_file.hpp"
#include "core/run_fields.hpp"

namespace shaker {

std::vector<double> default_sweep_gammas() {
  return {6,    5,    4,   3,    2.5,  2,    1.7,  1.4, 1.2,  1.1, 1.0,  0.95, 0.9,
          0.86, 0.83, 0.8, 0.78, 0.76, 0.74, 0.72, 0.7, 0.65, 0.6, 0.55, 0.5};
}

std::vector<double> quick_sweep_gammas() {
  return {6, 3, 2, 1.4, 1.1, 1.0, 0.9, 0.85, 0.8, 0.76, 0.72, 0.65, 0.6};
}

namespace {
std::string point_dir(const std::string& out, int index, double gamma) {
  if (out.empty()) return "";
  std::ostringstream name;
  name << out << "/point_" << std::setw(2) << std::setfill('0') << index << "_Gamma_" << std::fixed
       << std::setprecision(3) << gamma;
  return name.str();
}
bool traced(const SweepOptions& o, double gamma) {
  for (double g : o.trace_gammas)
    if (std::abs(g - gamma) < 1e-9) return true;
  return false;
}
}  // namespace

namespace {

constexpr const char* kSweepFormat = "shaker sweep checkpoint 5";

std::vector<std::string> overrides_of(const Scene& scene) {
  std::vector<std::string> o;
  for (const auto& [key, value] : scene.raw) o.push_back(key + "=" + value);
  return o;
}

void put_state(ArchiveWriter& a, const State& s) {
  for (const Eigen::ArrayXd* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz})
    a.put("state", std::vector<double>(v->data(), v->data() + v->size()));
  a.put("state.time", s.time), a.put("state.box", s.box), a.put("state.radius", s.radius);
}
void get_state(ArchiveReader& a, State& s, int n) {
  s.resize(n);
  for (Eigen::ArrayXd* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz}) {
    std::vector<double> values;
    a.get("state", values);
    if (static_cast<int>(values.size()) != n) a.fail("a state of another sphere count");
    std::copy(values.begin(), values.end(), v->data());
  }
  a.get("state.time", s.time), a.get("state.box", s.box), a.get("state.radius", s.radius);
}

// Where a sweep stands: the points done, and what the next starts from.
struct SweepProgress {
  std::vector<SweepPoint> points;
  State state;             // quasi-static: the last finished point's final state (the initial one before)
  Scene ramp_scene;        // ramp: the protocol's scene, fixed at the start
  bool resuming = false;   // the next point may have a checkpoint of its own
  double wall_before = 0;  // s, spent before this process
};

void save_progress(const Scene& base, const SweepOptions& o, const SweepProgress& p, double wall) {
  if (o.out_dir.empty()) return;
  ArchiveWriter a;
  a.put("format", std::string(kSweepFormat));
  a.put("backend", o.backend);
  a.put("scene", static_cast<std::uint64_t>(base.raw.size()));
  for (const auto& kv : overrides_of(base)) a.put("key", kv);
  a.put("mode", static_cast<int>(o.mode));
  a.put("gammas", o.gammas);
  a.put("gamma_min", o.gamma_min);
  a.put("trace_gammas", o.trace_gammas);
  a.put("ramp_scene", static_cast<std::uint64_t>(p.ramp_scene.raw.size()));
  for (const auto& kv : overrides_of(p.ramp_scene)) a.put("key", kv);
  a.put("points", static_cast<std::uint64_t>(p.points.size()));
  for (const auto& point : p.points) {
    a.put("gamma", point.gamma);
    put_run_summary(a, point.run);
  }
  a.put("n", p.state.size());
  put_state(a, p.state);
  a.put("wall", wall);
  write_atomically(o.out_dir + "/" + kSweepCheckpointFile,
                   [&](std::ostream& out) { out << seal(a.bytes()); });
}

std::vector<std::string> get_overrides(ArchiveReader& a, const char* tag) {
  std::uint64_t n = 0;
  a.get(tag, n);
  if (n > 1000) a.fail("too many scene keys");
  std::vector<std::string> o(n);
  for (auto& kv : o) a.get("key", kv);
  return o;
}

// The header (backend, scene, options) and, when `progress` is given, the rest.
SweepCheckpointHeader read_progress(const std::string& dir, SweepProgress* progress) {
  const std::string path = dir + "/" + kSweepCheckpointFile;
  ArchiveReader a(read_sealed_file(path, "a sweep checkpoint"), path);
  std::string format;
  a.get("format", format);
  if (format != kSweepFormat)
    a.fail("its format is '" + format + "', this shaker reads '" + kSweepFormat + "'");
  SweepCheckpointHeader h;
  a.get("backend", h.backend);
  h.scene = default_scene(get_overrides(a, "scene"));
  int mode = 0;
  a.get("mode", mode);
  if (mode < 0 || mode > 2) a.fail("unknown sweep mode");
  h.options.mode = static_cast<SweepMode>(mode);
  a.get("gammas", h.options.gammas);
  a.get("gamma_min", h.options.gamma_min);
  a.get("trace_gammas", h.options.trace_gammas);
  h.options.backend = h.backend;
  h.options.out_dir = dir;
  if (!progress) return h;
  const auto ramp = get_overrides(a, "ramp_scene");
  if (!ramp.empty()) progress->ramp_scene = default_scene(ramp);
  std::uint64_t n = 0;
  a.get("points", n);
  if (n > h.options.gammas.size() + 100000) a.fail("too many points");
  progress->points.resize(n);
  for (auto& point : progress->points) {
    a.get("gamma", point.gamma);
    get_run_summary(a, point.run);
  }
  int spheres = 0;
  a.get("n", spheres);
  if (spheres != h.scene.N) a.fail("its state is not of the scene's N");
  get_state(a, progress->state, spheres);
  a.get("wall", progress->wall_before);
  if (!a.at_end()) a.fail("trailing bytes");
  progress->resuming = true;
  return h;
}

// One point, and the backend it leaves: from the point's own checkpoint when the sweep resumes into it, else
// from `state`. A checkpoint's backend is built at that run's start time, then loaded.
RunSummary run_point(const BackendFactory& make, const Scene& scene, const RunOptions& run,
                     bool from_checkpoint, const State& state, std::unique_ptr<Backend>& backend) {
  if (!from_checkpoint) {
    backend = make(scene, state);
    return run_scene(*backend, scene, run);
  }
  const std::string path = run.out_dir + "/" + kCheckpointFile;
  ArchiveReader a(read_sealed_file(path, "a checkpoint"), path);
  const CheckpointHeader header = read_checkpoint_header(a);
  backend = make(scene, placeholder_state(scene, header.start_time));
  return resume_scene(*backend, scene, run, a);
}
bool has_checkpoint(const RunOptions& run) {
  return !run.out_dir.empty() && std::filesystem::exists(run.out_dir + "/" + kCheckpointFile);
}
// The directory of point `index` (point_NN_Gamma_*) that holds a checkpoint, or "".
std::string window_with_checkpoint(const std::string& out, int index) {
  if (out.empty() || !std::filesystem::is_directory(out)) return "";
  const std::string named = point_dir(out, index, 0), prefix = named.substr(0, named.rfind('_') + 1);
  for (const auto& e : std::filesystem::directory_iterator(out))
    if (e.path().string().rfind(prefix, 0) == 0 && std::filesystem::exists(e.path() / kCheckpointFile))
      return e.path().string();
  return "";
}
bool has_checkpoint_like(const std::string& out, int index) {
  return !window_with_checkpoint(out, index).empty();
}

// The ramp's scene, from a state at `time`: held at its starting amplitude until `equilibrate_cycles` have
// passed, ending at a three-quarter cycle where cos(omega t) = 0.
Scene ramp_scene(const Scene& base, const SweepOptions& o, double time) {
  const std::string hold =
      "ramp_hold_cycles=" + exact_value((std::floor(time * base.nu) - 0.25) + base.equilibrate_cycles);
  if (o.mode == SweepMode::up_ramp)
    return with_keys(base, {"protocol=up_ramp", "ramp_from_Gamma=" + exact_value(o.gamma_min), hold});
  return with_keys(base, {"protocol=ramp", hold});
}

SweepResult sweep_from(const BackendFactory& make, const Scene& base, const SweepOptions& o,
                       SweepProgress progress) {
  auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return progress.wall_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  SweepResult result;
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  // The table grows point by point while the sweep goes (sweep.csv.partial); write_sweep writes it whole.
  LiveFile live_table;
  if (!o.out_dir.empty()) {
    live_table.open(o.out_dir + "/sweep.csv.partial");
    live_table << sweep_csv_header();
    for (const auto& p : progress.points) live_table << sweep_csv_row(p.gamma, p.run);
    live_table << std::flush;
  }
  auto add_point = [&](double gamma, const RunSummary& summary) {
    progress.points.push_back({gamma, summary});
    if (live_table.is_open()) live_table << sweep_csv_row(gamma, summary) << std::flush;
  };
  if (o.mode == SweepMode::quasistatic) {
    save_progress(base, o, progress, elapsed());
    for (size_t index = progress.points.size(); index < o.gammas.size(); ++index) {
      const double gamma = o.gammas[index];
      const Scene scene = with_keys(base, {"Gamma=" + exact_value(gamma), "protocol=constant"});
      RunOptions run;
      run.quiet = o.quiet;
      run.out_dir = point_dir(o.out_dir, static_cast<int>(index), gamma);
      run.trace_positions = traced(o, gamma);
      std::unique_ptr<Backend> backend;
      RunSummary summary =
          run_point(make, scene, run, progress.resuming && has_checkpoint(run), progress.state, backend);
      progress.resuming = false;
      add_point(gamma, summary);
      progress.state = backend->state();
      save_progress(base, o, progress, elapsed());
      if (!o.quiet) std::fprintf(stderr, "  Gamma = %.3f  T_H = %.4g m^2/s^2\n", gamma, summary.T_H.value);
    }
  } else {
    const bool up = o.mode == SweepMode::up_ramp;
    if (!progress.resuming) progress.ramp_scene = ramp_scene(base, o, progress.state.time);
    const Scene& scene = progress.ramp_scene;
    save_progress(base, o, progress, elapsed());
    std::unique_ptr<Backend> backend;
    Drive drive(scene);
    int index = static_cast<int>(progress.points.size());
    // One backend throughout: a window interrupted by a signal holds the backend in its checkpoint.
    if (index == 0 && !(progress.resuming && has_checkpoint_like(o.out_dir, 0)))
      backend = make(scene, progress.state);
    bool first = index == 0;
    for (;;) {
      const Scene window =
          with_keys(scene, {"equilibrate_cycles=" + exact_value(first ? base.equilibrate_cycles : 0)});
      RunOptions run;
      run.quiet = o.quiet;
      if (!backend) {
        // Resuming into window `index`: its directory (named by a Gamma only the run
        // knew) holds a checkpoint.
        run.out_dir = window_with_checkpoint(o.out_dir, index);
        if (run.out_dir.empty())
          throw InputError(o.out_dir + ": the ramp's window " + std::to_string(index) +
                           " left no checkpoint (stopped other than by a signal); run the sweep again");
        RunSummary summary = run_point(make, window, run, true, progress.state, backend);
        ++index;
        add_point(summary.gamma, summary);
        save_progress(base, o, progress, elapsed());
        first = false;
        continue;
      }
      const double gamma_now = drive.gamma(backend->time());
      if (up ? !(gamma_now < scene.Gamma) : !(gamma_now > o.gamma_min)) break;
      double gamma_mid =
          drive.gamma(backend->time() + (window.equilibrate_cycles + 0.5 * window.average_cycles) / scene.nu);
      run.out_dir = point_dir(o.out_dir, index++, gamma_mid);
      RunSummary summary = run_scene(*backend, window, run);
      add_point(summary.gamma, summary);
      save_progress(base, o, progress, elapsed());
      first = false;
    }
  }
  result.points = progress.points;
  analyse_sweep(result);
  result.wall_seconds = elapsed();
  if (!o.out_dir.empty()) std::filesystem::remove(o.out_dir + "/" + kSweepCheckpointFile);
  return result;
}

}  // namespace

const SweepPoint* nearest_point(const SweepResult& r, double gamma) {
  const SweepPoint* best = nullptr;
  for (const auto& p : r.points)
    if (!best || std::abs(p.gamma - gamma) < std::abs(best->gamma - gamma)) best = &p;
  return best;
}

void analyse_sweep(SweepResult& result) {
  std::vector<double> g, th, err, p0, p0_err, chi, chi_err;
  for (const auto& p : result.points) {
    g.push_back(p.gamma), th.push_back(p.run.T_H.value), err.push_back(p.run.T_H.error);
    p0.push_back(p.run.with_plate.value), p0_err.push_back(p.run.with_plate.error);
    chi.push_back(p.run.with_plate_susceptibility.value),
        chi_err.push_back(p.run.with_plate_susceptibility.error);
  }
  result.fit = fit_critical_point(g, th, err);
  result.markers = transition_markers(g, th, err, p0, p0_err, chi, chi_err);
}

SweepResult run_sweep(const BackendFactory& make, const Scene& base, const State& initial,
                      const SweepOptions& o) {
  // A fresh sweep in a directory an earlier attempt left without a checkpoint (it failed, or was killed
  // before its first): that attempt's point directories go, so that none stands beside the new points.
  namespace fs = std::filesystem;
  if (!o.out_dir.empty() && fs::is_directory(o.out_dir) &&
      !fs::exists(o.out_dir + "/" + kSweepCheckpointFile))
    for (const auto& entry : fs::directory_iterator(o.out_dir))
      if (entry.is_directory() && entry.path().filename().string().rfind("point_", 0) == 0)
        fs::remove_all(entry.path());
  SweepProgress progress;
  progress.state = initial;
  // Begin at a quarter cycle, where the plate height is zero whatever the amplitude.
  progress.state.time = (std::floor(initial.time * base.nu) + 0.25) / base.nu;
  return sweep_from(make, base, o, std::move(progress));
}

SweepCheckpointHeader read_sweep_checkpoint_header(const std::string& dir) {
  return read_progress(dir, nullptr);
}

SweepResult resume_sweep(const BackendFactory& make, const std::string& dir) {
  SweepProgress progress;
  SweepCheckpointHeader h = read_progress(dir, &progress);
  h.options.quiet = true;
  return sweep_from(make, h.scene, h.options, std::move(progress));
}

void write_sweep(const std::string& dir, const std::string& backend, const Scene& scene,
                 const SweepResult& r) {
  std::filesystem::create_directories(dir);
  write_atomically(dir + "/sweep.csv", [&](std::ostream& out) {
    out << sweep_csv_header();
    for (const auto& p : r.points) out << sweep_csv_row(p.gamma, p.run);
  });
  const std::string fit = fit_json(backend, scene, r);
  write_atomically(dir + "/fit.json", [&](std::ostream& out) { out << fit << "\n"; });
}

}  // namespace shaker
