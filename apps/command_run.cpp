// shaker run and shaker resume: one scene, to a run directory.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "apps/sweep_jobs.hpp"
#include "core/archive.hpp"
#include "core/directory_lock.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/input_file.hpp"
#include "core/json_records.hpp"
#include "core/memory_budget.hpp"
#include "core/number_format.hpp"
#include "core/run_fields.hpp"
#include "core/spring_dashpot.hpp"

namespace po = boost::program_options;

namespace shaker {

namespace {
// The cost up front (dt = 1e-20 or Y = 1e16 would start a run of centuries silently): the work from the
// scene, over rates well above this machine's (docs/BENCHMARKS.md), so the estimate errs short.
void check_run_length(const Scene& scene, const std::string& backend, bool allow_long) {
  const double cycles = scene.equilibrate_cycles + scene.average_cycles;
  const bool soft = backend == "soft";
  // Soft: particle-steps at 1.5e8/s; event-driven: about 3 events per sphere per cycle at 3e6/s.
  const double work = soft ? scene.N * cycles / (scene.nu * time_step(scene)) : 3.0 * scene.N * cycles;
  const double seconds = work / (soft ? 1.5e8 : 3e6);
  if (seconds < 600) return;
  std::ostringstream msg;
  msg << std::setprecision(3) << "about " << work << (soft ? " particle-steps" : " events") << ", at least "
      << seconds / 3600 << " h on one core";
  if (seconds > 7 * 86400 && !allow_long)
    throw InputError("run: " + msg.str() + "; lower N, the cycles or Y (or raise dt), or pass --long");
  std::cerr << "shaker run: " << msg.str() << "\n";
}

constexpr const char* kProgressHelp =
    "off a terminal (a batch job's log): a plain progress line every this many seconds (0: none)";

double progress_every(const po::variables_map& vm) {
  const double seconds = vm["progress-every"].as<double>();
  if (!(seconds >= 0 && seconds <= 1e9))
    throw InputError("--progress-every " + exact_value(seconds) + ": allowed range [0, 1e9] s (0: none)");
  return seconds;
}
}  // namespace

int command_run(const std::vector<std::string>& args, const std::string& command_line) {
  po::options_description desc("shaker run options");
  add_scene_options(desc);
  desc.add_options()("backend,b", po::value<std::string>()->default_value("soft"),
                     "dynamics: soft (soft-sphere MD) or ed (event-driven hard spheres)")(
      "initial", po::value<std::string>(), "start from this extended-XYZ state instead of the seeded layer")(
      "out,o", po::value<std::string>()->default_value(""), "run directory to write (empty: print only)")(
      "snapshot-every", po::value<double>()->default_value(0), "write a snapshot every this many cycles")(
      "trajectory",
      "snapshots as the frames of one multi-frame extended XYZ, DIR/trajectory.xyz (OVITO, ASE)")(
      "checkpoint-every", po::value<double>()->default_value(0),
      "write DIR/checkpoint.bin every this many cycles (SIGINT/SIGTERM always checkpoint); resume with "
      "shaker resume DIR")("threads,t", po::value<int>()->default_value(1),
                           "threads for this one run (soft backend; the numbers do not depend on it)")(
      "json", "print summary as JSON on stdout")("quiet,q", "no progress line")(
      "progress-every", po::value<double>()->default_value(30), kProgressHelp)(
      "long", "run even when the estimate says more than a week on one core");
  auto p = parse(args, desc, "usage: shaker run SCENE [--backend soft] [--set KEY=VALUE ...] [--out DIR]");
  if (p.help) return 0;
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  check_run_length(scene, p.vm["backend"].as<std::string>(), p.vm.count("long") > 0);
  warn_if_plate_too_fast(p.vm["backend"].as<std::string>(), scene, scene.Gamma);
  refuse_unless_memory_fits(
      run_memory_estimate(p.vm["backend"].as<std::string>(), scene),
      "run (N = " + std::to_string(scene.N) + ", " + p.vm["backend"].as<std::string>() + ")");
  // The initial state lives only while the backend copies it: at N = 10^6 it is 72 MB the run never reads.
  auto backend = make_backend(p.vm["backend"].as<std::string>(), scene, initial_from(p.vm, scene));
  backend->set_threads(p.vm["threads"].as<int>());
  RunOptions options;
  options.out_dir = output_path("--out", p.vm["out"].as<std::string>());
  options.quiet = p.vm.count("quiet") > 0;
  options.progress_every_seconds = progress_every(p.vm);
  options.extendable = true;
  options.snapshot_every_cycles = p.vm["snapshot-every"].as<double>();
  options.trajectory = p.vm.count("trajectory") > 0;
  options.checkpoint_every_cycles = p.vm["checkpoint-every"].as<double>();
  // Counts of cycles become integers: inf or 1e30 would overflow into "every cycle".
  for (auto [name, value] : {std::pair{"--checkpoint-every", options.checkpoint_every_cycles},
                             std::pair{"--snapshot-every", options.snapshot_every_cycles}})
    if (!(value >= 0 && value <= 1e9))
      throw InputError(std::string(name) + " " + exact_value(value) +
                       ": allowed range [0, 1e9] cycles (0: never)");
  if (options.checkpoint_every_cycles > 0 && options.out_dir.empty())
    throw InputError("--checkpoint-every needs --out DIR");
  if (options.trajectory && (options.snapshot_every_cycles == 0 || options.out_dir.empty()))
    throw InputError(
        "--trajectory needs --snapshot-every C and --out DIR (it gathers the snapshots in one file)");
  options.command_line = command_line;
  options.out_dir = run_output_dir("--out", options.out_dir);
  DirectoryLock lock;
  if (!options.out_dir.empty()) lock = DirectoryLock(options.out_dir, "--out");
  RunSummary r = run_scene(*backend, scene, options);
  return report_run(r, *backend, scene, options, p.vm.count("json") > 0);
}

int report_run(const RunSummary& r, Backend& backend_ref, const Scene& scene, const RunOptions& options,
               bool json) {
  Backend* backend = &backend_ref;
  if (json) {
    std::cout << run_summary_json(r, backend->name()) << "\n";
    return 0;
  }
  std::cout << std::setprecision(4);
  std::cout << "backend " << backend->name() << "  N = " << scene.N << "  Gamma = " << r.gamma << "  ("
            << scene.average_cycles << " cycles averaged after " << scene.equilibrate_cycles << ")\n";
  std::cout << "T_H = " << with_error(r.T_H.value, r.T_H.error) << " m^2/s^2\n";
  std::cout << "T_V = " << with_error(r.T_V.value, r.T_V.error) << " m^2/s^2\n";
  std::cout << "T_H/T_V = " << temperature_ratio(r)
            << "   kurtosis = " << with_error(r.kurtosis.value, r.kurtosis.error) << "\n";
  const double work = double(r.counters.at(backend->work_unit()));
  std::cout << "wall " << r.wall_seconds << " s, " << work << " " << backend->work_unit();
  for (const auto& [rate, value] : measured_rates(r.counters, r.wall_seconds))
    std::cout << ", " << value << " " << rate.unit;
  std::cout << "\n";
  for (const std::string& warning : remedy_warnings(r.diagnostics)) std::cout << warning << "\n";
  if (!options.out_dir.empty()) std::cout << "wrote " << options.out_dir << "/summary.json\n";
  return 0;
}

namespace {
// `resume DIR --more-cycles C`: the finished run's extend file, after the checks that say why there is none.
std::string extension_to_resume(const std::string& dir, const std::string& checkpoint) {
  if (std::filesystem::exists(checkpoint))
    throw InputError(dir + ": the run is unfinished; finish it first with shaker resume " + dir);
  if (!std::filesystem::exists(dir + "/summary.json"))
    throw InputError(dir + ": holds no finished run to extend");
  const std::string extend = dir + "/" + kExtendFile;
  // A sweep's points are not extendable by design (the extend file would multiply a sweep's disk).
  const bool sweep_point = std::filesystem::exists(std::filesystem::path(dir).parent_path() / "fit.json") ||
                           std::filesystem::exists(std::filesystem::path(dir).parent_path() / "sweep.csv");
  if (!std::filesystem::exists(extend))
    throw InputError(dir + ": has no " + kExtendFile +
                     (sweep_point
                          ? " (a sweep's points are not extendable; run the point's Gamma with shaker "
                            "run --out DIR, which is)"
                          : " (runs before this version, and runs tracing positions, cannot be extended)"));
  return extend;
}
}  // namespace

int command_resume(const std::vector<std::string>& args) {
  po::options_description desc("shaker resume options");
  desc.add_options()("help,h", "show this help")(
      "dir", po::value<std::string>(),
      "a run directory (checkpoint.bin), or an interrupted sweep's --out or seed_K/ "
      "(sweep_checkpoint.bin)")(
      "threads,t", po::value<int>()->default_value(1),
      "threads for this one run (soft backend; the numbers do not depend on it), or sweeps resumed at once")(
      "json", "print summary as JSON on stdout")("quiet,q", "no progress line")(
      "progress-every", po::value<double>()->default_value(30), kProgressHelp)(
      "more-cycles", po::value<double>(),
      "extend a finished run by this many averaged cycles, as if they had been asked for from the start "
      "(from DIR/extend.bin)");
  po::positional_options_description pos;
  pos.add("dir", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: shaker resume DIR [--more-cycles C]\n" << desc << "\n";
    return 0;
  }
  if (!vm.count("dir")) throw InputError("resume: give the run directory (shaker resume DIR)");
  std::string dir = vm["dir"].as<std::string>();
  std::string path = dir + "/" + kCheckpointFile;
  const bool extend = vm.count("more-cycles") > 0;
  // A sweep (or a directory of sweeps) continues as a sweep, not point by point.
  if (!extend && !std::filesystem::exists(path))
    if (const int status = resume_sweep_directory(dir, vm["threads"].as<int>()); status >= 0) return status;
  if (!extend && std::filesystem::is_directory(dir) && !std::filesystem::exists(path) &&
      !std::filesystem::exists(dir + "/summary.json")) {
    const bool finished_sweep =
        std::filesystem::exists(dir + "/fit.json") || std::filesystem::exists(dir + "/sweeps.csv");
    throw InputError(dir + (finished_sweep ? ": the sweep is complete; nothing to resume"
                                           : ": holds no checkpoint of a run or a sweep; nothing to resume"));
  }
  double more = 0;
  if (extend) {
    more = vm["more-cycles"].as<double>();
    if (!(more >= 1 && more <= 1e9 && more == std::floor(more)))
      throw InputError("--more-cycles " + exact_value(more) + ": a whole number of cycles in [1, 1e9]");
    path = extension_to_resume(dir, path);
  } else if (std::filesystem::exists(dir + "/summary.json") && !std::filesystem::exists(path)) {
    throw InputError(dir + ": the run is complete; nothing to resume (extend it with --more-cycles C)");
  }
  if (!std::filesystem::is_directory(dir)) throw InputError(dir + ": not a run directory");
  const DirectoryLock lock(dir, "resume");
  ArchiveReader archive(read_sealed_file(path, "a checkpoint"), path);
  CheckpointHeader header = read_checkpoint_header(archive);
  Scene scene = default_scene(header.scene_overrides);
  // Extended: the same run with more averaged cycles; its scene says so, and so does
  // every checkpoint from here.
  if (extend && scene.average_cycles + more > 1e9)
    throw InputError("--more-cycles " + exact_value(more) + ": the run has " +
                     exact_value(scene.average_cycles) +
                     " averaged cycles, and at most 1e9 in all are allowed, so allowed range [1, " +
                     exact_value(1e9 - scene.average_cycles) + "]");
  if (extend) scene = with_keys(scene, {"average_cycles=" + exact_value(scene.average_cycles + more)});
  refuse_unless_memory_fits(run_memory_estimate(header.backend, scene),
                            "resume (N = " + std::to_string(scene.N) + ")");
  // Built from a placeholder at the run's start time (load() replaces every sphere): placing the seeded
  // layer again could fail (a dense --initial run) and is not needed.
  auto backend = make_backend(header.backend, scene, placeholder_state(scene, header.start_time));
  backend->set_threads(vm["threads"].as<int>());
  RunOptions options = header.options;
  options.out_dir = dir;
  options.quiet = vm.count("quiet") > 0;
  options.progress_every_seconds = progress_every(vm);
  options.extendable = true;
  if (extend) options.command_line += " && shaker resume " + dir + " --more-cycles " + exact_value(more);
  RunSummary r = resume_scene(*backend, scene, options, archive);
  return report_run(r, *backend, scene, options, vm.count("json") > 0);
}

}  // namespace shaker
