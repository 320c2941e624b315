#include "apps/reproduce_maps.hpp"

#include <cmath>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/figure_templates.hpp"
#include "apps/report_text.hpp"
#include "core/atomic_file.hpp"
#include "core/scene.hpp"

namespace shaker {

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

namespace {

constexpr double kPaperGammaC = 0.763, kExperimentGammaC = 0.77;
// A layer holds clusters when its largest immobile cluster is at least 1% of it (20 of the paper's 2000
// spheres; the smallest cluster counted is 7).
constexpr double kHoldsClusters = 0.01;

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
  std::string text(int decimals) const {
    if (empty()) return "—";
    const std::string a = fixed_decimals(lo, decimals), b = fixed_decimals(hi, decimals);
    return a == b ? a : a + "–" + b;
  }
};

// What the maps read off one grid point at one Gamma (NaN where the schedule has none). The lifetime of
// immobility, W / (1 - persistence) for windows of W cycles, is infinite when every immobile sphere stayed.
struct Stability {
  double immobile = NAN, largest = NAN, lifetime_cycles = NAN, hexagonal = NAN;
};
Stability stability_at(const SweepResult* r, double gamma, double window_cycles) {
  if (r)
    for (const auto& p : r->points)
      if (std::abs(p.gamma - gamma) < 1e-9) {
        const double q = p.run.immobile_persistence.value;
        return {p.run.immobile.value, p.run.largest_cluster.value,
                q < 1 ? window_cycles / (1 - q) : (q == 1 ? INFINITY : NAN), p.run.hexagonal.value};
      }
  return {};
}

struct MapGrid {
  const MapAxes& axes;
  std::map<double, std::map<double, const SweepResult*>> at;  // at[second][first]; null for a failed sweep
  const SweepResult* sweep(double a, double b) const {
    auto row = at.find(b);
    if (row == at.end()) return nullptr;
    auto it = row->second.find(a);
    return it == row->second.end() ? nullptr : it->second;
  }
  const CriticalFit* fit(double a, double b) const {
    const SweepResult* r = sweep(a, b);
    return r && r->fit.ok ? &r->fit : nullptr;
  }
  const CollapsePoint* collapse(double a, double b) const {
    const SweepResult* r = sweep(a, b);
    return r && r->markers.collapse.ok ? &r->markers.collapse : nullptr;
  }
};

// A markdown table over the grid: the second axis down, the first across.
std::string grid_table(const MapGrid& g, const std::function<std::string(double, double)>& cell) {
  const MapAxes& m = g.axes;
  std::ostringstream md;
  md << "| " << m.second_symbol << " \\ " << m.first_symbol << " |";
  for (double a : m.firsts) md << " " << exact_number(a) << " |";
  md << "\n|---|";
  for (size_t k = 0; k < m.firsts.size(); ++k) md << "---|";
  md << "\n";
  for (double b : m.seconds) {
    md << "| " << exact_number(b) << " |";
    for (double a : m.firsts) md << " " << cell(a, b) << " |";
    md << "\n";
  }
  return md.str() + "\n";
}

void write_map_csv(const MapGrid& g, const std::string& path, double next, double low, double window) {
  const MapAxes& m = g.axes;
  std::ostringstream csv;
  // The columns claims_maps.gp reads by number: keep their order.
  csv << m.first << "," << m.second << ",Gamma_c,Gamma_c_err,immobile_at_" << exact_number(next)
      << ",hexagonal_at_" << exact_number(next) << ",immobile_at_" << exact_number(low) << ",hexagonal_at_"
      << exact_number(low) << ",largest_cluster_at_" << exact_number(low) << ",immobile_lifetime_cycles_at_"
      << exact_number(low) << ",collapse_Gamma,collapse_Gamma_err\n"
      << std::setprecision(8);
  for (double b : m.seconds)
    for (double a : m.firsts) {
      const CriticalFit* f = g.fit(a, b);
      const CollapsePoint* c = g.collapse(a, b);
      const Stability s1 = stability_at(g.sweep(a, b), next, window),
                      s2 = stability_at(g.sweep(a, b), low, window);
      csv << a << "," << b << "," << (f ? f->gamma_c : NAN) << "," << (f ? f->gamma_c_err : NAN) << ","
          << s1.immobile << "," << s1.hexagonal << "," << s2.immobile << "," << s2.hexagonal << ","
          << s2.largest << "," << s2.lifetime_cycles << "," << (c ? c->gamma : NAN) << ","
          << (c ? c->gamma_err : NAN) << "\n";
    }
  write_text_atomically(path, csv.str());
}

// The claims in numbers: along the normal axis at fixed tangential dissipation and along the tangential
// axis at fixed normal dissipation (frictional rows only), and the frictionless row against the others.
struct MapNumbers {
  Range linear_first, linear_second, linear_drop, collapse_first, collapse_second, collapse_drop;
  Range largest_smooth, largest_rough, largest_first, largest_second;
  int rough_points = 0, rough_holding = 0;
};

MapNumbers map_numbers(const MapGrid& g, double low, double window) {
  const MapAxes& m = g.axes;
  MapNumbers n;
  auto linear = [&](double a, double b) { return g.fit(a, b) ? g.fit(a, b)->gamma_c : NAN; };
  auto collapse = [&](double a, double b) { return g.collapse(a, b) ? g.collapse(a, b)->gamma : NAN; };
  auto largest = [&](double a, double b) { return stability_at(g.sweep(a, b), low, window).largest; };
  auto spread_into = [](Range& out, const Range& r) {
    if (!r.empty()) out.add(r.hi - r.lo);
  };
  for (double b : m.seconds) {
    if (b == m.frictionless) continue;
    Range l, c, s;
    for (double a : m.firsts) l.add(linear(a, b)), c.add(collapse(a, b)), s.add(largest(a, b));
    spread_into(n.linear_first, l), spread_into(n.collapse_first, c), spread_into(n.largest_first, s);
  }
  for (double a : m.firsts) {
    Range l, c, s;
    for (double b : m.seconds) {
      const double share = largest(a, b);
      (b == m.frictionless ? n.largest_smooth : n.largest_rough).add(share);
      if (b == m.frictionless) continue;
      n.rough_points += std::isfinite(share), n.rough_holding += share >= kHoldsClusters;
      l.add(linear(a, b)), c.add(collapse(a, b)), s.add(share);
      n.linear_drop.add(linear(a, b) - linear(a, m.frictionless));
      n.collapse_drop.add(collapse(a, b) - collapse(a, m.frictionless));
    }
    if (m.seconds.size() > 2)  // at least two values with tangential dissipation
      spread_into(n.linear_second, l), spread_into(n.collapse_second, c), spread_into(n.largest_second, s);
  }
  return n;
}

std::string gamma_c_verdict(const char* marker, const Range& first, const Range& second, const Range& drop,
                            const std::string& first_symbol) {
  std::string v = std::string("by the ") + marker + ", ";
  if (first.empty() || second.empty())
    return v + "not decided: this grid does not vary both axes with a marker at each point";
  if (first.lo > second.hi)
    return v + "true wherever there is tangential dissipation" +
           (drop.empty() || drop.lo < first.lo
                ? ""
                : ", but switching it off moves Γ_c more than any step along " + first_symbol);
  if (first.hi < second.lo)
    return v + "false: the tangential dissipation sets Γ_c, the normal one hardly moves it";
  return v + "neither axis dominates everywhere on this grid";
}

std::string stability_verdict(const MapNumbers& n, const MapAxes& m, double low) {
  const std::string held =
      "a largest cluster of at least " + fixed_decimals(100 * kHoldsClusters, 0) + "% of the layer";
  if (n.largest_smooth.empty() || n.largest_rough.empty())
    return "not decided (no point at Γ = " + exact_number(low) + ").";
  if (n.largest_smooth.hi >= kHoldsClusters)
    return "not borne out on this grid: frictionless layers hold clusters too (" + held + ").";
  if (n.rough_holding == 0)
    return "not testable with clusters on this grid: no layer, with tangential dissipation or without, "
           "holds " +
           held + " at Γ = " + exact_number(low) + " (largest clusters " + n.largest_rough.text(3) +
           " of the layer with it). The immobile fractions in the table are spheres that stay put alone.";
  const bool all = n.rough_holding == n.rough_points;
  std::string v = std::string(all ? "true as a switch" : "a switch at most") +
                  ": without tangential dissipation no layer holds " + held + "; with it, " +
                  std::to_string(n.rough_holding) + " of " + std::to_string(n.rough_points) + " points do" +
                  (all ? ""
                       : " (the others' largest clusters are smaller; with it the largest is " +
                             n.largest_rough.text(3) + " of the layer)");
  if (!n.largest_first.empty() && !n.largest_second.empty())
    v += n.largest_first.hi > n.largest_second.hi
             ? ", and beyond the switch the normal dissipation changes the largest cluster more than the "
               "tangential one (" +
                   m.first_symbol + ")"
             : ", and beyond the switch the tangential dissipation keeps changing the largest cluster most";
  return v + ".";
}

// Grid points within 0.01 of the paper's 0.763 or the experiment's 0.77, and where the linear Gamma_c crosses
// them between neighbouring points of the normal axis.
void add_candidates(const MapGrid& g, std::string& candidates) {
  const MapAxes& m = g.axes;
  for (double b : m.seconds)
    for (size_t k = 0; k < m.firsts.size(); ++k) {
      const CriticalFit* f = g.fit(m.firsts[k], b);
      if (!f) continue;
      for (double target : {kPaperGammaC, kExperimentGammaC})
        if (std::abs(f->gamma_c - target) <= 0.01)
          candidates += "| " + m.title + " | " + m.first_symbol + " = " + exact_number(m.firsts[k]) + ", " +
                        m.second_symbol + " = " + exact_number(b) + " | grid point | " +
                        plus_minus(f->gamma_c, f->gamma_c_err) + " | " + fixed_decimals(target, 3) + " |\n";
      if (k + 1 == m.firsts.size()) continue;
      const CriticalFit* h = g.fit(m.firsts[k + 1], b);
      if (!h) continue;
      for (double target : {kPaperGammaC, kExperimentGammaC})
        if ((f->gamma_c - target) * (h->gamma_c - target) < 0) {
          const double w = (target - f->gamma_c) / (h->gamma_c - f->gamma_c);
          const double at = m.firsts[k] + w * (m.firsts[k + 1] - m.firsts[k]);
          candidates += "| " + m.title + " | " + m.first_symbol + " ≈ " + fixed_decimals(at, 3) + ", " +
                        m.second_symbol + " = " + exact_number(b) + " | interpolated | " +
                        plus_minus(f->gamma_c, f->gamma_c_err) + " at " + exact_number(m.firsts[k]) + ", " +
                        plus_minus(h->gamma_c, h->gamma_c_err) + " at " + exact_number(m.firsts[k + 1]) +
                        " | " + fixed_decimals(target, 3) + " |\n";
        }
    }
}

std::string one_map(const MapGrid& g, double low, double window) {
  const MapAxes& m = g.axes;
  std::ostringstream md;
  md << "### " << m.title << ": " << m.first_symbol << " × " << m.second_symbol << "\n\nLinear Γ_c:\n\n"
     << grid_table(g,
                   [&](double a, double b) {
                     const CriticalFit* f = g.fit(a, b);
                     return f ? plus_minus(f->gamma_c, f->gamma_c_err) : std::string("—");
                   })
     << "Collapse point:\n\n"
     << grid_table(g,
                   [&](double a, double b) {
                     const CollapsePoint* c = g.collapse(a, b);
                     return c ? plus_minus(c->gamma, c->gamma_err) : std::string("—");
                   })
     << "At Γ = " << exact_number(low)
     << ": immobile fraction / largest cluster's share / lifetime of immobility "
     << "[cycles]:\n\n"
     << grid_table(g, [&](double a, double b) {
          const Stability s = stability_at(g.sweep(a, b), low, window);
          return fixed_decimals(s.immobile, 2) + " / " + fixed_decimals(s.largest, 3) + " / " +
                 (std::isinf(s.lifetime_cycles) ? std::string("∞") : fixed_decimals(s.lifetime_cycles, 0));
        });
  const MapNumbers n = map_numbers(g, low, window);
  auto missing_or = [](const Range& r) {
    return r.empty() ? std::string("— (no pair with the marker on both sides)") : r.text(2);
  };
  // Along one axis: both markers' spreads, or why the grid cannot say.
  auto along = [&](const Range& linear, const Range& collapse, const std::string& axis,
                   const std::string& other) {
    if (linear.empty() && collapse.empty())
      return "along " + axis + " at fixed " + other + " the grid has too few frictional points to say";
    return "along " + axis + " at fixed " + other + " the linear Γ_c moves by " + linear.text(2) +
           " and the collapse point by " + collapse.text(2);
  };
  md << "**In numbers (" << m.title << ").** With tangential dissipation (" << m.second_symbol << " ≠ "
     << exact_number(m.frictionless) << "), "
     << along(n.linear_first, n.collapse_first, m.first_symbol, m.second_symbol) << "; "
     << along(n.linear_second, n.collapse_second, m.second_symbol, m.first_symbol) << ". Switching it off ("
     << m.second_symbol << " = " << exact_number(m.frictionless) << ") changes the linear Γ_c by "
     << missing_or(n.linear_drop) << " and the collapse point by " << missing_or(n.collapse_drop)
     << ". The largest cluster at Γ = " << exact_number(low) << " is " << n.largest_smooth.text(3)
     << " of the layer without tangential dissipation and " << n.largest_rough.text(3) << " with it.\n\n"
     << "**Verdict on \"Γ_c is primarily determined by the normal dissipation\" (" << m.title << "):** "
     << gamma_c_verdict("linear fit", n.linear_first, n.linear_second, n.linear_drop, m.first_symbol) << "; "
     << gamma_c_verdict("collapse point", n.collapse_first, n.collapse_second, n.collapse_drop,
                        m.first_symbol)
     << ".\n\n**Verdict on \"cluster stability is governed by the tangential dissipation\" (" << m.title
     << "):** " << stability_verdict(n, m, low) << "\n\n";
  return md.str();
}

}  // namespace

