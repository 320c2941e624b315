#pragma once
#include <boost/program_options.hpp>
#include <memory>
#include <string>
#include <vector>

#include "apps/sweep_jobs.hpp"
#include "core/backend.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"
#include "core/sweep.hpp"

namespace shaker {

int command_run(const std::vector<std::string>& args, const std::string& command_line);
int command_init(const std::vector<std::string>& args);
int command_laws(const std::vector<std::string>& args);
int command_keys(const std::vector<std::string>& args);
int command_sweep(const std::vector<std::string>& args);
int command_resume(const std::vector<std::string>& args);
int report_run(const RunSummary& r, Backend& backend, const Scene& scene, const RunOptions& options,
               bool json);
int command_compare(const std::vector<std::string>& args);
int command_reproduce(const std::vector<std::string>& args);

struct SweepReport {
  std::vector<SweepResult> results;  // one per seed, in order; empty points where a seed failed
  std::vector<std::string> failures;
};
BackendFactory backend_factory(const std::string& name);
// Sweeps of one scene for several seeds in parallel; out_dir/seed_K/ per seed when out_dir is not empty.
SweepReport sweep_seeds(const std::string& backend, const Scene& scene, const std::vector<long long>& seeds,
                        const SweepOptions& options, const std::string& out_dir, int jobs);

// One job per seed; out_dir/seed_K/ per seed when out_dir is not empty.
std::vector<SweepJob> seed_jobs(const std::string& backend, const Scene& scene,
                                const std::vector<long long>& seeds, const SweepOptions& options,
                                const std::string& out_dir);
// The merged table: one row per job with the scene keys `keys`, its fit or why it failed.
void write_sweep_table(const std::string& path, const std::vector<SweepJob>& jobs,
                       const std::vector<SweepOutcome>& outcomes, const std::vector<std::string>& keys);
int command_phase_diagram(const std::vector<std::string>& args);

// Shared option handling: SCENE, --help and --set for every subcommand that takes a scene; parse() takes
// SCENE as the positional argument and prints usage and options (on rank 0) for --help.
struct Parsed {
  boost::program_options::variables_map vm;
  bool help = false;
};
void add_scene_options(boost::program_options::options_description& desc);
Parsed parse(const std::vector<std::string>& args, boost::program_options::options_description& desc,
             const std::string& usage);
std::vector<std::string> overrides_of(const boost::program_options::variables_map& vm);
// The sweeping subcommands (sweep, phase-diagram).
std::vector<double> number_list(const std::string& text, const std::string& option);
std::vector<long long> seed_list(const std::string& text);
void add_sweep_options(boost::program_options::options_description& desc);
SweepOptions sweep_options_from(const boost::program_options::variables_map& vm);
int jobs_from(const boost::program_options::variables_map& vm);

// The one place that knows every backend.
std::unique_ptr<Backend> make_backend(const std::string& name, const Scene& scene, const State& initial);
// --threads: the soft backend shares one run among threads; the event-driven one refuses more than one.
void set_threads(Backend& backend, int threads);
Scene scene_from_argument(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace shaker
