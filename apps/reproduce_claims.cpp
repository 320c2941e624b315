#include "apps/reproduce_claims.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "apps/figure_templates.hpp"
#include "core/atomic_file.hpp"
#include "core/number_format.hpp"
#include "core/scene.hpp"

namespace shaker {

namespace {

constexpr double kPaperGammaC = 0.763, kExperimentGammaC = 0.77;
constexpr double kPaperStart = 6;  // the paper's ramp starts at its highest Gamma

// One map: two scene keys (the second may set a partner key to the same value, as beta_wall follows beta).
struct MapAxes {
  std::string backend, first, second, second_partner;
  std::vector<double> firsts, seconds;
  double frictionless;  // the second axis' value without tangential dissipation
  std::string title, first_symbol, second_symbol, csv;
};

std::vector<MapAxes> map_axes(bool quick) {
  if (quick)
    return {
        {"soft",
         "gamma_n",
         "gamma_s",
         "",
         {120, 200},
         {0, 100},
         0,
         "soft spheres",
         "γ_n",
         "γ_s",
         "soft_map.csv"},
        {"ed", "e", "beta", "beta_wall", {0.9, 0.95}, {-1, 0}, -1, "hard spheres", "e", "β", "ed_map.csv"}};
  // gamma_n = 73 s^-1 gives pair restitution 0.95, 200 is the paper's printed value; gamma_s = 100 is the
  // paper's. e = 0.87 is the soft law's pair restitution at the paper's gamma_n.
  return {{"soft",
           "gamma_n",
           "gamma_s",
           "",
           {73, 120, 200, 300},
           {0, 50, 100, 200},
           0,
           "soft spheres",
           "γ_n",
           "γ_s",
           "soft_map.csv"},
          {"ed",
           "e",
           "beta",
           "beta_wall",
           {0.87, 0.9, 0.95, 0.98},
           {-1, -0.5, 0, 0.5},
           -1,
           "hard spheres",
           "e",
           "β",
           "ed_map.csv"}};
}

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(12) << v;
  return s.str();
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "—";
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

// with_error's value and error, written as the report writes them.
std::string pm(double value, double error) {
  std::string s = with_error(value, error);
  const size_t at = s.find(" +- ");
  return at == std::string::npos ? s : s.replace(at, 4, " ± ");
}

std::string fit_text(const CriticalFit& f) {
  return f.ok ? pm(f.gamma_c, f.gamma_c_err) : "— (no fit)";
}
std::string combined_text(const CombinedFit& c) {
  return c.fits > 0 ? pm(c.gamma_c, c.gamma_c_err) : "—";
}

const std::pair<double, double> kNoPoint{NAN, NAN};

// The immobile and hexagonal fractions of the point at gamma (NaN where the schedule has none).
std::pair<double, double> stability_at(const SweepResult& r, double gamma) {
  for (const auto& p : r.points)
    if (std::abs(p.gamma - gamma) < 1e-9) return {p.run.immobile.value, p.run.hexagonal.value};
  return kNoPoint;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
  std::string text(int decimals) const {
    if (empty()) return "—";
    return lo == hi ? fixed(lo, decimals) : fixed(lo, decimals) + "–" + fixed(hi, decimals);
  }
};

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
            root + "/ramp_" + backend + "_tau" + number(tau) + "/seed_" + std::to_string(seed);
        c.job.label =
            std::string("ramp ") + backend + " tau " + number(tau) + " seed " + std::to_string(seed);
        c.job.backend = backend;
        c.job.scene = default_scene(
            with({"Gamma=" + number(plan.ramp_start), "tau=" + number(tau_here),
                  "equilibrate_cycles=" + number(plan.hold_cycles),
                  "average_cycles=" + number(plan.window_cycles), "seed=" + std::to_string(seed)}));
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
        std::vector<std::string> keys = {m.first + "=" + number(a), m.second + "=" + number(b),
                                         "equilibrate_cycles=" + number(plan.map_equilibrate),
                                         "average_cycles=" + number(plan.map_average), "seed=1"};
        if (!m.second_partner.empty()) keys.push_back(m.second_partner + "=" + number(b));
        const std::string tag = m.first + "_" + number(a) + "_" + m.second + "_" + number(b);
        c.job.label = "map " + m.backend + " " + m.first + " " + number(a) + " " + m.second + " " + number(b);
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

namespace {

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
     << plan.hold_cycles << " cycles at Γ₀ = " << number(plan.ramp_start)
     << ", then ramps at the paper's rate dΓ/dt = 6/τ (so τ₀ = τ Γ₀/6) down to Γ = " << number(plan.ramp_end)
     << ", one point per " << plan.window_cycles
     << "-cycle window at its mid-window Γ, one backend throughout; Γ_c is the same fit T_H = B(Γ − Γ_c) as "
        "for the quasi-static sweeps. Starting at Γ₀ = 2 instead of 6 saves two thirds of the cycles; what "
        "matters near Γ_c is the rate (docs/CLAIMS.md: at the τ = 10³ s rate, 0.907 ± 0.003 from Γ₀ = 2 "
        "against 0.909 ± 0.002 from Γ₀ = 6).\n\n"
     << "| backend | τ [s] | dΓ/dt [1/s] | Γ_c over seeds | per seed | fit points (window) | ramp − "
        "quasi-static |\n|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::vector<std::pair<double, CombinedFit>>> by_backend;
  for (const char* backend : {"soft", "ed"}) {
    const CombinedFit& qs = std::string(backend) == "soft" ? quasi.soft : quasi.ed;
    for (double tau : taus) {
      std::vector<CriticalFit> fits;
      std::string per, window;
      for (size_t k = 0; k < plan.sweeps.size(); ++k) {
        const ClaimSweep& c = plan.sweeps[k];
        if (c.kind != ClaimSweep::Kind::ramp || c.backend != backend || c.tau != tau) continue;
        const CriticalFit& f = outcomes[k].result.fit;
        per += (per.empty() ? "" : ", ") + (outcomes[k].error.empty() ? fit_text(f) : "failed");
        if (f.ok) {
          fits.push_back(f);
          if (window.empty())
            window =
                std::to_string(f.points) + " (" + fixed(f.gamma_lo, 3) + "–" + fixed(f.gamma_hi, 3) + ")";
        }
        if (c.seed == 1 && fs::exists(c.job.dir + "/sweep.csv"))
          fs::copy_file(c.job.dir + "/sweep.csv", data + "/ramp_" + backend + "_tau" + number(tau) + ".csv",
                        fs::copy_options::overwrite_existing);
      }
      const CombinedFit cf = combine_fits(fits);
      by_backend[backend].push_back({tau, cf});
      std::string diff = "—";
      if (cf.fits > 0 && qs.fits > 0)
        diff = pm(cf.gamma_c - qs.gamma_c, std::hypot(cf.gamma_c_err, qs.gamma_c_err));
      md << "| " << (std::string(backend) == "soft" ? "soft" : "event-driven") << " | " << number(tau)
         << " | " << number(kPaperStart / tau) << " | " << combined_text(cf) << " | " << per << " | "
         << (window.empty() ? "—" : window) << " | " << diff << " |\n";
    }
    md << "| " << (std::string(backend) == "soft" ? "soft" : "event-driven")
       << " | quasi-static (the sweeps above) | — | " << combined_text(qs) << " | — | — | — |\n";
  }
  md << "\n";
  // What the table says, in words: the trend with tau and whether the slowest ramp meets the quasi-static.
  for (const std::string backend : {"soft", "ed"}) {
    const auto& rows = by_backend[backend];
    const CombinedFit& qs = backend == "soft" ? quasi.soft : quasi.ed;
    if (rows.empty() || rows.back().second.fits == 0 || qs.fits == 0) continue;
    const auto& slow = rows.back();
    const double gap = slow.second.gamma_c - qs.gamma_c,
                 sigma = std::hypot(slow.second.gamma_c_err, qs.gamma_c_err);
    md << "- " << (backend == "soft" ? "Soft spheres" : "Hard spheres") << ": Γ_c ";
    for (size_t k = 0; k < rows.size(); ++k)
      md << (k ? (k + 1 == rows.size() ? " and " : ", ") : "") << combined_text(rows[k].second)
         << " (τ = " << number(rows[k].first) << " s)";
    md << "; at the slowest ramp " << fixed(std::abs(gap) / std::max(sigma, 1e-300), 1)
       << "σ from the quasi-static sweep (" << combined_text(qs) << "): "
       << (std::abs(gap) <= 2 * sigma ? "they agree: rate, not hysteresis (scripts/hysteresis_loop)."
                                      : "they differ with the rate.")
       << "\n";
  }
  md << "\n";
  {
    std::string list;
    for (double tau : taus) list += (list.empty() ? "" : " ") + number(tau);
    for (const auto& [csv, name] : {std::pair{quasi.soft_sweep_csv, "soft"}, {quasi.ed_sweep_csv, "ed"}})
      if (fs::exists(csv))
        fs::copy_file(csv, data + "/quasistatic_" + name + ".csv", fs::copy_options::overwrite_existing);
    script += "reset\n" + gnuplot_assignment("dir", data) +
              gnuplot_assignment("png", figures + "/ramp_tau.png") + "taus = '" + list +
              "'\ncycles = " + number(quasi.cycles_per_point) + "\n" + figure_script("ramp_tau.gp", {});
  }
  md << "![T_H through the transition at each ramp rate and quasi-static](figures/ramp_tau.png)\n\n"
     << "*T_H against Γ for each ramp (lines, one point per " << plan.window_cycles
     << "-cycle window, seed 1) and the quasi-static sweep (points, seed 1), soft spheres left, hard spheres "
        "right. Read off where the curves part: above Γ_c they coincide, so the gas follows the drive at "
        "every rate; a faster ramp leaves the layer hotter below Γ_c. Data: `plots/ramp_*.csv`, "
        "`plots/quasistatic_*.csv` in the work directory; script: `scripts/figures/ramp_tau.gp`.*\n\n";
  return md.str();
}

std::string map_section(const ClaimsPlan& plan, const std::vector<SweepOutcome>& outcomes,
                        const std::string& data, const std::string& figures, std::string& script,
                        std::string& candidates) {
  std::ostringstream md;
  const double low = plan.map_gammas.back(), next = plan.map_gammas[plan.map_gammas.size() - 2];
  md << "## The paper's two claims: Γ_c and cluster stability over the dissipation\n\n"
     << "The paper: \"Γ_c is primarily determined by γ_n, while the stability of the clusters is governed by "
        "γ_s\". Each grid point is a quasi-static sweep over "
     << plan.map_gammas.size() << " values of Γ (" << number(plan.map_gammas.front()) << " to " << number(low)
     << "), " << plan.map_equilibrate << " cycles to equilibrate and " << plan.map_average
     << " averaged, one seed; the error is the fit's (seed-to-seed scatter at the paper's point is in the "
        "robustness table). Cluster stability is measured directly, not through Γ_c: the immobile fraction "
        "(horizontal speed below 5% of √(2E₁)) and the hexagonal fraction (|ψ₆| > 0.7) at Γ = "
     << number(next) << " and " << number(low)
     << ", below Γ_c. The event-driven map moves β_wall with β, as a physical sphere's would.\n\n";
  candidates.clear();
  for (const MapAxes& m : map_axes(plan.quick)) {
    // grid[b][a]: the sweep at (first a, second b).
    std::map<double, std::map<double, const SweepResult*>> grid;
    for (size_t k = 0; k < plan.sweeps.size(); ++k) {
      const ClaimSweep& c = plan.sweeps[k];
      if (c.kind == ClaimSweep::Kind::map && c.backend == m.backend)
        grid[c.second][c.first] = outcomes[k].error.empty() ? &outcomes[k].result : nullptr;
    }
    auto fit_at = [&](double a, double b) -> const CriticalFit* {
      const SweepResult* r = grid[b][a];
      return r && r->fit.ok ? &r->fit : nullptr;
    };
    std::ostringstream csv;
    csv << m.first << "," << m.second << ",Gamma_c,Gamma_c_err,immobile_at_" << number(next)
        << ",hexagonal_at_" << number(next) << ",immobile_at_" << number(low) << ",hexagonal_at_"
        << number(low) << "\n"
        << std::setprecision(8);
    // A table's header: the second axis down, the first across.
    auto header = [&] {
      md << "| " << m.second_symbol << " \\ " << m.first_symbol << " |";
      for (double a : m.firsts) md << " " << number(a) << " |";
      md << "\n|---|";
      for (size_t k = 0; k < m.firsts.size(); ++k) md << "---|";
      md << "\n";
    };
    md << "### " << m.title << ": " << m.first_symbol << " × " << m.second_symbol << "\n\nΓ_c:\n\n";
    header();
    for (double b : m.seconds) {
      md << "| " << number(b) << " |";
      for (double a : m.firsts) {
        const CriticalFit* f = fit_at(a, b);
        md << " " << (f ? pm(f->gamma_c, f->gamma_c_err) : std::string("—")) << " |";
        const SweepResult* r = grid[b][a];
        auto [im1, hx1] = r ? stability_at(*r, next) : kNoPoint;
        auto [im2, hx2] = r ? stability_at(*r, low) : kNoPoint;
        csv << a << "," << b << "," << (f ? f->gamma_c : NAN) << "," << (f ? f->gamma_c_err : NAN) << ","
            << im1 << "," << hx1 << "," << im2 << "," << hx2 << "\n";
      }
      md << "\n";
    }
    write_text_atomically(data + "/" + m.csv, csv.str());
    md << "\nImmobile / hexagonal fraction at Γ = " << number(low) << ":\n\n";
    header();
    for (double b : m.seconds) {
      md << "| " << number(b) << " |";
      for (double a : m.firsts) {
        const SweepResult* r = grid[b][a];
        auto [im, hx] = r ? stability_at(*r, low) : kNoPoint;
        md << " " << fixed(im, 2) << " / " << fixed(hx, 3) << " |";
      }
      md << "\n";
    }
    // The claims in numbers. Along the normal axis at fixed friction, along the friction axis at fixed normal
    // dissipation (frictional rows only), and the frictionless row against the others.
    Range along_first, along_second, drop, immobile_smooth, immobile_rough, immobile_first, immobile_second;
    for (double b : m.seconds) {
      if (b == m.frictionless) continue;
      Range r, im;
      for (double a : m.firsts) {
        if (const CriticalFit* f = fit_at(a, b)) r.add(f->gamma_c);
        if (const SweepResult* s = grid[b][a]) im.add(stability_at(*s, low).first);
      }
      if (!r.empty()) along_first.add(r.hi - r.lo);
      if (!im.empty()) immobile_first.add(im.hi - im.lo);
    }
    for (double a : m.firsts) {
      Range r, im;
      for (double b : m.seconds) {
        const SweepResult* s = grid[b][a];
        const double immobile = s ? stability_at(*s, low).first : NAN;
        (b == m.frictionless ? immobile_smooth : immobile_rough).add(immobile);
        if (b == m.frictionless) continue;
        im.add(immobile);
        if (const CriticalFit* f = fit_at(a, b)) r.add(f->gamma_c);
      }
      if (m.seconds.size() > 2) {  // at least two values with tangential dissipation
        if (!r.empty()) along_second.add(r.hi - r.lo);
        if (!im.empty()) immobile_second.add(im.hi - im.lo);
      }
      const CriticalFit* smooth = fit_at(a, m.frictionless);
      for (double b : m.seconds)
        if (b != m.frictionless && smooth)
          if (const CriticalFit* f = fit_at(a, b)) drop.add(f->gamma_c - smooth->gamma_c);
    }
    md << "\n**In numbers (" << m.title << ").** With tangential dissipation (" << m.second_symbol << " ≠ "
       << number(m.frictionless) << "), Γ_c moves by " << along_first.text(2) << " along " << m.first_symbol
       << " at fixed " << m.second_symbol << ", and by " << along_second.text(2) << " along "
       << m.second_symbol << " at fixed " << m.first_symbol << ". Without it (" << m.second_symbol << " = "
       << number(m.frictionless) << ") Γ_c is lower by " << drop.text(2)
       << " than with it. The immobile fraction at Γ = " << number(low) << " is " << immobile_smooth.text(2)
       << " without tangential dissipation and " << immobile_rough.text(2)
       << " with it; within the frictional "
       << "rows it spans " << immobile_first.text(2) << " along " << m.first_symbol << " and "
       << immobile_second.text(2) << " along " << m.second_symbol << ".\n\n";
    md << "**Verdict on \"Γ_c is primarily determined by the normal dissipation\" (" << m.title << "):** ";
    if (along_first.empty() || along_second.empty())
      md << "not decided (too few fits).";
    else if (along_first.lo > along_second.hi)
      md << "true wherever there is tangential dissipation"
         << (drop.empty() || drop.lo < along_first.lo
                 ? "."
                 : ", but switching it off moves Γ_c more than any step along " + m.first_symbol + ".");
    else if (along_first.hi < along_second.lo)
      md << "false: the tangential dissipation sets Γ_c, the normal one hardly moves it.";
    else
      md << "neither axis dominates everywhere on this grid.";
    md << "\n\n**Verdict on \"cluster stability is governed by the tangential dissipation\" (" << m.title
       << "):** ";
    if (immobile_smooth.empty() || immobile_rough.empty())
      md << "not decided (no point at Γ = " << number(low) << ").";
    else if (immobile_smooth.hi < 0.1 && immobile_rough.lo > immobile_smooth.hi)
      md << "true as a switch: without tangential dissipation no cluster is immobile; with it, "
         << immobile_rough.text(2) << " of the layer is"
         << (immobile_first.empty() || immobile_second.empty()
                 ? "."
                 : (immobile_first.hi > immobile_second.hi
                        ? ", and beyond the switch the normal dissipation "
                          "changes the amount more than the tangential one."
                        : ", and beyond the switch the tangential dissipation "
                          "keeps changing the amount most."));
    else
      md << "not borne out on this grid: frictionless layers hold immobile clusters too.";
    md << "\n\n";
    // The paper's 0.763: grid points within 0.01 of it or of the experiment's 0.77, and where Gamma_c
    // crosses them between neighbouring points of the normal axis.
    for (double b : m.seconds)
      for (size_t k = 0; k < m.firsts.size(); ++k) {
        const CriticalFit* f = fit_at(m.firsts[k], b);
        if (!f) continue;
        for (double target : {kPaperGammaC, kExperimentGammaC})
          if (std::abs(f->gamma_c - target) <= 0.01)
            candidates += "| " + m.title + " | " + m.first_symbol + " = " + number(m.firsts[k]) + ", " +
                          m.second_symbol + " = " + number(b) + " | grid point | " +
                          pm(f->gamma_c, f->gamma_c_err) + " | " + fixed(target, 3) + " |\n";
        if (k + 1 == m.firsts.size()) continue;
        const CriticalFit* g = fit_at(m.firsts[k + 1], b);
        if (!g) continue;
        for (double target : {kPaperGammaC, kExperimentGammaC})
          if ((f->gamma_c - target) * (g->gamma_c - target) < 0) {
            const double w = (target - f->gamma_c) / (g->gamma_c - f->gamma_c);
            const double at = m.firsts[k] + w * (m.firsts[k + 1] - m.firsts[k]);
            candidates += "| " + m.title + " | " + m.first_symbol + " ≈ " + fixed(at, 3) + ", " +
                          m.second_symbol + " = " + number(b) + " | interpolated | " +
                          pm(f->gamma_c, f->gamma_c_err) + " at " + number(m.firsts[k]) + ", " +
                          pm(g->gamma_c, g->gamma_c_err) + " at " + number(m.firsts[k + 1]) + " | " +
                          fixed(target, 3) + " |\n";
          }
      }
  }
  script += "reset\n" + gnuplot_assignment("soft", data + "/soft_map.csv") +
            gnuplot_assignment("ed", data + "/ed_map.csv") +
            gnuplot_assignment("png", figures + "/claims_maps.png") + figure_script("claims_maps.gp", {});
  md << "![the claims as maps](figures/claims_maps.png)\n\n"
     << "*Top: Γ_c over the normal and the tangential dissipation, soft spheres (γ_n, γ_s; left) and hard "
        "spheres (e, β; right), on one colour scale. Bottom: the immobile fraction at Γ = "
     << number(low)
     << " on the same grids, one colour scale. Read the top row for what sets Γ_c, the bottom for what makes "
        "clusters stable. Data: `plots/soft_map.csv`, `plots/ed_map.csv` in the work directory; script: "
        "`scripts/figures/claims_maps.gp`.*\n\n";
  return md.str();
}

}  // namespace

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