std::string map_section(const ClaimsPlan& plan, const std::vector<SweepOutcome>& outcomes,
                        const std::string& data, const std::string& figures, std::string& script,
                        std::string& candidates) {
  std::ostringstream md;
  const double low = plan.map_gammas.back(), next = plan.map_gammas[plan.map_gammas.size() - 2];
  const double window = default_scene().immobile_window_cycles;
  md << "## The paper's two claims: Γ_c and cluster stability over the dissipation\n\n"
     << "The paper: \"Γ_c is primarily determined by γ_n, while the stability of the clusters is governed by "
        "γ_s\". Each grid point is a quasi-static sweep over "
     << plan.map_gammas.size() << " values of Γ (" << exact_number(plan.map_gammas.front()) << " to "
     << exact_number(low) << "), " << plan.map_equilibrate << " cycles to equilibrate and "
     << plan.map_average
     << " averaged, one seed; the errors are the markers' own (seed-to-seed scatter at the paper's point is "
        "in "
        "the robustness table). Γ_c is read by both markers. Cluster stability is measured directly from "
        "displacements (core/cluster_observer, docs/MODEL.md): a sphere is immobile over a "
     << exact_number(window)
     << "-cycle window when it stays within 0.25 R; a cluster is at least 7 immobile spheres in contact; "
        "the lifetime of immobility is the window over one minus the share of immobile spheres still "
        "immobile in the next window. The states are not relaxed at every point: "
     << plan.map_equilibrate
     << " cycles to equilibrate against P_0's relaxation time of up to 265 cycles on the hard layer near "
        "Γ = 0.6 (docs/FINDINGS.md). The event-driven map moves β_wall with β, as a physical sphere's "
        "would.\n\n";
  for (const MapAxes& m : map_axes(plan.quick)) {
    MapGrid g{m, {}};
    for (size_t k = 0; k < plan.sweeps.size(); ++k) {
      const ClaimSweep& c = plan.sweeps[k];
      if (c.kind == ClaimSweep::Kind::map && c.backend == m.backend)
        g.at[c.second][c.first] = outcomes[k].error.empty() ? &outcomes[k].result : nullptr;
    }
    write_map_csv(g, data + "/" + m.csv, next, low, window);
    md << one_map(g, low, window);
    add_candidates(g, candidates);
  }
  script += "reset\n" + gnuplot_assignment("soft", data + "/soft_map.csv") +
            gnuplot_assignment("ed", data + "/ed_map.csv") +
            gnuplot_assignment("png", figures + "/claims_maps.png") + "stability_column = 9\n" +
            "stability_label = 'largest cluster share at Γ = " + exact_number(low) + "'\n" +
            figure_script("claims_maps.gp", {});
  md << "![the claims as maps](figures/claims_maps.png)\n\n"
     << "*Top: the linear Γ_c over the normal and the tangential dissipation, soft spheres (γ_n, γ_s; left) "
        "and hard spheres (e, β; right), on one colour scale. Bottom: the largest cluster's share of the "
        "layer at Γ = "
     << exact_number(low)
     << " on the same grids, one colour scale. Read the top row for what sets Γ_c, the bottom for whether "
        "clusters form. Data: `plots/soft_map.csv`, `plots/ed_map.csv` in the work directory; script: "
        "`scripts/figures/claims_maps.gp`.*\n\n";
  return md.str();
}

}  // namespace shaker
