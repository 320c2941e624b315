#include "apps/sweep_jobs.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <mutex>
#include <sstream>

#include "apps/backend_registry.hpp"
#include "apps/parallel.hpp"
#include "apps/world.hpp"
#include "core/archive.hpp"
#include "core/atomic_file.hpp"
#include "core/directory_lock.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/json_records.hpp"
#include "core/memory_budget.hpp"
#include "core/number_format.hpp"
#include "core/run.hpp"
#include "core/run_fields.hpp"

namespace shaker {

namespace {}  // namespace

std::string pack(const SweepOutcome& o) {
  ArchiveWriter a;
  a.put("error", o.error);
  a.put("points", static_cast<std::uint64_t>(o.result.points.size()));
  for (const auto& p : o.result.points) {
    a.put("gamma", p.gamma);
    put_run_summary(a, p.run);
  }
  a.put("fit", o.result.fit);
  a.put("wall_seconds", o.result.wall_seconds);
  return a.bytes();
}

std::string origin_differs(const SweepJob& job) {
  FitOrigin origin = read_fit_origin(job.dir + "/fit.json");
  if (origin.backend != job.backend) return "backend " + origin.backend + " (not " + job.backend + ")";
  std::vector<std::string> keys, only_there, only_here;
  for (const auto& [key, value] : job.scene.raw) keys.push_back(key + "=" + value);
  std::sort(keys.begin(), keys.end()), std::sort(origin.scene_keys.begin(), origin.scene_keys.end());
  std::set_difference(origin.scene_keys.begin(), origin.scene_keys.end(), keys.begin(), keys.end(),
                      std::back_inserter(only_there));
  std::set_difference(keys.begin(), keys.end(), origin.scene_keys.begin(), origin.scene_keys.end(),
                      std::back_inserter(only_here));
  if (only_there.empty() && only_here.empty()) return "";
  return "another scene (" + (only_there.empty() ? std::string("no ") + only_here[0] : only_there[0]) + ")";
}

SweepOutcome read_finished_sweep(const SweepJob& job) {
  SweepOutcome o;
  const std::string path = job.dir + "/fit.json";
  if (!std::filesystem::exists(path)) {
    o.error = "no " + path + ": the part that runs it has not finished, or it failed (see that part's log)";
    return o;
  }
  // A part run with other options (backend, N, any key) is not this command's: refused, not relabelled.
  if (const std::string differs = origin_differs(job); !differs.empty()) {
    o.error = path + " is a sweep of " + differs + ", not of this command's options";
    return o;
  }
  o.result = read_fit_json(path);
  return o;
}

SweepOutcome unpack(const std::string& bytes) {
  ArchiveReader a(bytes, "sweep result from another rank");
  SweepOutcome o;
  a.get("error", o.error);
  o.interrupted = o.error == "interrupted" || o.error == kNotStartedAfterSignal;
  std::uint64_t n = 0;
  a.get("points", n);
  o.result.points.resize(n);
  for (auto& p : o.result.points) {
    a.get("gamma", p.gamma);
    get_run_summary(a, p.run);
  }
  a.get("fit", o.result.fit);
  a.get("wall_seconds", o.result.wall_seconds);
  if (!a.at_end()) a.fail("trailing bytes");
  analyse_sweep(o.result);  // the markers again (the fit too, to the same bits)
  return o;
}

int default_threads_per_rank() {
  return std::max(1, default_jobs() / std::max(1, world::local_size()));
}

void report_interruption(const std::string& command, const std::vector<SweepOutcome>& outcomes,
                         const std::string& out) {
  int finished = 0, stopped = 0, queued = 0;
  for (const auto& o : outcomes) {
    finished += o.error.empty();
    queued += o.error == kNotStartedAfterSignal;
    stopped += o.interrupted && o.error != kNotStartedAfterSignal;
  }
  std::cerr << "shaker " << command << ": interrupted: " << finished << " of " << outcomes.size()
            << " sweeps finished, " << stopped << " interrupted, " << queued << " not started; ";
  if (command == "resume")  // resume continues the interrupted sweeps and starts those not started
    std::cerr << "continue with: shaker resume " << out << "\n";
  else if (command == "reproduce")  // its jobs continue themselves (SweepJob::continue_existing)
    std::cerr
        << "the same command run again reads the finished sweeps back, resumes the interrupted ones and "
           "starts the rest\n";
  else if (stopped > 0 && out.empty())
    std::cerr << "without --out there is nothing to resume from\n";
  else if (stopped > 0)
    std::cerr << "continue the interrupted ones with: shaker resume " << out
              << (queued ? "; the same command run again starts those not started\n" : "\n");
  else
    std::cerr << "the same command run again starts those not started\n";
}

int report_failures(const std::string& command, const std::vector<SweepJob>& jobs,
                    const std::vector<SweepOutcome>& outcomes) {
  int failures = 0;
  for (size_t k = 0; k < outcomes.size(); ++k) {
    if (outcomes[k].error.empty()) continue;
    ++failures;
    if (!outcomes[k].interrupted)
      std::cerr << "shaker " << command << ": failed: " << jobs[k].label << ": " << outcomes[k].error << "\n";
  }
  return failures;
}

int sweep_exit_status(int failures) {
  if (stop_signal() != 0) return 128 + stop_signal();
  return failures == 0 ? 0 : 3;
}

namespace {
// A finished sweep of this job in its directory: fit.json without a checkpoint beside it, of the same
// backend and scene (another's is refused rather than mixed in).
bool finished_here(const SweepJob& job) {
  namespace fs = std::filesystem;
  if (job.dir.empty() || !fs::exists(job.dir + "/fit.json") ||
      fs::exists(job.options.out_dir + "/" + kSweepCheckpointFile))
    return false;
  if (const std::string differs = origin_differs(job); !differs.empty())
    throw InputError(job.dir + ": holds a sweep of " + differs +
                     " than this command's; choose another --out");
  return true;
}
// One line as a sweep ends: its Gamma_c, why it failed, or that it was interrupted; rank < 0: one rank.
void print_progress(const SweepJob& job, const SweepOutcome& o, std::chrono::steady_clock::time_point start,
                    int rank) {
  std::ostringstream line;
  double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const CriticalFit& fit = o.result.fit;
  line << "  [" << std::fixed << std::setprecision(0) << t << " s";
  if (rank >= 0) line << ", rank " << rank;
  line << "] " << job.label << ": ";
  if (o.interrupted)
    line << "interrupted";
  else if (!o.error.empty())
    line << "FAILED: " << o.error;
  else
    line << (fit.ok ? "Gamma_c = " : "no Gamma_c fit") << std::setprecision(3)
         << (fit.ok ? with_error(fit.gamma_c, fit.gamma_c_err) : std::string()) << " ("
         << std::setprecision(0) << o.result.wall_seconds << " s" << (o.reused ? ", read back" : "") << ")";
  std::cerr << line.str() << "\n";
}
}  // namespace

std::vector<SweepOutcome> run_sweep_jobs(const std::vector<SweepJob>& jobs, int threads, bool progress,
                                         JobArrayPart part) {
  const bool split = part.count > 0;  // a job-array task: this process is one "rank" of part.count, alone
  const int rank = split ? part.index : world::rank(), ranks = split ? part.count : world::size();
  std::vector<SweepOutcome> outcomes(jobs.size());
  std::vector<ThreadTask> units;
  std::vector<size_t> mine;
  std::mutex print;
  const auto start = std::chrono::steady_clock::now();
  // A failed sweep (watchdog, bad input) keeps its message and loses its points; the others are unaffected.
  auto run_one = [&](size_t k) {
    const SweepJob& job = jobs[k];
    if (stop_signal() != 0) {  // after a signal, the queued sweeps are not started (nor listed one by one)
      outcomes[k].error = kNotStartedAfterSignal;
      outcomes[k].interrupted = true;
      return;
    }
    bool reused = false;
    try {
      if (job.continue_existing && finished_here(job)) {
        outcomes[k].result = read_finished_sweep(job.dir, job.options.mode);
        reused = outcomes[k].reused = true;
      } else if (job.continue_existing &&
                 std::filesystem::exists(job.options.out_dir + "/" + kSweepCheckpointFile)) {
        outcomes[k].result = resume_sweep(backend_factory(job.backend), job.options.out_dir);
      } else {
        outcomes[k].result = run_sweep(backend_factory(job.backend), job.scene,
                                       job.initial ? *job.initial : initial_state(job.scene), job.options);
      }
      // On disk as soon as it is done, by whichever rank or part ran it: a rank killed later loses only
      // its unfinished units.
      if (!job.dir.empty() && !reused) write_sweep(job.dir, job.backend, job.scene, outcomes[k].result);
    } catch (const RunInterrupted&) {
      // Its checkpoint is in the sweep's directory; the command's closing line says how to continue.
      outcomes[k].result = SweepResult{};
      outcomes[k].error = "interrupted", outcomes[k].interrupted = true;
    } catch (const std::exception& e) {
      outcomes[k].result = SweepResult{};
      outcomes[k].error = e.what();
      // A failed sweep cannot be resumed into anything but the same failure: its checkpoint goes, and a
      // fresh sweep there replaces its points (run_sweep).
      if (!job.options.out_dir.empty())
        std::filesystem::remove(job.options.out_dir + "/" + kSweepCheckpointFile);
    }
    if (!progress) return;
    std::lock_guard<std::mutex> lock(print);
    print_progress(job, outcomes[k], start, ranks > 1 ? rank : -1);
  };
  for (size_t k = 0; k < jobs.size(); ++k) {
    if (static_cast<int>(k % ranks) != rank) continue;
    mine.push_back(k);
    units.push_back({jobs[k].label, [&, k] { run_one(k); }, ""});
  }
  run_on_threads(units, threads);
  for (size_t u = 0; u < units.size(); ++u)
    if (!units[u].error.empty()) outcomes[mine[u]].error = units[u].error;  // thrown outside the sweep
  if (split) {
    for (size_t k = 0; k < jobs.size(); ++k)
      if (static_cast<int>(k % ranks) != rank) outcomes[k].error = "run by another part";
    return outcomes;
  }
  if (ranks > 1) {
    // Each rank sends its jobs in increasing k and rank 0 receives in increasing k: never a deadlock.
    if (rank != 0) {
      for (size_t k : mine) world::send(0, static_cast<int>(k % 32768), pack(outcomes[k]));
      return {};
    }
    for (size_t k = 0; k < jobs.size(); ++k)
      if (k % ranks != 0) outcomes[k] = unpack(world::receive(static_cast<int>(k % ranks), k % 32768));
  }
  return outcomes;
}

std::vector<SweepJob> seed_jobs(const std::string& backend, const Scene& scene,
                                const std::vector<long long>& seeds, const SweepOptions& base,
                                const std::string& out_dir) {
  backend_factory(backend);  // an unknown backend fails here, before any work
  std::vector<SweepJob> jobs;
  for (long long seed : seeds) {
    SweepJob job{backend + " seed " + std::to_string(seed), backend, scene, base, ""};
    job.options.backend = backend;
    job.scene = with_keys(job.scene, {"seed=" + std::to_string(seed)});
    job.dir = out_dir.empty() ? "" : out_dir + "/seed_" + std::to_string(seed);
    job.options.out_dir = job.dir;
    jobs.push_back(std::move(job));
  }
  return jobs;
}

SweepReport sweep_seeds(const std::string& backend, const Scene& scene, const std::vector<long long>& seeds,
                        const SweepOptions& base, const std::string& out_dir, int jobs) {
  auto outcomes = run_sweep_jobs(seed_jobs(backend, scene, seeds, base, out_dir), jobs, false);
  SweepReport report;
  for (size_t k = 0; k < outcomes.size(); ++k) {
    report.results.push_back(outcomes[k].result);
    if (!outcomes[k].error.empty())
      report.failures.push_back(backend + " seed " + std::to_string(seeds[k]) + ": " + outcomes[k].error);
  }
  return report;
}

namespace {
// A marker's columns: its numbers, or empty cells where it failed.
void marker_cells(std::ostream& out, const TransitionMarkers& m) {
  const auto cell = [&](bool ok, double v) {
    out << ",";
    if (ok) out << v;
  };
  cell(m.window.ok, m.window.systematic);
  const PowerLawFit& p = m.power_law;
  for (double v : {p.gamma_c, p.gamma_c_err, p.exponent, p.exponent_err}) cell(p.ok, v);
  const CollapsePoint& c = m.collapse;
  for (double v : {c.gamma, c.gamma_err}) cell(c.ok, v);
  const FluctuationPeak& f = m.susceptibility_peak;
  for (double v : {f.gamma, f.gamma_err}) cell(f.ok, v);
}
}  // namespace

void write_sweep_table(const std::string& path, const std::vector<SweepJob>& jobs,
                       const std::vector<SweepOutcome>& outcomes, const std::vector<std::string>& keys) {
  write_atomically(path, [&](std::ostream& out) {
    out << "label,backend";
    for (const auto& key : keys) out << "," << key;
    out << ",status,Gamma_c,Gamma_c_err,slope,reduced_chi2,fit_points,window_lo,window_hi,Gamma_c_sys,"
           "power_Gamma_c,power_Gamma_c_err,power_exponent,power_exponent_err,collapse_Gamma,"
           "collapse_Gamma_err,susceptibility_peak_Gamma,susceptibility_peak_Gamma_err,error\n"
        << std::setprecision(10);
    for (size_t k = 0; k < jobs.size(); ++k) {
      const CriticalFit& f = outcomes[k].result.fit;
      out << jobs[k].label << "," << jobs[k].backend;
      for (const auto& key : keys) out << "," << jobs[k].scene.raw.at(key);
      std::string error = outcomes[k].error;
      std::replace(error.begin(), error.end(), '"', '\'');
      if (!error.empty()) {
        out << (outcomes[k].interrupted ? ",interrupted" : ",failed") << ",,,,,,,,,,,,,,,,,\"" << error
            << "\"\n";
        continue;
      }
      if (!f.ok)
        out << ",no_fit,,,,,,,";
      else
        out << ",ok," << f.gamma_c << "," << f.gamma_c_err << "," << f.slope << "," << f.reduced_chi2 << ","
            << f.points << "," << f.gamma_lo << "," << f.gamma_hi;
      marker_cells(out, outcomes[k].result.markers);
      out << ",\n";
    }
  });
}

namespace {
// A sweep's --out holds its seed_K directories itself (a phase diagram's and a reproduction's one level
// down); its sweeps.csv may be missing, as after an MPI run killed before rank 0 wrote it.
bool holds_seed_directories(const std::string& dir) {
  namespace fs = std::filesystem;
  return std::any_of(fs::directory_iterator(dir), fs::directory_iterator(), [](const auto& e) {
    return e.is_directory() && e.path().filename().string().rfind("seed_", 0) == 0;
  });
}

// One line a resumed sweep: its Gamma_c, that a signal interrupted it (or stopped it before it started), or
// why it failed. Returns the failures and interruptions together, as sweep_exit_status counts them.
int report_resumed(const std::vector<SweepJob>& jobs, const std::vector<ThreadTask>& units,
                   std::vector<SweepOutcome>& outcomes) {
  int failures = 0;
  for (size_t k = 0; k < jobs.size(); ++k) {
    const std::string& error = units[k].error;
    outcomes[k].error = error;
    outcomes[k].interrupted = error == kNotStartedAfterSignal || error.rfind("interrupted", 0) == 0;
    if (outcomes[k].interrupted && error != kNotStartedAfterSignal) outcomes[k].error = "interrupted";
    const CriticalFit& f = outcomes[k].result.fit;
    std::cout << jobs[k].dir << ": "
              << (outcomes[k].interrupted ? outcomes[k].error
                  : !error.empty()        ? "FAILED: " + error
                  : f.ok                  ? "Gamma_c = " + with_error(f.gamma_c, f.gamma_c_err)
                                          : std::string("no Gamma_c fit"))
              << "\n";
    failures += !error.empty();
  }
  return failures;
}
}  // namespace

int resume_sweep_directory(const std::string& dir, int threads) {
  namespace fs = std::filesystem;
  std::vector<std::string> sweeps;
  const bool one_sweep = fs::exists(dir + "/" + kSweepCheckpointFile);
  if (one_sweep) {
    sweeps.push_back(dir);
  } else if (fs::is_directory(dir)) {
    // A sweep's --out (seed_K/), a phase diagram's (KEY_V/seed_K/) or a reproduction's (variant/seed_K/).
    for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
      if (it.depth() > 2) it.disable_recursion_pending();
      if (it->path().filename() == kSweepCheckpointFile) sweeps.push_back(it->path().parent_path().string());
    }
    std::sort(sweeps.begin(), sweeps.end());
  }
  if (sweeps.empty()) return -1;
  const DirectoryLock lock(dir, "resume");
  std::vector<SweepJob> jobs;
  double largest = 0;
  for (const auto& s : sweeps) {
    const SweepCheckpointHeader h = read_sweep_checkpoint_header(s);
    backend_factory(h.backend);
    largest = std::max(largest, run_memory_estimate(h.backend, h.scene));
    jobs.push_back({s, h.backend, h.scene, h.options, s});
  }
  const int at_once = std::min<int>(threads, static_cast<int>(jobs.size()));
  refuse_unless_memory_fits(at_once * largest, "resume (" + std::to_string(at_once) + " sweeps at a time)");
  std::vector<SweepOutcome> outcomes(jobs.size());
  std::vector<ThreadTask> units;
  for (size_t k = 0; k < jobs.size(); ++k)
    units.push_back({jobs[k].label,
                     [&, k] {
                       // After a signal the queued sweeps are not started; one it stops keeps its checkpoint.
                       if (stop_signal() != 0) throw RunInterrupted(kNotStartedAfterSignal);
                       outcomes[k].result = resume_sweep(backend_factory(jobs[k].backend), jobs[k].dir);
                       write_sweep(jobs[k].dir, jobs[k].backend, jobs[k].scene, outcomes[k].result);
                     },
                     ""});
  run_on_threads(units, threads);
  const int failures = report_resumed(jobs, units, outcomes);
  if (stop_signal() != 0) report_interruption("resume", outcomes, dir);
  // A sweep's --out: its table again, over every seed.
  if (!one_sweep && holds_seed_directories(dir) && !fs::exists(dir + "/phase_diagram.csv") &&
      !fs::exists(dir + "/docs")) {
    std::vector<SweepJob> table;
    std::vector<SweepOutcome> rows;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string seed_dir = e.path().string();
      if (!e.is_directory() || e.path().filename().string().rfind("seed_", 0) != 0) continue;
      if (!fs::exists(seed_dir + "/fit.json")) continue;
      const FitOrigin origin = read_fit_origin(seed_dir + "/fit.json");
      SweepJob job{"", origin.backend, default_scene(origin.scene_keys), {}, seed_dir};
      job.label = origin.backend + " seed " + std::to_string(job.scene.seed);
      rows.push_back(read_finished_sweep(job));
      table.push_back(std::move(job));
    }
    std::vector<size_t> order(table.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return table[a].scene.seed < table[b].scene.seed; });
    std::vector<SweepJob> sorted_jobs;
    std::vector<SweepOutcome> sorted_rows;
    for (size_t k : order) sorted_jobs.push_back(table[k]), sorted_rows.push_back(rows[k]);
    write_sweep_table(dir + "/sweeps.csv", sorted_jobs, sorted_rows, {"seed"});
    std::cout << "wrote " << dir << "/sweeps.csv\n";
  } else if (!one_sweep) {
    std::cout << "the sweeps are complete; a phase diagram's table and map come from the same phase-diagram "
                 "command with --collect\n";
  }
  return sweep_exit_status(failures);
}

}  // namespace shaker
