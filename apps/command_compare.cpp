// shaker compare: both backends from one initial state, and their differences in units of the error.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "core/directory_lock.hpp"
#include "core/initial_state.hpp"
#include "core/memory_budget.hpp"
#include "core/number_format.hpp"
#include "core/run_fields.hpp"
#include "core/spring_dashpot.hpp"

namespace po = boost::program_options;

namespace shaker {

namespace {

// The two collision laws side by side: a difference in the table is a difference of law unless these agree.
void print_collision_laws(const Scene& scene, const RunSummary& ed_run) {
  const Measures& ed = ed_run.law;
  const double soft_e[2] = {restitution(scene, ContactGeometry::pair),
                            restitution(scene, ContactGeometry::wall)};
  const double soft_beta[2] = {tangential_restitution(scene, ContactGeometry::pair),
                               tangential_restitution(scene, ContactGeometry::wall)};
  const double ed_e[2] = {ed.at("restitution_pair"), ed.at("restitution_wall")};
  const double ed_beta[2] = {ed.at("tangential_restitution_pair"), ed.at("tangential_restitution_wall")};
  auto law = [](const double* e, const double* beta) {
    std::ostringstream text;
    text << std::setprecision(4) << std::left << std::setw(8) << e[0] << std::setw(8) << e[1];
    for (int k = 0; k < 2; ++k)
      text << std::setw(8)
           << (beta[k] == -1 ? std::string("smooth")
                             : (std::ostringstream() << std::setprecision(4) << beta[k]).str());
    return text.str();
  };
  std::cout << "collision laws      restitution     tangential restitution\n"
            << "                    pair    plate   pair    plate\n";
  std::cout << "  soft              " << law(soft_e, soft_beta) << "(from Y, gamma_n, gamma_s)\n";
  std::cout << "  ed                " << law(ed_e, ed_beta) << "\n";
  std::cout << "  ed remedies (share of the collisions each could touch):";
  for (const auto& [remedy, share] : remedy_fractions(ed_run.diagnostics))
    std::cout << " " << remedy << " " << 100 * share << "%";
  std::cout << "\n";
  const double tolerance = 1e-6;
  bool differ = false;
  for (int k = 0; k < 2; ++k)
    differ = differ || std::abs(soft_e[k] - ed_e[k]) > tolerance ||
             std::abs(soft_beta[k] - ed_beta[k]) > tolerance;
  if (differ)
    std::cout
        << "note: the two laws differ, so the differences above mix law and method; --set match=soft gives "
           "the event-driven backend the soft law's restitutions (e and beta)\n";
}

}  // namespace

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
  // One backend at a time, beside the shared initial state.
  refuse_unless_memory_fits(std::max(run_memory_estimate("soft", scene), run_memory_estimate("ed", scene)),
                            "compare (N = " + std::to_string(scene.N) + ")");
  warn_if_plate_too_fast("soft", scene, scene.Gamma);
  State initial = initial_from(p.vm, scene);
  std::string out = output_path("--out", p.vm["out"].as<std::string>());
  const char* names[2] = {"soft", "ed"};
  // Each backend built once and dropped before anything is written: one that refuses the scene (a box too
  // small for the event-driven cells) is refused here, not after the soft run has filled the directory.
  for (const char* name : names) make_backend(name, scene, initial);
  refuse_other_outputs(out, "comparison");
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
  std::cout << std::left << std::setw(20) << "quantity" << std::setw(24) << "soft" << std::setw(24) << "ed"
            << "ed - soft (sigma)\n";
  auto row = [&](const char* name, Estimate a, Estimate b) {
    double diff = b.value - a.value, err = std::hypot(a.error, b.error);
    std::cout << std::left << std::setw(20) << name << std::setw(24) << with_error(a.value, a.error)
              << std::setw(24) << with_error(b.value, b.error) << with_error(diff, err) << " ("
              << std::setprecision(2) << std::fixed << (err > 0 ? diff / err : 0) << ")\n"
              << std::defaultfloat << std::setprecision(4);
  };
  row("T_H [m^2/s^2]", r[0].T_H, r[1].T_H);
  row("T_V [m^2/s^2]", r[0].T_V, r[1].T_V);
  row("kurtosis", r[0].kurtosis, r[1].kurtosis);
  row("P0 (with plate)", r[0].with_plate, r[1].with_plate);
  std::cout << "wall seconds        " << r[0].wall_seconds << "  " << r[1].wall_seconds << "\n";
  print_collision_laws(scene, r[1]);
  for (const auto& run : r)
    for (const std::string& warning : remedy_warnings(run.diagnostics)) std::cout << warning << "\n";
  return 0;
}

}  // namespace shaker
