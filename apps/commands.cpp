#include "apps/commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/parallel.hpp"
#include "apps/sweep_jobs.hpp"
#include "apps/world.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/run.hpp"
#include "core/run_fields.hpp"
#include "core/spring_dashpot.hpp"
#include "core/sweep.hpp"
#include "core/xyz_io.hpp"
#include "eventdriven/ed_backend.hpp"
#include "softsphere/collision_probe.hpp"
#include "softsphere/soft_backend.hpp"

namespace po = boost::program_options;

namespace shaker {

Scene scene_from_argument(const std::string& path, const std::vector<std::string>& overrides) {
  if (path == "default") return default_scene(overrides);
  return load_scene(path, overrides);
}

std::unique_ptr<Backend> make_backend(const std::string& name, const Scene& scene, const State& initial) {
  if (name == "soft") return std::make_unique<SoftSphereBackend>(scene, initial);
  if (name == "ed") return std::make_unique<EventDrivenBackend>(scene, initial);
  throw InputError("--backend " + name + ": unknown backend; allowed: soft, ed");
}

void set_threads(Backend& backend, int threads) {
  if (threads < 1 || threads > 1024)
    throw InputError("--threads " + std::to_string(threads) + ": allowed range [1, 1024]");
  if (auto* soft = dynamic_cast<SoftSphereBackend*>(&backend))
    soft->set_threads(threads);
  else if (threads > 1)
    throw InputError("--threads " + std::to_string(threads) + ": the " + backend.name() +
                     " backend runs serially (run many of them: shaker sweep --seeds, --jobs, mpirun)");
}

Parsed parse(const std::vector<std::string>& args, po::options_description& desc, const std::string& usage) {
  po::positional_options_description pos;
  pos.add("scene", 1);
  Parsed p;
  po::store(po::command_line_parser(args).options(desc).positional(pos).run(), p.vm);
  if (p.vm.count("help")) {
    if (world::rank() == 0) std::cout << usage << "\n" << desc << "\n";
    p.help = true;
    return p;
  }
  po::notify(p.vm);
  return p;
}

void add_scene_options(po::options_description& desc) {
  desc.add_options()("help,h", "show this help")("scene", po::value<std::string>()->default_value("default"),
                                                 "scene file, or 'default' (the paper's)")(
      "set", po::value<std::vector<std::string>>()->composing(), "override a scene key: --set KEY=VALUE");
}

std::vector<std::string> overrides_of(const po::variables_map& vm) {
  return vm.count("set") ? vm["set"].as<std::vector<std::string>>() : std::vector<std::string>{};
}

namespace {

// --initial FILE (checked against the scene), or the seeded layer.
State initial_from(const po::variables_map& vm, const Scene& scene) {
  if (!vm.count("initial")) return initial_state(scene);
  std::string file = vm["initial"].as<std::string>();
  State initial = read_xyz_file(file);
  validate_state(initial, scene, file);
  return initial;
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
      "checkpoint-every", po::value<double>()->default_value(0),
      "write DIR/checkpoint.bin every this many cycles (SIGINT/SIGTERM always checkpoint); resume with "
      "shaker resume DIR")("threads,t", po::value<int>()->default_value(1),
                           "threads for this one run (soft backend; the numbers do not depend on it)")(
      "json", "print summary as JSON on stdout")("quiet,q", "no progress line");
  auto p = parse(args, desc, "usage: shaker run SCENE [--backend soft] [--set KEY=VALUE ...] [--out DIR]");
  if (p.help) return 0;
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  State initial = initial_from(p.vm, scene);
  auto backend = make_backend(p.vm["backend"].as<std::string>(), scene, initial);
  set_threads(*backend, p.vm["threads"].as<int>());
  RunOptions options;
  options.out_dir = p.vm["out"].as<std::string>();
  options.quiet = p.vm.count("quiet") > 0;
  options.snapshot_every_cycles = p.vm["snapshot-every"].as<double>();
  options.checkpoint_every_cycles = p.vm["checkpoint-every"].as<double>();
  if (!(options.checkpoint_every_cycles >= 0) || !(options.snapshot_every_cycles >= 0))
    throw InputError("--checkpoint-every and --snapshot-every must be >= 0 cycles");
  if (options.checkpoint_every_cycles > 0 && options.out_dir.empty())
    throw InputError("--checkpoint-every needs --out DIR");
  options.command_line = command_line;
  if (!options.out_dir.empty() && std::filesystem::exists(options.out_dir + "/summary.json"))
    throw InputError("--out " + options.out_dir + ": holds a complete run already; choose another directory");
  if (!options.out_dir.empty() && std::filesystem::exists(options.out_dir + "/checkpoint.bin"))
    throw InputError("--out " + options.out_dir +
                     ": holds an unfinished run; continue it with shaker resume " + options.out_dir +
                     " or choose another directory");
  RunSummary r = run_scene(*backend, scene, options);
  return report_run(r, *backend, scene, options, p.vm.count("json") > 0);
}

int report_run(const RunSummary& r, Backend& backend_ref, const Scene& scene, const RunOptions& options,
               bool json) {
  Backend* backend = &backend_ref;
  if (json) {
    nlohmann::json j = {{"backend", backend->name()}, {"samples", r.samples}};
    for (const RunField& f : run_fields())
      if (f.json) j[f.json] = f.value(r);
    for (auto& [k, v] : r.counters) j[k] = v;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << std::setprecision(4);
  std::cout << "backend " << backend->name() << "  N = " << scene.N << "  Gamma = " << r.gamma << "  ("
            << scene.average_cycles << " cycles averaged after " << scene.equilibrate_cycles << ")\n";
  std::cout << "T_H = " << r.T_H.value * 1e4 << " +- " << r.T_H.error * 1e4 << " cm^2/s^2\n";
  std::cout << "T_V = " << r.T_V.value * 1e4 << " +- " << r.T_V.error * 1e4 << " cm^2/s^2\n";
  std::cout << "T_H/T_V = " << temperature_ratio(r) << "   kurtosis = " << r.kurtosis.value << " +- "
            << r.kurtosis.error << "\n";
  auto work = r.counters.at(backend->work_unit());
  std::cout << "wall " << r.wall_seconds << " s, " << work << " " << backend->work_unit() << ", "
            << work * (backend->work_unit() == "steps" ? scene.N : 1) / r.wall_seconds
            << (backend->work_unit() == "steps" ? " particle-steps/s" : " events/s") << "\n";
  if (!options.out_dir.empty()) std::cout << "wrote " << options.out_dir << "/summary.json\n";
  return 0;
}

int command_init(const std::vector<std::string>& args) {
  po::options_description desc("shaker init options");
  add_scene_options(desc);
  desc.add_options()("output,o", po::value<std::string>()->required(), "extended-XYZ file to write");
  auto p = parse(args, desc, "usage: shaker init SCENE -o FILE [--set KEY=VALUE ...]");
  if (p.help) return 0;
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  State s = initial_state(scene);
  write_xyz_file(p.vm["output"].as<std::string>(), s);
  std::cout << "wrote " << s.size() << " spheres to " << p.vm["output"].as<std::string>() << "\n";
  return 0;
}

int command_laws(const std::vector<std::string>& args) {
  po::options_description desc("shaker laws options");
  add_scene_options(desc);
  desc.add_options()("json", "print JSON for scripts")(
      "measure",
      "also integrate a head-on pair collision and an oblique plate impact at the scene's time step");
  auto p = parse(args, desc, "usage: shaker laws SCENE [--json] [--measure] [--set KEY=VALUE ...]");
  if (p.help) return 0;
  Scene s = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  NormalLaw pair = normal_law(s, ContactGeometry::pair), wall = normal_law(s, ContactGeometry::wall);
  double dt = SoftSphereBackend::fitted_time_step(s);
  nlohmann::json j = {
      {"restitution_pair", pair.restitution()},
      {"restitution_wall", wall.restitution()},
      {"contact_duration_pair", pair.contact_duration()},
      {"contact_duration_wall", wall.contact_duration()},
      {"force_zero_time_pair", pair.force_zero_time()},
      {"force_zero_time_wall", wall.force_zero_time()},
      {"tangential_restitution_pair", tangential_restitution(s, ContactGeometry::pair)},
      {"tangential_restitution_wall", tangential_restitution(s, ContactGeometry::wall)},
      {"gamma_n", s.gamma_n},
      {"gamma_n_for_restitution_0.95", gamma_n_for_restitution(s, 0.95)},
      {"clip_normal_force", s.clip_normal_force},
      {"dt", dt},
      {"dt_stability_limit", stable_time_step_limit(s)},
      {"max_overlap_per_impact_speed_pair", pair.max_overlap_per_speed()},
  };
  ProbeResult pair_probe, wall_probe;
  if (p.vm.count("measure")) {
    pair_probe = probe_pair(s, 0.1, 0.0, dt, 0.5);
    wall_probe = probe_wall(s, 0.05, 0.02, dt, 0.5);
    j["measured_restitution_pair"] = pair_probe.restitution;
    j["measured_contact_duration_pair"] = pair_probe.contact_duration;
    j["measured_restitution_wall"] = wall_probe.restitution;
    j["measured_contact_duration_wall"] = wall_probe.contact_duration;
    j["measured_tangential_restitution_wall"] = wall_probe.tangential_restitution;
  }
  if (p.vm.count("json")) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << std::setprecision(6);
  std::cout << "linear spring-dashpot, Y = " << s.Y << " s^-2, gamma_n = " << s.gamma_n
            << " s^-1, gamma_s = " << s.gamma_s << " s^-1, "
            << (s.clip_normal_force ? "normal force clipped at zero (never attractive)"
                                    : "normal force as written (turns attractive before separation)")
            << "\n";
  std::cout << "  pair (reduced mass m/2):  restitution " << pair.restitution() << ", contact "
            << pair.contact_duration() << " s, tangential restitution "
            << tangential_restitution(s, ContactGeometry::pair) << "\n";
  std::cout << "  sphere on the plate:      restitution " << wall.restitution() << ", contact "
            << wall.contact_duration() << " s, tangential restitution "
            << tangential_restitution(s, ContactGeometry::wall) << "\n";
  std::cout << "  gamma_n giving pair restitution 0.95: " << gamma_n_for_restitution(s, 0.95) << " s^-1\n";
  std::cout << "  time step " << dt << " s (t_c/" << pair.contact_duration() / dt << "; stable below "
            << stable_time_step_limit(s) << " s)\n";
  std::cout << "  tangential slip reading: "
            << (s.tangential_velocity == TangentialVelocity::contact_point
                    ? "contact point (v + R w x n)"
                    : "translational only (paper's text)")
            << "\n";
  std::cout << "  tangential lever arm: "
            << (s.lever_arm == LeverArm::contact ? "to the contact point (d/2; z - z_p on the plate)"
                                                 : "the radius R (as LAMMPS)")
            << "\n";
  if (p.vm.count("measure"))
    std::cout << "  measured at this step: pair restitution " << pair_probe.restitution << ", contact "
              << pair_probe.contact_duration << " s; plate restitution " << wall_probe.restitution
              << ", contact " << wall_probe.contact_duration << " s, tangential "
              << wall_probe.tangential_restitution << "\n";
  return 0;
}

int command_keys(const std::vector<std::string>&) {
  for (auto& [key, help] : scene_keys())
    std::cout << std::left << std::setw(20) << key << " " << help << "\n";
  return 0;
}

}  // namespace shaker

namespace shaker {

std::vector<double> number_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError(option + " " + text + ": '" + item +
                       "' is not a number (expected a comma-separated list)");
    }
  }
  if (out.empty()) throw InputError(option + ": empty list");
  return out;
}

