// shaker sweep: Gamma sweeps of one scene over seeds.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "apps/sweep_jobs.hpp"
#include "apps/world.hpp"
#include "core/directory_lock.hpp"
#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "core/number_format.hpp"

namespace po = boost::program_options;

namespace shaker {

namespace {
// Gamma_c with its statistical and window-systematic errors and chi^2, then the markers that need no window.
void print_transition(const SweepResult& r) {
  const WindowSystematic& w = r.markers.window;
  if (!r.fit.ok) {
    std::cout << "  Gamma_c: no linear window found\n";
  } else {
    std::cout << "  Gamma_c = " << with_error(r.fit.gamma_c, r.fit.gamma_c_err) << " (stat)";
    if (w.ok && w.fits > 1)
      std::cout << " +- " << std::setprecision(2) << w.systematic << std::setprecision(4) << " (sys, "
                << w.fits << " windows: " << w.low << " .. " << w.high << ")";
    std::cout << ", linear fit of " << r.fit.points << " points, Gamma " << r.fit.gamma_lo << " .. "
              << r.fit.gamma_hi << ", chi2_red " << std::setprecision(3) << r.fit.reduced_chi2
              << std::setprecision(4) << "\n";
  }
  const PowerLawFit& p = r.markers.power_law;
  if (p.ok)
    std::cout << "  free exponent T_H = B (Gamma - Gamma_c)^b: Gamma_c = "
              << with_error(p.gamma_c, p.gamma_c_err) << ", b = " << with_error(p.exponent, p.exponent_err)
              << ", chi2_red " << std::setprecision(3) << p.reduced_chi2 << std::setprecision(4) << "\n";
  const CollapsePoint& c = r.markers.collapse;
  if (c.ok)
    std::cout << "  collapse (P_0 at half its low-Gamma value " << with_error(c.low_value, c.low_value_err)
              << "): Gamma = " << with_error(c.gamma, c.gamma_err) << "\n";
  else
    std::cout << "  collapse: none marked on this schedule\n";
  const FluctuationPeak& f = r.markers.susceptibility_peak;
  if (f.ok)
    std::cout << "  P_0 susceptibility N var(P_0) peaks at Gamma = " << with_error(f.gamma, f.gamma_err)
              << " (resolution), height " << std::setprecision(3) << f.height << std::setprecision(4) << "\n";
  else
    std::cout << "  P_0 susceptibility: no bracketed peak on this schedule\n";
}
}  // namespace

namespace {
// An interrupted sweep is continued (shaker resume), not started over in its directory.
void refuse_unfinished_sweeps(const std::string& out, const std::vector<long long>& seeds) {
  for (long long seed : seeds)
    if (const std::string c = out + "/seed_" + std::to_string(seed) + "/" + kSweepCheckpointFile;
        !out.empty() && std::filesystem::exists(c))
      throw InputError("--out " + out + ": holds an unfinished sweep (" + c +
                       "); continue it with shaker resume " + out + " or choose another directory");
}

}  // namespace

int command_sweep(const std::vector<std::string>& args) {
  po::options_description desc("shaker sweep options");
  add_scene_options(desc);
  add_sweep_options(desc, "25 points 6 .. 0.5");
  desc.add_options()("seeds", po::value<std::string>()->default_value("1"),
                     "comma-separated seeds, run in parallel")(
      "out,o", po::value<std::string>()->default_value(""),
      "directory: sweeps.csv (one row per seed), seed_K/sweep.csv, fit.json, point_*/")(
      "initial", po::value<std::string>(),
      "start every seed from this extended-XYZ state (a ramp's final state.xyz, for an up_ramp after it)");
  auto p = parse(args, desc,
                 "usage: shaker sweep SCENE [--backend soft|ed] [--seeds 1,2,3] [--out DIR]\n"
                 "       mpirun -np K shaker sweep ... spreads the seeds over K ranks");
  if (p.help) return 0;
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  SweepOptions o = sweep_options_from(p.vm);
  std::vector<long long> seeds = seed_list(p.vm["seeds"].as<std::string>());
  int jobs = jobs_from(p.vm);
  // Progress on and off a terminal (a batch log wants it too): each point of a single sweep, or each sweep
  // of several as it finishes.
  o.quiet = !(seeds.size() == 1 && world::size() == 1);
  const std::string backend = p.vm["backend"].as<std::string>(),
                    out = output_path("--out", p.vm["out"].as<std::string>());
  const int at_once = std::min<int>(jobs, static_cast<int>(seeds.size()));
  warn_if_plate_too_fast(backend, scene, sweep_gamma_max(scene, o));
  auto plan = seed_jobs(backend, scene, seeds, o, out);
  if (p.vm.count("initial")) {
    auto initial = std::make_shared<const State>(initial_from(p.vm, scene));
    for (auto& job : plan) job.initial = initial;
  } else {
    initial_from(p.vm, plan.front().scene);  // a layer that cannot be laid out is refused here, as by run
  }
  if (o.mode == SweepMode::up_ramp && !(o.gamma_min < scene.Gamma))
    throw InputError("--ramp-low " + exact_value(o.gamma_min) +
                     ": the up_ramp rises to the scene's Gamma = " + exact_value(scene.Gamma) +
                     ", so allowed range [0, " + exact_value(scene.Gamma) + ")");
  DirectoryLock lock;  // rank 0's: the other ranks write their seeds into it by design
  world::agree([&] {   // what a rank's node or the directory decides: no rank starts unless all passed
    refuse_unless_memory_fits(
        at_once * run_memory_estimate(backend, scene),
        "sweep (" + std::to_string(at_once) + " at a time, N = " + std::to_string(scene.N) + ")");
    refuse_other_outputs(out, "sweep");
    refuse_unfinished_sweeps(out, seeds);
    if (!out.empty() && world::rank() == 0) lock = DirectoryLock(out, "--out");
  });
  auto outcomes = run_sweep_jobs(plan, jobs, seeds.size() > 1);
  if (world::rank() != 0) return 0;
  if (!out.empty()) write_sweep_table(out + "/sweeps.csv", plan, outcomes, {"seed"});
  std::cout << std::setprecision(4);
  const int failures = report_failures("sweep", plan, outcomes);
  for (size_t k = 0; k < seeds.size(); ++k) {
    const SweepResult& r = outcomes[k].result;
    if (!outcomes[k].error.empty()) continue;
    std::cout << "seed " << seeds[k] << " (" << r.wall_seconds << " s):\n";
    // Columns as wide as their widest entry: values with errors vary in length.
    std::vector<std::array<std::string, 5>> table = {{"Gamma", "T_H m2/s2", "T_V m2/s2", "kappa", "P0"}};
    auto short_number = [](double v) {
      std::ostringstream text;
      text << std::setprecision(4) << v;
      return text.str();
    };
    for (const auto& pt : r.points)
      table.push_back({short_number(pt.gamma), with_error(pt.run.T_H.value, pt.run.T_H.error),
                       with_error(pt.run.T_V.value, pt.run.T_V.error), short_number(pt.run.kurtosis.value),
                       short_number(pt.run.with_plate.value)});
    std::array<size_t, 5> width{};
    for (const auto& row : table)
      for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size() + 2);
    for (const auto& row : table) {
      std::cout << "  " << std::left;
      for (size_t c = 0; c + 1 < row.size(); ++c)
        std::cout << std::setw(static_cast<int>(width[c])) << row[c];
      std::cout << row.back() << "\n";
    }
    std::cout << std::right;
    print_transition(r);
  }
  if (stop_signal() != 0) report_interruption("sweep", outcomes, out);
  return sweep_exit_status(failures);
}

}  // namespace shaker
