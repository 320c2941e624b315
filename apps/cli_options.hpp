#pragma once
// Option handling shared by the subcommands: SCENE, --help and --set for every one that takes a scene
// (parse() takes SCENE as the positional argument and prints usage and options, on rank 0, for --help), and
// the options of the sweeping ones (sweep, phase-diagram).
#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "core/state.hpp"
#include "core/sweep.hpp"

namespace shaker {

struct Parsed {
  boost::program_options::variables_map vm;
  bool help = false;
};
void add_scene_options(boost::program_options::options_description& desc);
Parsed parse(const std::vector<std::string>& args, boost::program_options::options_description& desc,
             const std::string& usage);
std::vector<std::string> overrides_of(const boost::program_options::variables_map& vm);
// A scene file, `default`, or a shipped scene's name (scenes/*.ini, compiled in) when no such file is here.
Scene scene_from_argument(const std::string& path, const std::vector<std::string>& overrides);

// Warns (rank 0, stderr) when the backend's law is forecast not to take the largest Gamma the command runs
// (apps/backend_registry's drive_warning).
void warn_if_plate_too_fast(const std::string& backend, const Scene& scene, double gamma_max);
// The largest Gamma a sweep runs: its schedule's for a quasi-static sweep, the scene's for ramps.
double sweep_gamma_max(const Scene& scene, const SweepOptions& options);
// "default, cluster, paper, ...", for help.
std::string shipped_scene_names();
// " except --set K=V, K=V" for a report that names the paper's parameters; "" without --set.
std::string overrides_note(const boost::program_options::variables_map& vm);
// An output path (--out, --docs, init's file) as every writer can take it, checked before any work:
// valid UTF-8 (summary.json and fit.json record it as text), each component at most 255 bytes and the whole
// under 4000 (the files it will hold add their names). Throws InputError naming `option`.
std::string output_path(const std::string& option, const std::string& path);
// A run's output directory (`run --out`, Python's run(out=...)): a valid path, not another command's
// directory, and holding no complete or unfinished run. Returns the path; empty stays empty.
std::string run_output_dir(const std::string& option, const std::string& out);
// Refuses (InputError) an --out that holds another command's outputs: a run (summary.json, checkpoint.bin),
// a comparison (soft/ or ed/ with summary.json), a sweep (sweeps.csv, seed_1/), a phase diagram
// (phase_diagram.csv) or a reproduction (reproduce_complete.txt). `own` names the caller's kind ("run",
// "comparison", "sweep"), which its own checks handle.
void refuse_other_outputs(const std::string& out, const std::string& own);
// --initial FILE (checked against the scene), or the seeded layer.
State initial_from(const boost::program_options::variables_map& vm, const Scene& scene);

std::vector<double> number_list(const std::string& text, const std::string& option);
std::vector<long long> seed_list(const std::string& text);
// default_schedule: what --gammas defaults to, as its help states it.
void add_sweep_options(boost::program_options::options_description& desc,
                       const std::string& default_schedule);
SweepOptions sweep_options_from(const boost::program_options::variables_map& vm);
int jobs_from(const boost::program_options::variables_map& vm);

}  // namespace shaker
