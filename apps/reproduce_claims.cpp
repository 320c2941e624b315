#include "apps/reproduce_claims.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "apps/figure_templates.hpp"
#include "apps/report_text.hpp"
#include "apps/reproduce_maps.hpp"
#include "apps/reproduce_ramps.hpp"
#include "core/atomic_file.hpp"
#include "core/number_format.hpp"
#include "core/scene.hpp"

namespace shaker {

namespace {

constexpr double kPaperStart = 6;  // the paper's ramp starts at its highest Gamma

}  // namespace

ClaimsPlan plan_claims(const std::vector<std::string>& user, bool quick, const std::string& out) {
  ClaimsPlan plan;
  plan.quick = quick;
  if (quick) {
    plan.ramp_start = 1.2, plan.ramp_end = 0.6, plan.hold_cycles = 20, plan.window_cycles = 20;
    plan.map_gammas = {1.0, 0.85, 0.7, 0.6, 0.5};
    plan.map_equilibrate = 10, plan.map_average = 20;
  } else {
    plan.map_gammas = {1.4, 1.2, 1.1, 1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7, 0.65, 0.6, 0.5};
  }
  // Beside the variants' directories (OUT/NAME/seed_K), where shaker resume OUT finds interrupted sweeps.
  const std::string& root = out;
  // The user's --set come last, so that they win, as they do for reproduce's other sweeps.
  auto with = [&](std::vector<std::string> o) {
    o.insert(o.end(), user.begin(), user.end());
    return o;
  };
  const std::vector<double> taus = quick ? std::vector<double>{30} : std::vector<double>{100, 300, 1000};
  const std::vector<long long> ramp_seeds = quick ? std::vector<long long>{1} : std::vector<long long>{1, 2};
  for (const char* backend : {"soft", "ed"})
    for (double tau : taus)
      for (long long seed : ramp_seeds) {
        // The paper's rate dGamma/dt = 6 / tau, from ramp_start: the same rate through the transition.
        const double tau_here = tau * plan.ramp_start / kPaperStart;
        ClaimSweep c{ClaimSweep::Kind::ramp, backend, tau, 0, 0, seed, {}};
        const std::string dir =
            root + "/ramp_" + backend + "_tau" + exact_number(tau) + "/seed_" + std::to_string(seed);
        c.job.label =
            std::string("ramp ") + backend + " tau " + exact_number(tau) + " seed " + std::to_string(seed);
        c.job.backend = backend;
        c.job.scene = default_scene(
            with({"Gamma=" + exact_number(plan.ramp_start), "tau=" + exact_number(tau_here),
                  "equilibrate_cycles=" + exact_number(plan.hold_cycles),
                  "average_cycles=" + exact_number(plan.window_cycles), "seed=" + std::to_string(seed)}));
        c.job.options.mode = SweepMode::ramp;
        c.job.options.gamma_min = plan.ramp_end;
        c.job.options.backend = backend;
        c.job.options.out_dir = c.job.dir = dir;
        plan.sweeps.push_back(std::move(c));
      }
  for (const MapAxes& m : map_axes(quick))
    for (double b : m.seconds)
      for (double a : m.firsts) {
        ClaimSweep c{ClaimSweep::Kind::map, m.backend, 0, a, b, 1, {}};
        std::vector<std::string> keys = {m.first + "=" + exact_number(a), m.second + "=" + exact_number(b),
                                         "equilibrate_cycles=" + exact_number(plan.map_equilibrate),
                                         "average_cycles=" + exact_number(plan.map_average), "seed=1"};
        if (!m.second_partner.empty()) keys.push_back(m.second_partner + "=" + exact_number(b));
        const std::string tag = m.first + "_" + exact_number(a) + "_" + m.second + "_" + exact_number(b);
        c.job.label = "map " + m.backend + " " + m.first + " " + exact_number(a) + " " + m.second + " " +
                      exact_number(b);
        c.job.backend = m.backend;
        c.job.scene = default_scene(with(keys));
        c.job.options.gammas = plan.map_gammas;
        c.job.options.backend = m.backend;
        c.job.options.out_dir = c.job.dir = root + "/map_" + m.backend + "_" + tag + "/seed_1";
        plan.sweeps.push_back(std::move(c));
      }
  // What the report states is what ran.
  for (const auto& c : plan.sweeps)
    if (c.kind == ClaimSweep::Kind::ramp)
      plan.hold_cycles = c.job.scene.equilibrate_cycles, plan.window_cycles = c.job.scene.average_cycles;
    else
      plan.map_equilibrate = c.job.scene.equilibrate_cycles, plan.map_average = c.job.scene.average_cycles;
  return plan;
}

std::string claims_report(const ClaimsPlan& plan, const std::vector<SweepOutcome>& outcomes,
                          const QuasiStatic& quasi, const std::string& data, const std::string& figures,
                          std::string& script) {
  std::string candidates;
  std::string md = ramp_section(plan, outcomes, quasi, data, figures, script) +
                   map_section(plan, outcomes, data, figures, script, candidates);
  md +=
      "## Where the paper's Γ_c = 0.763 comes from\n\nThe paper's value matches neither reading of its "
      "stated "
      "parameters (the first table: the printed γ_n = 200 s⁻¹; the robustness table: γ_n for pair "
      "restitution 0.95). The maps' points within 0.01 of 0.763 or of the experiment's 0.77, and where Γ_c "
      "crosses them between neighbouring grid points along the normal axis:\n\n"
      "| backend | reading | how | Γ_c measured | target |\n|---|---|---|---|---|\n";
  md += candidates.empty() ? "| — | no grid reading within 0.01 | — | — | — |\n" : candidates;
  md += "\n";
  return md;
}

}  // namespace shaker
