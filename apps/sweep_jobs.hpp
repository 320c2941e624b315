#pragma once
// Independent sweeps (seeds, scene variants, grid points) spread over MPI ranks and, within a rank, over
// threads. Each sweep is deterministic from its scene's seed, so its numbers are the same bit for bit on
// whichever rank or thread it runs. A quasi-static schedule stays sequential inside its sweep.
#include <memory>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "core/sweep.hpp"

namespace shaker {

struct SweepJob {
  std::string label;    // names the job's parameters in progress lines and failure reports
  std::string backend;  // soft | ed
  Scene scene;
  SweepOptions options;  // options.out_dir gets the point directories, written by the rank that runs the job
  std::string dir;       // sweep.csv and fit.json, written by rank 0; empty: none
  std::shared_ptr<const State> initial =
      nullptr;  // where the sweep starts (an earlier run's end); null: the seeded layer
  // reproduce's jobs: a sweep found finished in `dir` (fit.json of the same backend and scene) is read back,
  // one found interrupted (its checkpoint) is resumed, so that the command run again continues itself.
  bool continue_existing = false;
};

struct SweepOutcome {
  SweepResult result;
  std::string error;         // empty when the sweep completed
  bool reused = false;       // read back from its directory (SweepJob::continue_existing), not run here
  bool interrupted = false;  // a signal stopped it (or kept it from starting): not a failure
};

// The exit status of a command that ran sweeps: 128 + the signal after one (as run exits), else 3 when a
// sweep failed, 0 when all finished.
int sweep_exit_status(int failures);
// After a signal: how many sweeps finished, were interrupted (they continue with `resume`) and had not
// started, said once, in place of listing each interrupted one as a failure. `out`: the directory to resume.
void report_interruption(const std::string& command, const std::vector<SweepOutcome>& outcomes,
                         const std::string& out);
// The failed sweeps' messages, one line each; interrupted ones are report_interruption's.
int report_failures(const std::string& command, const std::vector<SweepJob>& jobs,
                    const std::vector<SweepOutcome>& outcomes);

// The error of a job that a signal kept from starting.
inline constexpr const char* kNotStartedAfterSignal = "not started: a signal stopped the sweeps first";

// Runs every job once. With MPI, job k runs on rank k mod size, on `jobs` threads per rank, and rank 0
// gathers the results. Returns the outcomes in job order on rank 0, an empty vector on the other ranks.
// Point directories are written where the job runs, so with several nodes the output directory must be on
// a filesystem they share (as cluster home and scratch filesystems are).
// part {K, P}: a job-array task runs the jobs k with k mod P = K, as rank K of P would, with no MPI; it
// writes those jobs' files and returns the others as "run by another part".
struct JobArrayPart {
  int index = 0, count = 0;  // count 0: not split
};
std::vector<SweepOutcome> run_sweep_jobs(const std::vector<SweepJob>& jobs, int threads, bool progress,
                                         JobArrayPart part = {});
// How the sweep in job.dir/fit.json differs from the job ("backend ed (not soft)", "another scene
// (N=100)"), or empty when it is the job's.
std::string origin_differs(const SweepJob& job);
// The fit of a job that a part finished, from its dir/fit.json (points are not re-read); an error if absent
// or of another backend or scene.
SweepOutcome read_finished_sweep(const SweepJob& job);

// Threads per rank when the user gives none: this node's cores shared among its ranks.
int default_threads_per_rank();

// One job per seed; out_dir/seed_K/ per seed when out_dir is not empty.
std::vector<SweepJob> seed_jobs(const std::string& backend, const Scene& scene,
                                const std::vector<long long>& seeds, const SweepOptions& options,
                                const std::string& out_dir);
// Sweeps of one scene for several seeds in parallel; out_dir/seed_K/ per seed when out_dir is not empty.
struct SweepReport {
  std::vector<SweepResult> results;  // one per seed, in order; empty points where a seed failed
  std::vector<std::string> failures;
};
SweepReport sweep_seeds(const std::string& backend, const Scene& scene, const std::vector<long long>& seeds,
                        const SweepOptions& options, const std::string& out_dir, int jobs);
// The merged table: one row per job with the scene keys `keys`, its fit or why it failed.
void write_sweep_table(const std::string& path, const std::vector<SweepJob>& jobs,
                       const std::vector<SweepOutcome>& outcomes, const std::vector<std::string>& keys);

// shaker resume DIR on sweeps: DIR is a sweep's seed directory (it holds sweep_checkpoint.bin) or holds such
// directories (sweep --out, phase-diagram --out, reproduce --out); each continues bit for bit, on `threads`
// threads, and a sweep --out gets its sweeps.csv again. -1 when DIR holds no sweep to resume.
int resume_sweep_directory(const std::string& dir, int threads);

// Transport of a result between ranks, bit for bit.
std::string pack(const SweepOutcome& outcome);
SweepOutcome unpack(const std::string& bytes);

}  // namespace shaker
