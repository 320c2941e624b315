// shaker compare: both backends from one initial state, and their differences in units of the error.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "core/directory_lock.hpp"
#include "core/initial_state.hpp"
#include "core/run_fields.hpp"

namespace po = boost::program_options;

namespace shaker {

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
  const char* names[2] = {"soft", "ed"};
  DirectoryLock lock;
  if (!out.empty()) {
    for (const char* name : names)
      if (std::filesystem::exists(out + "/" + name + "/summary.json"))
        throw InputError("--out " + out + ": holds a comparison already; choose another directory");
    lock = DirectoryLock(out, "--out");
  }
  RunSummary r[2];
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
  for (const auto& run : r)
    for (const std::string& warning : remedy_warnings(run.counters)) std::cout << warning << "\n";
  return 0;
}

}  // namespace shaker
