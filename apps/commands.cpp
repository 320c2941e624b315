#include "apps/commands.hpp"

#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/run.hpp"
#include "core/spring_dashpot.hpp"
#include "core/xyz_io.hpp"
#include "eventdriven/ed_backend.hpp"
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

namespace {

struct Parsed {
  po::variables_map vm;
  bool help = false;
};

Parsed parse(const std::vector<std::string>& args, po::options_description& desc, const std::string& usage) {
  po::positional_options_description pos;
  pos.add("scene", 1);
  Parsed p;
  po::store(po::command_line_parser(args).options(desc).positional(pos).run(), p.vm);
  if (p.vm.count("help")) {
    std::cout << usage << "\n" << desc << "\n";
    p.help = true;
    return p;
  }
  po::notify(p.vm);
  return p;
}

void add_scene_options(po::options_description& desc) {
  desc.add_options()("help,h", "show this help")(
      "scene", po::value<std::string>()->default_value("default"), "scene file, or 'default' (the paper's)")(
      "set", po::value<std::vector<std::string>>()->composing(), "override a scene key: --set KEY=VALUE");
}

std::vector<std::string> overrides_of(const po::variables_map& vm) {
  return vm.count("set") ? vm["set"].as<std::vector<std::string>>() : std::vector<std::string>{};
}

}  // namespace

int command_run(const std::vector<std::string>& args, const std::string& command_line) {
  po::options_description desc("shaker run options");
  add_scene_options(desc);
  desc.add_options()("backend,b", po::value<std::string>()->default_value("soft"), "dynamics: soft (soft-sphere MD) or ed (event-driven hard spheres)")(
      "initial", po::value<std::string>(), "start from this extended-XYZ state instead of the seeded layer")(
      "out,o", po::value<std::string>()->default_value(""), "run directory to write (empty: print only)")(
      "snapshot-every", po::value<double>()->default_value(0), "write a snapshot every this many cycles")(
      "json", "print summary as JSON on stdout")("quiet,q", "no progress line");
  auto p = parse(args, desc, "usage: shaker run SCENE [--backend soft] [--set KEY=VALUE ...] [--out DIR]");
  if (p.help) return 0;
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  State initial;
  if (p.vm.count("initial")) {
    std::string file = p.vm["initial"].as<std::string>();
    initial = read_xyz_file(file);
    validate_state(initial, scene, file);
  } else {
    initial = initial_state(scene);
  }
  auto backend = make_backend(p.vm["backend"].as<std::string>(), scene, initial);
  RunOptions options;
  options.out_dir = p.vm["out"].as<std::string>();
  options.quiet = p.vm.count("quiet") > 0;
  options.snapshot_every_cycles = p.vm["snapshot-every"].as<double>();
  options.command_line = command_line;
  if (!options.out_dir.empty() && std::filesystem::exists(options.out_dir + "/summary.json"))
    throw InputError("--out " + options.out_dir + ": holds a complete run already; choose another directory");
  RunSummary r = run_scene(*backend, scene, options);
  if (p.vm.count("json")) {
    nlohmann::json j = {{"backend", backend->name()}, {"gamma", r.gamma},     {"T_H", r.T_H.value},
                        {"T_H_err", r.T_H.error},    {"T_V", r.T_V.value},   {"T_V_err", r.T_V.error},
                        {"kurtosis", r.kurtosis.value}, {"wall_seconds", r.wall_seconds}};
    for (auto& [k, v] : r.counters) j[k] = v;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << std::setprecision(4);
  std::cout << "backend " << backend->name() << "  N = " << scene.N << "  Gamma = " << r.gamma << "  ("
            << scene.average_cycles << " cycles averaged after " << scene.equilibrate_cycles << ")\n";
  std::cout << "T_H = " << r.T_H.value * 1e4 << " +- " << r.T_H.error * 1e4 << " cm^2/s^2\n";
  std::cout << "T_V = " << r.T_V.value * 1e4 << " +- " << r.T_V.error * 1e4 << " cm^2/s^2\n";
  std::cout << "T_H/T_V = " << (r.T_V.value > 0 ? r.T_H.value / r.T_V.value : 0) << "   kurtosis = "
            << r.kurtosis.value << " +- " << r.kurtosis.error << "\n";
  auto work = r.counters[backend->work_unit()];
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
  desc.add_options()("json", "print JSON for scripts");
  auto p = parse(args, desc, "usage: shaker laws SCENE [--json] [--set KEY=VALUE ...]");
  if (p.help) return 0;
  Scene s = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  NormalLaw pair = normal_law(s, ContactGeometry::pair), wall = normal_law(s, ContactGeometry::wall);
  double interval = 1.0 / (s.nu * s.samples_per_cycle);
  double dt = interval / std::ceil(interval / time_step(s) * (1 - 1e-12));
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
            << (s.tangential_velocity == TangentialVelocity::contact_point ? "contact point (v + R w x n)"
                                                                            : "translational only (paper's text)")
            << "\n";
  return 0;
}

int command_keys(const std::vector<std::string>&) {
  for (auto& [key, help] : scene_keys()) std::cout << std::left << std::setw(20) << key << " " << help << "\n";
  return 0;
}

}  // namespace shaker
