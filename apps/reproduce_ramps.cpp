#include "apps/reproduce_ramps.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "apps/figure_templates.hpp"
#include "apps/report_text.hpp"

namespace shaker {

namespace {

constexpr double kPaperStart = 6;  // the paper's ramp starts at its highest Gamma

std::string combined_text(const OverSeeds& o) {
  return o.seeds > 0 ? plus_minus(o.mean, o.error) : "—";
}

// One rate of one backend over its seeds, by both markers.
struct RampRate {
  double tau = 0;
  OverSeeds linear, collapse;
  double systematic = NAN;  // the linear fit's window systematic, mean over seeds
  std::string per_seed, window;
};

RampRate ramp_rate(const ClaimsPlan& plan, const std::vector<SweepOutcome>& outcomes,
                   const std::string& backend, double tau, const std::string& data) {
  namespace fs = std::filesystem;
  RampRate rate{tau, {}, {}, NAN, "", ""};
  std::vector<Estimate> linear, collapse;
  double systematic = 0;
  int windows = 0;
  for (size_t k = 0; k < plan.sweeps.size(); ++k) {
    const ClaimSweep& c = plan.sweeps[k];
    if (c.kind != ClaimSweep::Kind::ramp || c.backend != backend || c.tau != tau) continue;
    const SweepResult& r = outcomes[k].result;
    const CriticalFit& f = r.fit;
    const CollapsePoint& cp = r.markers.collapse;
    rate.per_seed += (rate.per_seed.empty() ? "" : ", ") + (!outcomes[k].error.empty() ? std::string("failed")
                                                            : f.ok ? plus_minus(f.gamma_c, f.gamma_c_err)
                                                                   : std::string("— (no fit)"));
    if (outcomes[k].error.empty() && f.ok) linear.push_back({f.gamma_c, f.gamma_c_err});
    if (outcomes[k].error.empty() && cp.ok) collapse.push_back({cp.gamma, cp.gamma_err});
    if (outcomes[k].error.empty() && r.markers.window.ok)
      systematic += r.markers.window.systematic, ++windows;
    if (f.ok && rate.window.empty())
      rate.window = std::to_string(f.points) + " (" + fixed_decimals(f.gamma_lo, 3) + "–" +
                    fixed_decimals(f.gamma_hi, 3) + ")";
    if (c.seed == 1 && fs::exists(c.job.dir + "/sweep.csv"))
      fs::copy_file(c.job.dir + "/sweep.csv", data + "/ramp_" + backend + "_tau" + exact_number(tau) + ".csv",
                    fs::copy_options::overwrite_existing);
  }
  rate.linear = over_seeds(linear), rate.collapse = over_seeds(collapse);
  if (windows) rate.systematic = systematic / windows;
  return rate;
}

std::string difference(const OverSeeds& a, const OverSeeds& b) {
  if (a.seeds == 0 || b.seeds == 0) return "—";
  return plus_minus(a.mean - b.mean, std::hypot(a.error, b.error));
}

// The slowest ramp against the quasi-static sweeps, by one marker, in words.
std::string verdict(const char* marker, const OverSeeds& slow, const OverSeeds& quasi) {
  if (slow.seeds == 0 || quasi.seeds == 0) return std::string(marker) + ": not measured";
  const double sigma = std::hypot(slow.error, quasi.error), gap = std::abs(slow.mean - quasi.mean);
  return std::string(marker) + " " + fixed_decimals(gap / std::max(sigma, 1e-300), 1) +
         "σ from quasi-static (" + combined_text(slow) + " against " + combined_text(quasi) + ")";
}

}  // namespace

std::string ramp_section(const ClaimsPlan& plan, const std::vector<SweepOutcome>& outcomes,
                         const QuasiStatic& quasi, const std::string& data, const std::string& figures,
                         std::string& script) {
  namespace fs = std::filesystem;
  std::ostringstream md;
  std::vector<double> taus;
  for (const auto& c : plan.sweeps)
    if (c.kind == ClaimSweep::Kind::ramp && std::find(taus.begin(), taus.end(), c.tau) == taus.end())
      taus.push_back(c.tau);
  md << "## The paper's ramp: how slow is slow enough\n\n"
     << "The paper holds about 10³ cycles at A₀ (Γ = 6), then ramps A/A₀ = 1 − t/τ with τ ≅ 10³ s and "
        "averages 100-cycle windows. Here each ramp holds "
     << plan.hold_cycles << " cycles at Γ₀ = " << exact_number(plan.ramp_start)
     << " (shaker's choice: the paper does not state where it starts), then ramps at the paper's rate dΓ/dt "
        "= 6/τ (so τ₀ = τ Γ₀/6) down to Γ = "
     << exact_number(plan.ramp_end) << ", one point per " << plan.window_cycles
     << "-cycle window at its mid-window Γ, one backend throughout. Two markers, as for the quasi-static "
        "sweeps: the linear fit T_H = B(Γ − Γ_c) in the default window, and the collapse point. Both go "
        "down only: how the layer melts on the way up is docs/FINDINGS.md's hysteresis loop "
        "(`scripts/hysteresis_loop`), and the relaxation times that say what slow enough means are its "
        "quench and hold (`scripts/quench_relaxation`).\n\n"
     << "| backend | τ [s] | dΓ/dt [1/s] | linear Γ_c over seeds | its window systematic | per seed | fit "
        "points "
        "(window) | linear: ramp − quasi-static | collapse point over seeds | collapse: ramp − quasi-static "
        "|\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> verdicts;
  for (const char* backend : {"soft", "ed"}) {
    const bool soft = std::string(backend) == "soft";
    const OverSeeds qs_linear{soft ? quasi.soft.gamma_c : quasi.ed.gamma_c,
                              soft ? quasi.soft.gamma_c_err : quasi.ed.gamma_c_err, NAN,
                              soft ? quasi.soft.fits : quasi.ed.fits};
    const OverSeeds& qs_collapse = soft ? quasi.soft_collapse : quasi.ed_collapse;
    const std::string name = soft ? "soft" : "event-driven";
    RampRate slowest;
    for (double tau : taus) {
      const RampRate r = ramp_rate(plan, outcomes, backend, tau, data);
      md << "| " << name << " | " << exact_number(tau) << " | " << exact_number(kPaperStart / tau) << " | "
         << combined_text(r.linear) << " | "
         << (std::isfinite(r.systematic) ? "± " + significant(r.systematic, 2) : "—") << " | "
         << (r.per_seed.empty() ? "—" : r.per_seed) << " | " << (r.window.empty() ? "—" : r.window) << " | "
         << difference(r.linear, qs_linear) << " | " << combined_text(r.collapse) << " | "
         << difference(r.collapse, qs_collapse) << " |\n";
      slowest = r;
    }
    md << "| " << name << " | quasi-static (the sweeps above) | — | " << combined_text(qs_linear)
       << " | — | — | — | — | " << combined_text(qs_collapse) << " | — |\n";
    if (!taus.empty())
      verdicts.push_back("- " + std::string(soft ? "Soft" : "Hard") +
                         " spheres at the slowest ramp (τ = " + exact_number(slowest.tau) +
                         " s): " + verdict("linear Γ_c", slowest.linear, qs_linear) + "; " +
                         verdict("collapse point", slowest.collapse, qs_collapse) +
                         ". Agreement within 2σ says the rate no longer moves that marker; it is not a "
                         "test of hysteresis, since both protocols only go down.");
  }
  md << "\n";
  for (const auto& v : verdicts) md << v << "\n";
  md << "\n";
  std::string list;
  for (double tau : taus) list += (list.empty() ? "" : " ") + exact_number(tau);
  for (const auto& [csv, name] : {std::pair{quasi.soft_sweep_csv, "soft"}, {quasi.ed_sweep_csv, "ed"}})
    if (fs::exists(csv))
      fs::copy_file(csv, data + "/quasistatic_" + name + ".csv", fs::copy_options::overwrite_existing);
  script += "reset\n" + gnuplot_assignment("dir", data) +
            gnuplot_assignment("png", figures + "/ramp_tau.png") + "taus = '" + list +
            "'\ncycles = " + exact_number(quasi.cycles_per_point) + "\n" + figure_script("ramp_tau.gp", {});
  md << "![T_H through the transition at each ramp rate and quasi-static](figures/ramp_tau.png)\n\n"
     << "*T_H against Γ for each ramp (lines, one point per " << plan.window_cycles
     << "-cycle window, seed 1) and the quasi-static sweep (points, seed 1), soft spheres left, hard spheres "
        "right. Read off where the curves part: above Γ_c they coincide, so the gas follows the drive at "
        "every rate; a faster ramp leaves the layer hotter below Γ_c. Data: `plots/ramp_*.csv`, "
        "`plots/quasistatic_*.csv` in the work directory; script: `scripts/figures/ramp_tau.gp`.*\n\n";
  return md.str();
}

}  // namespace shaker
