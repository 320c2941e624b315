#include "apps/reproduce_report.hpp"

#include <algorithm>
#include <functional>
#include <iomanip>
#include <sstream>

#include "apps/report_text.hpp"
#include "core/run_fields.hpp"

namespace shaker {

OverSeeds over_seeds(const std::vector<Estimate>& per_seed) {
  std::vector<double> values;
  double own = 0;
  for (const Estimate& e : per_seed)
    if (std::isfinite(e.value)) values.push_back(e.value), own += e.error * e.error;
  OverSeeds o;
  o.seeds = static_cast<int>(values.size());
  if (values.empty()) return o;
  const Estimate m = mean_and_standard_error(values);
  o.mean = m.value;
  o.error = std::max(values.size() > 1 ? m.error : 0.0, std::sqrt(own) / o.seeds);
  if (values.size() > 1) o.seed_sd = m.error * std::sqrt(static_cast<double>(values.size()));
  return o;
}

Estimate interpolate(const SweepResult& r, double gamma, Estimate (*field)(const RunSummary&)) {
  const SweepPoint *below = nullptr, *above = nullptr;
  for (const auto& p : r.points) {
    if (p.gamma <= gamma && (!below || p.gamma > below->gamma)) below = &p;
    if (p.gamma >= gamma && (!above || p.gamma < above->gamma)) above = &p;
  }
  if (!below || !above || !std::isfinite(gamma)) return {NAN, NAN};
  const Estimate a = field(below->run), b = field(above->run);
  if (above->gamma == below->gamma) return a;
  const double w = (gamma - below->gamma) / (above->gamma - below->gamma);
  return {a.value + w * (b.value - a.value), a.error + w * (b.error - a.error)};
}

namespace {

std::string digits(double v, int n = 3) {
  return significant(v, n);
}

Estimate marker(const SweepResult& r, int which) {
  const TransitionMarkers& m = r.markers;
  switch (which) {
    case 0:
      return r.fit.ok ? Estimate{r.fit.gamma_c, r.fit.gamma_c_err} : Estimate{NAN, NAN};
    case 1:
      return m.power_law.ok ? Estimate{m.power_law.gamma_c, m.power_law.gamma_c_err} : Estimate{NAN, NAN};
    case 2:
      return m.power_law.ok ? Estimate{m.power_law.exponent, m.power_law.exponent_err} : Estimate{NAN, NAN};
    case 3:
      return m.collapse.ok ? Estimate{m.collapse.gamma, m.collapse.gamma_err} : Estimate{NAN, NAN};
    default:
      return m.susceptibility_peak.ok ? Estimate{m.susceptibility_peak.gamma, m.susceptibility_peak.gamma_err}
                                      : Estimate{NAN, NAN};
  }
}

OverSeeds marker_over_seeds(const SeedSweeps& seeds, int which) {
  std::vector<Estimate> v;
  for (const SweepResult* r : seeds) v.push_back(marker(*r, which));
  return over_seeds(v);
}

std::string seeds_cell(const OverSeeds& o) {
  if (o.seeds == 0) return "—";
  std::string s = plus_minus(o.mean, o.error);
  s +=
      o.seeds > 1 ? " (" + std::to_string(o.seeds) + " seeds, sd " + digits(o.seed_sd, 2) + ")" : " (1 seed)";
  return s;
}

// The linear fit's window systematic over seeds: the mean half-width, and the family's whole range.
struct WindowOverSeeds {
  double systematic = NAN, low = NAN, high = NAN, chi2 = NAN;
  int windows = 0;
};
WindowOverSeeds window_over_seeds(const SeedSweeps& seeds) {
  WindowOverSeeds w;
  double sum = 0;
  int n = 0;
  for (const SweepResult* r : seeds) {
    const WindowSystematic& ws = r->markers.window;
    if (!ws.ok) continue;
    sum += ws.systematic, ++n;
    w.low = n == 1 ? ws.low : std::min(w.low, ws.low);
    w.high = n == 1 ? ws.high : std::max(w.high, ws.high);
    if (n == 1) w.chi2 = ws.central.reduced_chi2, w.windows = ws.fits;
  }
  if (n) w.systematic = sum / n;
  return w;
}

std::string window_cell(const WindowOverSeeds& w) {
  if (!std::isfinite(w.systematic)) return "—";
  return "± " + digits(w.systematic, 2) + " (" + std::to_string(w.windows) + " windows: " + digits(w.low) +
         "–" + digits(w.high) + ")";
}

}  // namespace

BackendTransition backend_transition(const SeedSweeps& seeds) {
  return {marker_over_seeds(seeds, 0), marker_over_seeds(seeds, 3)};
}

namespace {

std::string four_ways_section(const BackendSweeps& soft, const BackendSweeps& ed) {
  const WindowOverSeeds ws = window_over_seeds(soft.seeds), we = window_over_seeds(ed.seeds);
  std::ostringstream md;
  md << "## Γ_c, four ways\n\nEach marker over the main sweeps' seeds: mean ± the larger of the standard "
        "error "
        "over seeds and the seeds' own errors combined, with the standard deviation over seeds. The linear "
        "fit's window systematic is the half-range of Γ_c over a family of windows (upper bound Γ ≤ 1.05, "
        "1.1, 1.2, 1.3, 1.4 times a floor of 2, 5, 10, 20, 30% of the largest T_H), averaged over seeds; "
        "the range is the whole family's over every seed. The collapse point and the susceptibility peak "
        "need no window.\n\n"
     << "| marker | soft-sphere | event-driven |\n|---|---|---|\n"
     << "| linear fit T_H = B(Γ − Γ_c), default window (Γ ≤ 1.2, T_H ≥ 5% of its largest) | "
     << seeds_cell(marker_over_seeds(soft.seeds, 0)) << " | " << seeds_cell(marker_over_seeds(ed.seeds, 0))
     << " |\n| its window systematic | " << window_cell(ws) << " | " << window_cell(we)
     << " |\n| its χ²_red, seed 1 (near 1 where the linear law holds) | " << digits(ws.chi2, 2) << " | "
     << digits(we.chi2, 2) << " |\n| free exponent T_H = B(Γ − Γ_c)^b, same window: Γ_c | "
     << seeds_cell(marker_over_seeds(soft.seeds, 1)) << " | " << seeds_cell(marker_over_seeds(ed.seeds, 1))
     << " |\n| free exponent: b | " << seeds_cell(marker_over_seeds(soft.seeds, 2)) << " | "
     << seeds_cell(marker_over_seeds(ed.seeds, 2))
     << " |\n| collapse point: P_0 at half its low-Γ value (interpolated) | "
     << seeds_cell(marker_over_seeds(soft.seeds, 3)) << " | " << seeds_cell(marker_over_seeds(ed.seeds, 3))
     << " |\n| fluctuation peak: P_0's susceptibility N var(P_0) over cycles | "
     << seeds_cell(marker_over_seeds(soft.seeds, 4)) << " | " << seeds_cell(marker_over_seeds(ed.seeds, 4))
     << " |\n\n";
  return md.str();
}

// One row of the near-and-below table: what it measures from one sweep, given the backend's transition.
struct Quantity {
  std::string label, paper;
  std::function<Estimate(const SweepResult&, const BackendTransition&)> measure;
};

Estimate field_T_ratio(const RunSummary& r) {
  const double q = temperature_ratio(r);
  return {q, q * std::hypot(r.T_H.error / r.T_H.value, r.T_V.error / r.T_V.value)};
}

// The mean over the points clearly below Gamma_c of the gas spheres' <vz^2>/2 over E_1, with the standard
// error over those points.
Estimate gas_energy_below(const SweepResult& r, double gamma_c) {
  std::vector<double> v;
  for (const auto& p : r.points)
    if (p.gamma < gamma_c - 0.05 && p.run.single_ball_energy > 0 && p.run.with_plate.value < 0.999)
      v.push_back(p.run.gas_vertical_energy.value / p.run.single_ball_energy);
  if (v.empty()) return {NAN, NAN};
  return mean_and_standard_error(v);
}

std::vector<Quantity> quantities() {
  using T = const BackendTransition&;
  using R = const SweepResult&;
  auto at = [](double g, Estimate (*f)(const RunSummary&)) {
    return [g, f](R r, T) { return interpolate(r, g, f); };
  };
  auto matched = [](bool collapse, Estimate (*f)(const RunSummary&)) {
    return [collapse, f](R r, T t) {
      return interpolate(r, kMatchedDistance * (collapse ? t.collapse.mean : t.linear.mean), f);
    };
  };
  return {
      {"T_H/T_V at Γ = 6", "about 0.5", at(6, field_T_ratio)},
      {"κ at Γ = 6", "near 3", at(6, [](const RunSummary& r) { return r.kurtosis; })},
      {"κ at Γ = 0.8", "near 6 (0.8 = 1.05 × its 0.763)",
       at(0.8, [](const RunSummary& r) { return r.kurtosis; })},
      {"κ at 1.05 × the linear Γ_c", "near 6",
       matched(false, [](const RunSummary& r) { return r.kurtosis; })},
      {"κ at 1.05 × the collapse point", "near 6",
       matched(true, [](const RunSummary& r) { return r.kurtosis; })},
      {"T_H/T_V at 1.05 × the linear Γ_c", "—", matched(false, field_T_ratio)},
      {"T_H at Γ = 1.0 over T_H at 0.6", "about 10³",
       [](R r, T) {
         const Estimate a = interpolate(r, 1.0, [](const RunSummary&r) { return r.T_H; }),
                        b = interpolate(r, 0.6, [](const RunSummary&r) { return r.T_H; });
         const double q = a.value / b.value;
         return Estimate{q, q * std::hypot(a.error / a.value, b.error / b.value)};
       }},
      {"P_0 (moving with the plate) at Γ = 0.6", "roughly constant below Γ_c",
       at(0.6, [](const RunSummary& r) { return r.with_plate; })},
      {"P_0 at Γ = 6", "vanishes", at(6, [](const RunSummary& r) { return r.with_plate; })},
      {"gas ⟨v_z²⟩/2 below Γ_c − 0.05, over E_1 = 8.16 cm²/s²", "within 10% of 1",
       [](R r, T t) { return gas_energy_below(r, t.linear.mean); }},
      {"immobile fraction at Γ = 0.6 (≤ 0.25 R in 20 cycles)", "clusters immobile",
       at(0.6, [](const RunSummary& r) { return r.immobile; })},
      {"share in clusters of ≥ 7 immobile spheres at Γ = 0.6", "clusters",
       at(0.6, [](const RunSummary& r) { return r.in_clusters; })},
      {"largest cluster's share of the layer at Γ = 0.6", "clusters",
       at(0.6, [](const RunSummary& r) { return r.largest_cluster; })},
      {"immobile over one 20-cycle window, still immobile over the next, at Γ = 0.6", "stable clusters",
       at(0.6, [](const RunSummary& r) { return r.immobile_persistence; })},
      {"\\|ψ₆\\| of cluster members at Γ = 0.6", "hexagonal",
       at(0.6, [](const RunSummary& r) { return r.cluster_psi6; })},
      {"\\|ψ₆\\| of the other spheres at Γ = 0.6", "—",
       at(0.6, [](const RunSummary& r) { return r.outside_psi6; })},
      {"local area fraction of cluster members at Γ = 0.6 (against the layer's ρ)", "close-packed",
       at(0.6, [](const RunSummary& r) { return r.cluster_area_fraction; })},
      {"hexagonal fraction (\\|ψ₆\\| > 0.7) at Γ = 0.6", "hexagonal clusters",
       at(0.6, [](const RunSummary& r) { return r.hexagonal; })},
  };
}

// The ramps' range of a quantity, flagged when its half-range exceeds the quasi-static number's error.
std::string ramps_cell(const Quantity& q, const BackendSweeps& b, const BackendTransition& t,
                       const OverSeeds& quasi) {
  double lo = NAN, hi = NAN;
  int n = 0;
  for (const ProtocolSweep& p : b.ramps) {
    const Estimate e = q.measure(*p.result, t);
    if (!std::isfinite(e.value)) continue;
    lo = n ? std::min(lo, e.value) : e.value, hi = n ? std::max(hi, e.value) : e.value, ++n;
  }
  if (n == 0) return "—";
  std::string cell = (digits(lo) == digits(hi) ? digits(lo) : digits(lo) + "–" + digits(hi)) + " (" +
                     std::to_string(n) + (n == 1 ? " ramp)" : " ramps)");
  if (std::isfinite(quasi.mean)) {
    const double spread = (std::max(hi, quasi.mean) - std::min(lo, quasi.mean)) / 2;
    if (spread > quasi.error) cell += " **protocol spread " + digits(spread, 2) + " > error**";
  }
  return cell;
}

std::string near_and_below_section(const BackendSweeps& soft, const BackendSweeps& ed) {
  const BackendTransition ts = backend_transition(soft.seeds), te = backend_transition(ed.seeds);
  std::ostringstream md;
  md << "## Near and below Γ_c: seeds and protocols\n\nEach quasi-static cell: the mean over the main "
        "sweeps' seeds ± the larger of the standard error over seeds and the block errors combined, with "
        "the standard deviation over seeds; values between sweep points are interpolated linearly in Γ. "
        "Each ramp cell: the range over the paper's ramps (next section; τ and seeds), at the same Γ; it is "
        "flagged when half the spread of ramps and quasi-static together exceeds the quasi-static error, "
        "so that the number depends on the protocol more than its error says. Matched points: 1.05 × "
        "the soft linear Γ_c is Γ = "
     << digits(kMatchedDistance * ts.linear.mean) << ", × its collapse point "
     << digits(kMatchedDistance * ts.collapse.mean) << "; hard " << digits(kMatchedDistance * te.linear.mean)
     << " and " << digits(kMatchedDistance * te.collapse.mean)
     << ".\n\n| quantity | paper | soft, quasi-static | soft, ramps | hard, quasi-static | hard, ramps "
        "|\n|---|---|---|---|---|---|\n";
  for (const Quantity& q : quantities()) {
    md << "| " << q.label << " | " << q.paper;
    for (auto [b, t] : {std::pair{&soft, &ts}, std::pair{&ed, &te}}) {
      std::vector<Estimate> per;
      for (const SweepResult* r : b->seeds) per.push_back(q.measure(*r, *t));
      const OverSeeds o = over_seeds(per);
      md << " | " << seeds_cell(o) << " | " << ramps_cell(q, *b, *t, o);
    }
    md << " |\n";
  }
  md << "\n";
  return md.str();
}

}  // namespace

std::string transition_sections(const BackendSweeps& soft, const BackendSweeps& ed) {
  return four_ways_section(soft, ed) + near_and_below_section(soft, ed);
}

namespace {

// a − b over the combined error, both statistical errors and both window systematics in quadrature
// (conservative: a window shifts two sweeps alike).
std::string difference_cell(const OverSeeds& a, const OverSeeds& b, double syst_a, double syst_b) {
  if (!std::isfinite(a.mean) || !std::isfinite(b.mean)) return "—";
  const double sa = std::isfinite(syst_a) ? syst_a : 0, sb = std::isfinite(syst_b) ? syst_b : 0;
  const double sigma = std::sqrt(a.error * a.error + b.error * b.error + sa * sa + sb * sb);
  const double n = std::abs(a.mean - b.mean) / sigma;
  return plus_minus(a.mean - b.mean, sigma) + " (" +
         (n >= 10    ? fixed_decimals(n, 0)
          : n < 0.01 ? std::string("0.00")
                     : digits(n, 2)) +
         "σ)";
}

}  // namespace

std::string robustness_section(const std::vector<RobustnessRow>& rows) {
  std::ostringstream md;
  md << "## Robustness of Γ_c\n\nEach row over its seeds (mean ± the larger of the standard error over "
        "seeds and the fits' combined errors). Two markers: the linear fit in the default window, with its "
        "window systematic, and the collapse point, which needs no window. Each difference is from the row "
        "named, over the combined error: both statistical errors and, for the linear fit, both window "
        "systematics in quadrature.\n\n"
     << "| variant | linear Γ_c | window systematic | collapse point | against | linear: difference | "
        "collapse: difference | T_H at Γ = 2 [cm²/s²] |\n|---|---|---|---|---|---|---|---|\n";
  for (const RobustnessRow& row : rows) {
    const OverSeeds lin = marker_over_seeds(row.seeds, 0), col = marker_over_seeds(row.seeds, 3);
    const double syst = window_over_seeds(row.seeds).systematic;
    md << "| " << row.title << " | " << seeds_cell(lin) << " | "
       << (std::isfinite(syst) ? digits(syst, 2) : "—") << " | " << seeds_cell(col) << " | ";
    if (row.reference.empty()) {
      md << "— | — | — | ";
    } else {
      const OverSeeds rl = marker_over_seeds(row.reference, 0), rc = marker_over_seeds(row.reference, 3);
      md << row.reference_title << " | "
         << difference_cell(lin, rl, syst, window_over_seeds(row.reference).systematic) << " | "
         << difference_cell(col, rc, NAN, NAN) << " | ";
    }
    std::vector<double> th2;  // cm^2/s^2, the points at Gamma = 2 exactly
    for (const SweepResult* r : row.seeds)
      if (const SweepPoint* p = nearest_point(*r, 2.0); p && std::abs(p->gamma - 2.0) < 1e-9)
        th2.push_back(p->run.T_H.value * 1e4);
    const Estimate t2 = th2.empty() ? Estimate{NAN, NAN} : mean_and_standard_error(th2);
    md << plus_minus(t2.value, t2.error) << " |\n";
  }
  md << "\n";
  return md.str();
}

std::string matched_hard_section(const SeedSweeps& soft, const SeedSweeps& matched) {
  if (matched.empty()) return "";
  const BackendTransition ts = backend_transition(soft), tm = backend_transition(matched);
  std::ostringstream md;
  md << "## Soft spheres against hard spheres with their restitutions\n\nThe same quantities for the soft "
        "law "
        "and for hard spheres given its restitutions and tangential restitutions (`match = soft`, the "
        "robustness table's row), each quasi-static over its seeds; the matched points are 1.05 × each one's "
        "own linear Γ_c and collapse point (hard: "
     << digits(kMatchedDistance * tm.linear.mean) << " and " << digits(kMatchedDistance * tm.collapse.mean)
     << "). The difference is over the combined error; a difference here is hard spheres as such, not their "
        "restitution.\n\n| quantity | soft | hard, matched restitutions | difference |\n|---|---|---|---|\n";
  for (const Quantity& q : quantities()) {
    std::vector<Estimate> a, b;
    for (const SweepResult* r : soft) a.push_back(q.measure(*r, ts));
    for (const SweepResult* r : matched) b.push_back(q.measure(*r, tm));
    const OverSeeds oa = over_seeds(a), ob = over_seeds(b);
    md << "| " << q.label << " | " << seeds_cell(oa) << " | " << seeds_cell(ob) << " | "
       << difference_cell(oa, ob, NAN, NAN) << " |\n";
  }
  md << "\n";
  return md.str();
}

namespace {

// --quick's markers on the paper's layer (N = 2000, 13 points, 20 + 40 cycles) over seeds 1-5, measured with
// `shaker sweep default --quick --backend B --seeds 1,2,3,4,5 --set equilibrate_cycles=20 --set
// average_cycles=40` (revision 2026-12-22; re-measure when a change moves them).
struct QuickExpectation {
  const char* backend;
  int marker;  // as marker(): 0 linear, 3 collapse point
  double mean, seed_sd;
};
constexpr QuickExpectation kQuickExpectations[] = {{"soft", 0, 0.8779, 0.0019},
                                                   {"soft", 3, 0.9360, 0.0017},
                                                   {"ed", 0, 0.5148, 0.0025},
                                                   {"ed", 3, 0.6871, 0.0037}};

}  // namespace

std::string quick_expectations_section(const BackendSweeps& soft, const BackendSweeps& ed, bool paper_layer) {
  std::ostringstream md;
  md << "## What --quick should give\n\nAt --quick's lengths on the paper's layer, seeds 1–5 of the same "
        "sweeps give the values below (mean and standard deviation over seeds). The 13-point schedule puts "
        "three points in the default window (Γ = 0.9–1.1) where the full run's puts four (0.95–1.2), and "
        "T_H steepens towards Γ_c, so its linear Γ_c sits about 0.03 below the full run's (within the "
        "window systematic); the collapse point needs no window but moves with the cycles per point (the "
        "layer has less time to settle).\n\n";
  if (!paper_layer) {
    md << "This run changed the scene (--set), so it is not compared with them.\n\n";
  }
  md << "| backend | marker | expected (5 seeds) | this run, seed 1 | within 3 sd and its error |\n"
        "|---|---|---|---|---|\n";
  for (const QuickExpectation& q : kQuickExpectations) {
    const BackendSweeps& b = std::string(q.backend) == "soft" ? soft : ed;
    const Estimate got = b.seeds.empty() ? Estimate{NAN, NAN} : marker(*b.seeds.front(), q.marker);
    const double allowed = 3 * std::hypot(q.seed_sd, got.error);
    std::string verdict = "—";
    if (paper_layer && std::isfinite(got.value))
      verdict =
          std::abs(got.value - q.mean) <= allowed ? "yes" : "**no: this run differs from the reference**";
    md << "| " << (std::string(q.backend) == "soft" ? "soft" : "event-driven") << " | "
       << (q.marker == 0 ? "linear Γ_c" : "collapse point") << " | " << digits(q.mean, 4) << " (sd "
       << digits(q.seed_sd, 2) << ") | " << plus_minus(got.value, got.error) << " | " << verdict << " |\n";
  }
  md << "\n";
  return md.str();
}

}  // namespace shaker