std::vector<long long> seed_list(const std::string& text) {
  std::vector<long long> seeds;
  for (double v : number_list(text, "--seeds")) {
    if (v < 0 || v != std::floor(v) || v > 1e15)
      throw InputError("--seeds: " + std::to_string(v) + " is not a non-negative integer");
    seeds.push_back(static_cast<long long>(v));
  }
  return seeds;
}

SweepOptions sweep_options_from(const boost::program_options::variables_map& vm) {
  SweepOptions o;
  std::string mode = vm["mode"].as<std::string>();
  if (mode == "ramp")
    o.mode = SweepMode::ramp;
  else if (mode != "quasistatic")
    throw InputError("--mode " + mode + ": allowed values: quasistatic, ramp");
  o.gammas = vm.count("gammas") ? number_list(vm["gammas"].as<std::string>(), "--gammas")
                                : (vm.count("quick") ? quick_sweep_gammas() : default_sweep_gammas());
  for (double g : o.gammas)
    if (!(g >= 0 && g <= 100)) throw InputError("--gammas: Gamma " + std::to_string(g) + " outside [0, 100]");
  return o;
}

void add_sweep_options(boost::program_options::options_description& desc) {
  desc.add_options()("backend,b", po::value<std::string>()->default_value("soft"), "soft or ed")(
      "mode", po::value<std::string>()->default_value("quasistatic"),
      "quasistatic (each Gamma from the previous state) or ramp (the paper's A/A0 = 1 - t/tau)")(
      "gammas", po::value<std::string>(),
      "comma-separated Gamma schedule, descending (default: 25 points 6 .. 0.5)")(
      "quick", "the short schedule (13 points)")(
      "jobs,j", po::value<int>(),
      "parallel sweeps per process (default: all cores, shared among the MPI ranks on a node)");
}

int jobs_from(const boost::program_options::variables_map& vm) {
  int jobs = vm.count("jobs") ? vm["jobs"].as<int>() : default_threads_per_rank();
  if (jobs < 1 || jobs > 1024)
    throw InputError("--jobs " + std::to_string(jobs) + ": allowed range [1, 1024]");
  return jobs;
}

BackendFactory backend_factory(const std::string& name) {
  if (name != "soft" && name != "ed")
    throw InputError("--backend " + name + ": unknown backend; allowed: soft, ed");
  return [name](const Scene& scene, const State& state) { return make_backend(name, scene, state); };
}

std::vector<SweepJob> seed_jobs(const std::string& backend, const Scene& scene,
                                const std::vector<long long>& seeds, const SweepOptions& base,
                                const std::string& out_dir) {
  backend_factory(backend);  // an unknown backend fails here, before any work
  std::vector<SweepJob> jobs;
  for (long long seed : seeds) {
    SweepJob job{backend + " seed " + std::to_string(seed), backend, scene, base, ""};
    job.scene.seed = static_cast<std::uint64_t>(seed);
    job.scene.raw["seed"] = std::to_string(seed);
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

void write_sweep_table(const std::string& path, const std::vector<SweepJob>& jobs,
                       const std::vector<SweepOutcome>& outcomes, const std::vector<std::string>& keys) {
  write_atomically(path, [&](std::ostream& out) {
    out << "label,backend";
    for (const auto& key : keys) out << "," << key;
    out << ",status,Gamma_c,Gamma_c_err,slope,reduced_chi2,fit_points,window_lo,window_hi,error\n"
        << std::setprecision(10);
    for (size_t k = 0; k < jobs.size(); ++k) {
      const CriticalFit& f = outcomes[k].result.fit;
      out << jobs[k].label << "," << jobs[k].backend;
      for (const auto& key : keys) out << "," << jobs[k].scene.raw.at(key);
      std::string error = outcomes[k].error;
      std::replace(error.begin(), error.end(), '"', '\'');
      if (!error.empty())
        out << ",failed,,,,,,,,\"" << error << "\"\n";
      else if (!f.ok)
        out << ",no_fit,,,,,,,,\n";
      else
        out << ",ok," << f.gamma_c << "," << f.gamma_c_err << "," << f.slope << "," << f.reduced_chi2 << ","
            << f.points << "," << f.gamma_lo << "," << f.gamma_hi << ",\n";
    }
  });
}

int command_sweep(const std::vector<std::string>& args) {
  po::options_description desc("shaker sweep options");
  add_scene_options(desc);
  add_sweep_options(desc);
  desc.add_options()("seeds", po::value<std::string>()->default_value("1"),
                     "comma-separated seeds, run in parallel")(
      "out,o", po::value<std::string>()->default_value(""),
      "directory: sweeps.csv (one row per seed), seed_K/sweep.csv, fit.json, point_*/");
  auto p = parse(args, desc,
                 "usage: shaker sweep SCENE [--backend soft|ed] [--seeds 1,2,3] [--out DIR]\n"
                 "       mpirun -np K shaker sweep ... spreads the seeds over K ranks");
  if (p.help) return 0;
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  SweepOptions o = sweep_options_from(p.vm);
  std::vector<long long> seeds = seed_list(p.vm["seeds"].as<std::string>());
  int jobs = jobs_from(p.vm);
  o.quiet = !(seeds.size() == 1 && world::size() == 1 && isatty(STDERR_FILENO));
  const std::string backend = p.vm["backend"].as<std::string>(), out = p.vm["out"].as<std::string>();
  auto plan = seed_jobs(backend, scene, seeds, o, out);
  auto outcomes = run_sweep_jobs(plan, jobs, seeds.size() > 1 && isatty(STDERR_FILENO));
  if (world::rank() != 0) return 0;
  if (!out.empty()) write_sweep_table(out + "/sweeps.csv", plan, outcomes, {"seed"});
  std::cout << std::setprecision(4);
  int failures = 0;
  for (size_t k = 0; k < seeds.size(); ++k) {
    const SweepResult& r = outcomes[k].result;
    if (!outcomes[k].error.empty()) {
      std::cerr << "shaker sweep: failed: " << plan[k].label << ": " << outcomes[k].error << "\n";
      ++failures;
      continue;
    }
    std::cout << "seed " << seeds[k] << " (" << r.wall_seconds
              << " s):\n  Gamma    T_H cm2/s2      T_V cm2/s2      kappa  P0\n";
    for (const auto& pt : r.points)
      std::cout << "  " << std::setw(5) << pt.gamma << "  " << std::setw(8) << pt.run.T_H.value * 1e4
                << " +- " << std::setw(6) << pt.run.T_H.error * 1e4 << "  " << std::setw(8)
                << pt.run.T_V.value * 1e4 << " +- " << std::setw(6) << pt.run.T_V.error * 1e4 << "  "
                << std::setw(5) << pt.run.kurtosis.value << "  " << pt.run.with_plate.value << "\n";
    if (r.fit.ok)
      std::cout << "  Gamma_c = " << r.fit.gamma_c << " +- " << r.fit.gamma_c_err << " (fit of "
                << r.fit.points << " points, Gamma " << r.fit.gamma_lo << " .. " << r.fit.gamma_hi << ")\n";
    else
      std::cout << "  Gamma_c: no linear window found\n";
  }
  return failures == 0 ? 0 : 3;
}

int command_compare(const std::vector<std::string>& args) {
  po::options_description desc("shaker compare options");
  add_scene_options(desc);
  desc.add_options()("initial", po::value<std::string>(),
                     "state file both backends start from (default: the seeded layer)")(
      "out,o", po::value<std::string>()->default_value(""), "directory: soft/ and ed/ run directories")(
      "quiet,q", "no progress line");
  auto p =
      parse(args, desc, "usage: shaker compare SCENE [--set KEY=VALUE ...] [--initial FILE] [--out DIR]");
  if (p.help) return 0;
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  State initial = initial_from(p.vm, scene);
  std::string out = p.vm["out"].as<std::string>();
  RunSummary r[2];
  const char* names[2] = {"soft", "ed"};
  for (int k = 0; k < 2; ++k) {
    auto backend = make_backend(names[k], scene, initial);
    RunOptions o;
    o.quiet = p.vm.count("quiet") > 0;
    o.out_dir = out.empty() ? "" : out + "/" + names[k];
    r[k] = run_scene(*backend, scene, o);
  }
  std::cout << std::setprecision(4) << "both backends from the same initial state, Gamma = " << scene.Gamma
            << "\n";
  std::cout << "quantity            soft                 ed                   ed - soft (sigma)\n";
  auto row = [&](const char* name, Estimate a, Estimate b, double unit) {
    double diff = b.value - a.value, err = std::hypot(a.error, b.error);
    std::cout << std::left << std::setw(20) << name << std::setw(21)
              << (std::to_string(a.value * unit).substr(0, 8) + " +- " +
                  std::to_string(a.error * unit).substr(0, 6))
              << std::setw(21)
              << (std::to_string(b.value * unit).substr(0, 8) + " +- " +
                  std::to_string(b.error * unit).substr(0, 6))
              << diff * unit << " (" << (err > 0 ? diff / err : 0) << ")\n";
  };
  row("T_H [cm^2/s^2]", r[0].T_H, r[1].T_H, 1e4);
  row("T_V [cm^2/s^2]", r[0].T_V, r[1].T_V, 1e4);
  row("kurtosis", r[0].kurtosis, r[1].kurtosis, 1);
  row("P0 (with plate)", r[0].with_plate, r[1].with_plate, 1);
  std::cout << "wall seconds        " << r[0].wall_seconds << "  " << r[1].wall_seconds << "\n";
  return 0;
}

}  // namespace shaker

namespace shaker {

int command_resume(const std::vector<std::string>& args) {
  po::options_description desc("shaker resume options");
  desc.add_options()("help,h", "show this help")("dir", po::value<std::string>(),
                                                 "run directory with checkpoint.bin")(
      "threads,t", po::value<int>()->default_value(1),
      "threads for this one run (soft backend; the numbers do not depend on it)")(
      "json", "print summary as JSON on stdout")("quiet,q", "no progress line");
  po::positional_options_description pos;
  pos.add("dir", 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).positional(pos).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: shaker resume DIR\n" << desc << "\n";
    return 0;
  }
  if (!vm.count("dir")) throw InputError("resume: give the run directory (shaker resume DIR)");
  std::string dir = vm["dir"].as<std::string>();
  std::string path = dir + "/checkpoint.bin";
  if (std::filesystem::exists(dir + "/summary.json") && !std::filesystem::exists(path))
    throw InputError(dir + ": the run is complete; nothing to resume");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open checkpoint");
  std::stringstream buffer;
  buffer << in.rdbuf();
  ArchiveReader archive(unseal(buffer.str(), path), path);
  CheckpointHeader header = read_checkpoint_header(archive);
  Scene scene = default_scene(header.scene_overrides);
  auto backend = make_backend(header.backend, scene, initial_state(scene));
  set_threads(*backend, vm["threads"].as<int>());
  RunOptions options = header.options;
  options.out_dir = dir;
  options.quiet = vm.count("quiet") > 0;
  RunSummary r = resume_scene(*backend, scene, options, archive);
  return report_run(r, *backend, scene, options, vm.count("json") > 0);
}

}  // namespace shaker
