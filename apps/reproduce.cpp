// shaker reproduce: the paper's sweeps for both backends, the robustness table of Gamma_c, the paper's ramp
// and claims (reproduce_claims), the figures (gnuplot) and docs/RESULTS.md. Independent sweeps (backends,
// variants, seeds, ramps, map points) run in parallel.
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "apps/figure_templates.hpp"
#include "apps/parallel.hpp"
#include "apps/reproduce_claims.hpp"
#include "apps/sweep_jobs.hpp"
#include "apps/world.hpp"
#include "core/atomic_file.hpp"
#include "core/directory_lock.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/layer_observer.hpp"
#include "core/memory_budget.hpp"
#include "core/run.hpp"
#include "core/run_fields.hpp"
#include "core/spring_dashpot.hpp"
#include "core/xyz_io.hpp"

namespace po = boost::program_options;

namespace shaker {

namespace {

struct Variant {
  std::string key, title, backend;
  std::vector<std::string> overrides;
  double max_gamma = 100;  // schedule starts at the first point not above this
};

struct VariantSweep {
  const Variant* variant;
  long long seed;
  Scene scene;
  SweepOptions options;
  std::string dir;
  SweepResult result;
};

const SweepPoint* nearest(const SweepResult& r, double gamma) {
  const SweepPoint* best = nullptr;
  for (const auto& p : r.points)
    if (!best || std::abs(p.gamma - gamma) < std::abs(best->gamma - gamma)) best = &p;
  return best;
}

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}
std::string pm(double v, double e, int digits = 3) {
  return std::isfinite(v) ? fmt(v, digits) + " ± " + fmt(e, 2) : "— (no point below Gamma_c)";
}

// Data files for gnuplot from one main sweep.
void write_plot_data(const std::string& dir, const std::string& tag, const SweepResult& r) {
  std::ostringstream sweep;
  sweep << "# Gamma T_H T_H_err T_V T_V_err kurtosis kurtosis_err T_H/T_V P0 P0_err\n"
        << std::setprecision(8);
  for (const auto& p : r.points)
    sweep << p.gamma << " " << p.run.T_H.value * 1e4 << " " << p.run.T_H.error * 1e4 << " "
          << p.run.T_V.value * 1e4 << " " << p.run.T_V.error * 1e4 << " " << p.run.kurtosis.value << " "
          << p.run.kurtosis.error << " " << temperature_ratio(p.run) << " " << p.run.with_plate.value << " "
          << p.run.with_plate.error << "\n";
  write_text_atomically(dir + "/" + tag + "_sweep.dat", sweep.str());
  auto histogram = [&](const Histogram& h, const std::string& name) {
    std::ostringstream out;
    out << std::setprecision(8);
    for (size_t k = 0; k < h.centres.size(); ++k) out << h.centres[k] << " " << h.density[k] << "\n";
    write_text_atomically(dir + "/" + tag + "_" + name + ".dat", out.str());
  };
  if (auto* p = nearest(r, 6)) histogram(p->run.vx_histogram, "vx_G6");
  if (auto* p = nearest(r, 0.8)) histogram(p->run.vx_histogram, "vx_G0.8");
  if (auto* p = nearest(r, 0.6)) histogram(p->run.vz_histogram, "vz_G0.6");
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Figures 2-6 from the templates in scripts/figures, with the two main sweeps' fits filled in.
std::string gnuplot_script(const std::string& data, const std::string& figures, const CriticalFit& fs,
                           const CriticalFit& fe) {
  std::map<std::string, std::string> values = {{"data", data},
                                               {"figures", figures},
                                               {"soft_gamma_c", number(fs.gamma_c)},
                                               {"soft_gamma_hi", number(fs.gamma_hi)},
                                               {"soft_gamma_lo", number(fs.gamma_lo)},
                                               {"soft_slope_cm2_s2", number(fs.slope * 1e4)},
                                               {"soft_gamma_c_3", fmt(fs.gamma_c)},
                                               {"ed_gamma_c", number(fe.gamma_c)},
                                               {"ed_gamma_hi", number(fe.gamma_hi)},
                                               {"ed_gamma_lo", number(fe.gamma_lo)},
                                               {"ed_slope_cm2_s2", number(fe.slope * 1e4)},
                                               {"ed_gamma_c_3", fmt(fe.gamma_c)}};
  std::string script = figure_script("reproduce_header.gp", values);
  for (const char* name : {"fig2_temperatures.gp", "fig3_critical.gp", "fig4_vx_distribution.gp",
                           "fig5_vz_distribution.gp", "fig6_P0.gp"})
    script += figure_script(name, values);
  return script;
}

// Fig. 1: instantaneous and accumulated positions at Gamma = 1.0 and 0.6.
std::string positions_script(const std::string& data, const std::string& figures, const std::string& tag,
                             const Scene& scene) {
  return figure_script("fig1_positions.gp", {{"data", data},
                                             {"figures", figures},
                                             {"tag", tag},
                                             {"box", number(scene.box_side())},
                                             {"cycles", number(scene.average_cycles)},
                                             {"radius", number(scene.R)},
                                             {"slow_speed", number(LayerObserver(scene).slow_speed())}});
}

// Copies the Fig. 1 inputs of a sweep (final state and traced positions at 1.0 and 0.6) to flat names.
void collect_positions(const std::string& sweep_dir, const std::string& data, const std::string& tag) {
  namespace fs = std::filesystem;
  if (!fs::exists(sweep_dir)) return;
  for (const auto& entry : fs::directory_iterator(sweep_dir)) {
    std::string name = entry.path().filename().string();
    for (const char* gamma : {"1.000", "0.600"})
      if (name.size() > 6 && name.substr(name.size() - 5) == gamma && name.rfind("point_", 0) == 0) {
        fs::copy_file(entry.path() / "final.xyz", data + "/" + tag + "_point_" + gamma + ".xyz",
                      fs::copy_options::overwrite_existing);
        if (fs::exists(entry.path() / "positions.csv"))
          fs::copy_file(entry.path() / "positions.csv", data + "/" + tag + "_point_" + gamma + ".csv",
                        fs::copy_options::overwrite_existing);
      }
  }
}

// What each figure shows and what to read off it.
std::vector<std::pair<std::string, std::string>> figure_captions(const Scene& scene) {
  const std::string cycles = std::to_string(static_cast<long long>(scene.average_cycles));
  const std::string fig1 =
      ": the layer at Γ = 1.0 (top) and 0.6 (bottom). Left, the last state: every sphere a disc of radius R "
      "in the axes' units, coloured by its horizontal speed on a log scale, blue below the slow threshold "
      "(5% of √(2E₁)), orange above. Right, as in the paper's Fig. 1: every sphere's position once a cycle "
      "over the " +
      cycles +
      " averaged cycles. Read off: at 1.0 the gas fills the box and its traces smear; at 0.6, whether the "
      "slow spheres gather into islands, and whether their traces stay dots (a slow sphere is not "
      "necessarily an immobile one: summary.json's immobile_fraction and clusters count displacements).";
  return {
      {"fig1_positions_soft", "Fig. 1, soft spheres" + fig1},
      {"fig1_positions_ed", "Fig. 1, hard spheres (event-driven)" + fig1},
      {"fig2_temperatures",
       "Fig. 2: the horizontal and vertical temperatures T_H and T_V against Γ, both backends, log scale; "
       "dashed lines mark each backend's Γ_c. Read off: both fall steadily down to Γ_c, then T_H drops by "
       "orders of magnitude while T_V, carried by the gas bouncing with the plate, does not."},
      {"fig3_critical",
       "Fig. 3: T_H near Γ_c on a linear scale with the fit T_H = B(Γ − Γ_c); filled points are the ones "
       "fitted. Read off: the gas side is a straight line, and Γ_c is where it meets zero."},
      {"fig4_vx_distribution",
       "Fig. 4: the distribution of v_x / v_rms at Γ = 6 and 0.8 with a Gaussian, log scale; inset: the "
       "kurtosis κ against T_H/T_V. Read off: Gaussian (κ = 3) in the strongly driven gas, broad tails "
       "(κ near 6) near Γ_c."},
      {"fig5_vz_distribution",
       "Fig. 5: the distribution of v_z at Γ = 0.6, from states sampled at a dithered phase within each of "
       "the "
       "cycle's slots (fixed phases would alias a gas that bounces in step with the plate). "
       "Read off: a narrow peak from the spheres moving with the plate and a broad part from the gas "
       "bouncing in step with it."},
      {"fig6_P0",
       "Fig. 6: the fraction P_0 of spheres moving with the plate against Γ; dashed lines mark Γ_c. Read "
       "off: P_0 vanishes in the strongly driven gas and grows as Γ falls towards Γ_c."}};
}

// Sphere-cycles, for ordering the pool (the event-driven backend costs about a third of the soft one's per
// cycle in the gas).
double sweep_cost_estimate(const SweepJob& job) {
  const Scene& s = job.scene;
  double cycles = 0;
  if (job.options.mode != SweepMode::quasistatic)  // either ramp covers Gamma_min .. Gamma at Gamma/tau
    cycles = s.equilibrate_cycles + s.nu * s.tau * (1 - job.options.gamma_min / s.Gamma);
  else
    cycles = static_cast<double>(job.options.gammas.size()) * (s.equilibrate_cycles + s.average_cycles);
  return cycles * s.N * (job.backend == "ed" ? 0.3 : 1.0);
}

}  // namespace

int command_reproduce(const std::vector<std::string>& args) {
  po::options_description desc("shaker reproduce options");
  desc.add_options()("help,h", "show this help")(
      "quick",
      "short version: both backends, one seed, 13 points, 20 + 40 cycles; one fast ramp per backend and "
      "2 x 2 maps")("jobs,j", po::value<int>(),
                    "parallel sweeps per process (default: all cores, shared among the MPI ranks on a node)")(
      "out,o", po::value<std::string>(), "work directory (default: reproduce, or reproduce-quick)")(
      "docs", po::value<std::string>(),
      "where RESULTS.md and figures/ go (default: docs, or OUT/docs with --quick)")(
      "set", po::value<std::vector<std::string>>()->composing(), "override a scene key for every sweep");
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  if (vm.count("help")) {
    std::cout << "usage: shaker reproduce [--quick] [--jobs N] [--out DIR] [--docs DIR]\n" << desc << "\n";
    return 0;
  }
  const bool quick = vm.count("quick") > 0;
  const int jobs = jobs_from(vm);
  const std::string out = plottable_path(
      "--out", vm.count("out") ? vm["out"].as<std::string>() : (quick ? "reproduce-quick" : "reproduce"));
  const std::string docs = plottable_path(
      "--docs", vm.count("docs") ? vm["docs"].as<std::string>() : (quick ? out + "/docs" : "docs"));
  std::vector<std::string> common = overrides_of(vm);
  const std::vector<std::string> cycles =
      quick ? std::vector<std::string>{"equilibrate_cycles=20", "average_cycles=40"}
            : std::vector<std::string>{"equilibrate_cycles=50", "average_cycles=100"};
  common.insert(common.begin(), cycles.begin(), cycles.end());
  default_scene(common);  // bad --set values fail here, before any work

  std::vector<Variant> all_variants = {
      {"soft", "soft, paper gamma_n = 200", "soft", {}},
      {"ed", "event-driven, e = 0.95 smooth", "ed", {}},
      // From Gamma = 2.5: with the weaker damping the hotter gas at Gamma = 6 drives plate overlaps past 0.5
      // R (Y = 1e7 s^-2 is too soft for it), and the watchdog stops it.
      {"soft_e095",
       "soft, gamma_n for pair e = 0.95 (from Gamma = 2.5)",
       "soft",
       {"restitution_target=0.95"},
       2.5},
      {"ed_matched", "event-driven matched to the soft law (rough)", "ed", {"match=soft"}},
      {"ed_rough", "event-driven, e = 0.95, rough beta = 0.5", "ed", {"beta=0.5", "beta_wall=0.5"}},
      // N = 8000 from Gamma = 2: the question is the transition's size dependence, and it keeps the full run
      // within 30 minutes on two cores.
      {"soft_N8000", "soft, N = 8000 (from Gamma = 2)", "soft", {"N=8000"}, 2},
      {"ed_N8000", "event-driven, N = 8000 (from Gamma = 2)", "ed", {"N=8000"}, 2},
      {"ed_tc_contact",
       "event-driven, TC window the whole soft contact (tc_model = contact)",
       "ed",
       {"tc_model=contact"}},
  };
  // Remedy sensitivity: each event-driven collapse threshold at a tenth and at ten times its default.
  {
    for (const RemedyKey& t : remedy_keys("ed", default_scene()))
      for (double factor : {0.1, 10.0}) {
        std::ostringstream value, tag;
        value.precision(17);
        value << t.value * factor;
        tag << "x" << factor;
        all_variants.push_back(
            {std::string("ed_") + t.key + "_" + tag.str(),
             std::string("event-driven, ") + t.key + " " + tag.str() + " (" + value.str() + ")",
             "ed",
             {std::string(t.key) + "=" + value.str()}});
      }
  }
  std::vector<long long> seeds = quick ? std::vector<long long>{1} : std::vector<long long>{1, 2, 3};
  std::vector<VariantSweep> plan;
  for (const auto& v : all_variants) {
    if (quick && v.key != "soft" && v.key != "ed") continue;
    for (long long seed : seeds) {
      std::vector<std::string> o = common;
      o.insert(o.end(), v.overrides.begin(), v.overrides.end());
      o.push_back("seed=" + std::to_string(seed));
      VariantSweep job{&v, seed, default_scene(o), {}, out + "/" + v.key + "/seed_" + std::to_string(seed),
                       {}};
      for (double g : quick ? quick_sweep_gammas() : default_sweep_gammas())
        if (g <= v.max_gamma) job.options.gammas.push_back(g);
      if (seed == 1 && (v.key == "soft" || v.key == "ed")) job.options.trace_gammas = {1.0, 0.6};
      job.options.out_dir = job.dir;
      plan.push_back(std::move(job));
    }
  }
  const ClaimsPlan claims = plan_claims(overrides_of(vm), quick, out);
  std::vector<SweepJob> sweeps;
  for (const auto& job : plan)
    sweeps.push_back({job.variant->key + " seed " + std::to_string(job.seed), job.variant->backend, job.scene,
                      job.options, job.dir});
  for (const auto& c : claims.sweeps) sweeps.push_back(c.job);
  {
    // The pool runs up to `jobs` sweeps at once: bound it by that many of the largest.
    double largest = 0;
    for (const auto& job : sweeps) largest = std::max(largest, run_memory_estimate(job.backend, job.scene));
    const int at_once = std::min<int>(jobs, static_cast<int>(sweeps.size()));
    refuse_unless_memory_fits(at_once * largest,
                              "reproduce (" + std::to_string(at_once) + " sweeps at a time)");
  }
  // The dearest first, so the pool does not end waiting on one long sweep; order[k] is the pool's k-th job.
  std::vector<size_t> order(sweeps.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::vector<double> cost(sweeps.size());
  for (size_t k = 0; k < sweeps.size(); ++k) cost[k] = sweep_cost_estimate(sweeps[k]);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
  std::vector<SweepJob> pool;
  for (size_t k : order) pool.push_back(sweeps[k]);
  auto start = std::chrono::steady_clock::now();
  const DirectoryLock lock = world::rank() ? DirectoryLock() : DirectoryLock(out, "--out");  // ranks share it
  if (world::rank() == 0)
    std::cerr << "shaker reproduce: " << sweeps.size() << " sweeps on " << world::size() << " rank(s) x "
              << jobs << " thread(s)\n";
  auto pool_outcomes = run_sweep_jobs(pool, jobs, true);
  if (world::rank() != 0) return 0;
  std::vector<SweepOutcome> outcomes(sweeps.size());
  for (size_t k = 0; k < order.size(); ++k) outcomes[order[k]] = std::move(pool_outcomes[k]);
  double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (size_t k = 0; k < sweeps.size(); ++k) {
    if (k < plan.size()) plan[k].result = outcomes[k].result;
    if (!outcomes[k].error.empty())
      std::cerr << "shaker reproduce: failed: " << sweeps[k].label << ": " << outcomes[k].error << "\n";
  }
  if (stop_signal() != 0) {
    int finished = 0, queued = 0;
    for (const auto& o : outcomes) finished += o.error.empty(), queued += o.error == kNotStartedAfterSignal;
    std::cerr << "shaker reproduce: " << finished << " of " << outcomes.size() << " sweeps finished, "
              << queued << " not started; no report written\n";
    return sweep_exit_status("reproduce", static_cast<int>(outcomes.size()) - finished);
  }
  const std::vector<SweepOutcome> claim_outcomes(outcomes.begin() + static_cast<long>(plan.size()),
                                                 outcomes.end());

  auto find = [&](const std::string& key, long long seed) -> const VariantSweep* {
    for (const auto& j : plan)
      if (j.variant->key == key && j.seed == seed && !j.result.points.empty()) return &j;
    return nullptr;
  };
  const VariantSweep *soft = find("soft", 1), *ed = find("ed", 1);
  if (!soft || !ed) throw std::runtime_error("the main sweeps failed; see above");

  namespace fs = std::filesystem;
  const std::string data = out + "/plots", figures = docs + "/figures";
  fs::create_directories(data);
  fs::create_directories(figures);
  write_plot_data(data, "soft", soft->result);
  write_plot_data(data, "ed", ed->result);
  collect_positions(soft->dir, data, "soft");
  collect_positions(ed->dir, data, "ed");
  const std::string data_path = gnuplot_path(data), figures_path = gnuplot_path(figures);
  QuasiStatic quasi;
  {  // the main sweeps over seeds, which the ramps are held against
    auto over_seeds = [&](const std::string& key) {
      std::vector<CriticalFit> fits;
      for (long long seed : seeds)
        if (const VariantSweep* j = find(key, seed); j && j->result.fit.ok) fits.push_back(j->result.fit);
      return combine_fits(fits);
    };
    quasi.cycles_per_point = soft->scene.equilibrate_cycles + soft->scene.average_cycles;
    quasi.soft = over_seeds("soft"), quasi.ed = over_seeds("ed");
    quasi.soft_sweep_csv = soft->dir + "/sweep.csv", quasi.ed_sweep_csv = ed->dir + "/sweep.csv";
  }
  std::string claims_script;
  const std::string claims_md = claims_report(claims, claim_outcomes, quasi, data, figures, claims_script);
  write_text_atomically(data + "/figures.gp",
                        gnuplot_script(data_path, figures_path, soft->result.fit, ed->result.fit) +
                            positions_script(data_path, figures_path, "soft", soft->scene) +
                            positions_script(data_path, figures_path, "ed", ed->scene) + claims_script);
  bool plotted = run_gnuplot(data + "/figures.gp", data + "/gnuplot.log");
  if (!plotted)
    std::cerr << "shaker reproduce: gnuplot failed or is missing (scripts/setup installs it); see " << data
              << "/gnuplot.log\n";

  // The report.
  std::ostringstream md;
  Scene paper = default_scene(common);
  auto gas_ratio = [&](const SweepResult& r, double gamma_c) {
    // Mean over the points clearly below Gamma_c of the gas spheres' <vz^2>/2 over E_1.
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const auto& p : r.points)
      if (p.gamma < gamma_c - 0.05 && p.run.single_ball_energy > 0 && p.run.with_plate.value < 0.999) {
        double v = p.run.gas_vertical_energy.value / p.run.single_ball_energy;
        sum += v, sum2 += v * v, ++n;
      }
    double mean = n ? sum / n : NAN,
           sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : 0;
    return std::pair{mean, n > 1 ? sd / std::sqrt(n) : 0.0};
  };
  auto at = [&](const SweepResult& r, double gamma) { return nearest(r, gamma)->run; };
  md << "# Reproduction of Nie, Ben-Naim & Chen with both backends\n\n"
     << "Written by `shaker reproduce" << (quick ? " --quick" : "") << "` (" << std::fixed
     << std::setprecision(0) << total << " s on "
     << (world::size() > 1 ? std::to_string(world::size()) + " MPI ranks x " : std::string()) << jobs
     << " threads). Quasi-static sweeps over Gamma = " << (quick ? "13" : "25") << " points from 6 to "
     << (quick ? "0.6" : "0.5") << ", each from the previous state, " << paper.equilibrate_cycles
     << " cycles to equilibrate and " << paper.average_cycles << " averaged, N = " << paper.N
     << ", rho = " << exact_value(paper.rho) << ", the paper's parameters" << overrides_note(vm)
     << "; the event-driven backend with the paper's stated e = 0.95. Errors are block-averaging errors (one "
        "sweep) or, over seeds, the larger of the standard error and the fits' combined errors.\n\n";
  md << std::setprecision(6);
  md.unsetf(std::ios::fixed);
  const auto& fs_ = soft->result.fit;
  const auto& fe_ = ed->result.fit;
  auto [gs, gse] = gas_ratio(soft->result, fs_.gamma_c);
  auto [ge, gee] = gas_ratio(ed->result, fe_.gamma_c);
  RunSummary s6 = at(soft->result, 6), e6 = at(ed->result, 6), s08 = at(soft->result, 0.8),
             e08 = at(ed->result, 0.8);
  RunSummary s06 = at(soft->result, 0.6), e06 = at(ed->result, 0.6), s1 = at(soft->result, 1.0),
             e1 = at(ed->result, 1.0);
  auto ratio = temperature_ratio;
  auto ratio_err = [](const RunSummary& r) {
    double q = temperature_ratio(r);
    return q * std::hypot(r.T_H.error / r.T_H.value, r.T_V.error / r.T_V.value);
  };
  md << "| quantity | paper | soft-sphere | event-driven |\n|---|---|---|---|\n";
  md << "| Gamma_c (fit T_H = B (Gamma - Gamma_c)) | 0.763 (experiment 0.77) | "
     << pm(fs_.gamma_c, fs_.gamma_c_err) << " | " << pm(fe_.gamma_c, fe_.gamma_c_err) << " |\n";
  md << "| fit window (points) | — | " << fmt(fs_.gamma_lo) << "–" << fmt(fs_.gamma_hi) << " (" << fs_.points
     << ") | " << fmt(fe_.gamma_lo) << "–" << fmt(fe_.gamma_hi) << " (" << fe_.points << ") |\n";
  md << "| gas <vz^2>/2 below Gamma_c, over E_1 = 8.16 cm^2/s^2 | within 10% of 1 | " << pm(gs, gse) << " | "
     << pm(ge, gee) << " |\n";
  md << "| T_H/T_V at Gamma = 6 | about 0.5 | " << pm(ratio(s6), ratio_err(s6)) << " | "
     << pm(ratio(e6), ratio_err(e6)) << " |\n";
  md << "| kurtosis at Gamma = 6 | near 3 | " << pm(s6.kurtosis.value, s6.kurtosis.error) << " | "
     << pm(e6.kurtosis.value, e6.kurtosis.error) << " |\n";
  md << "| kurtosis at Gamma = 0.8 (near Gamma_c) | near 6 | " << pm(s08.kurtosis.value, s08.kurtosis.error)
     << " | " << pm(e08.kurtosis.value, e08.kurtosis.error) << " |\n";
  md << "| T_H at Gamma = 1.0 / at 0.6 | about 10^3 | " << fmt(s1.T_H.value / s06.T_H.value) << " | "
     << fmt(e1.T_H.value / e06.T_H.value) << " |\n";
  md << "| P_0 (moving with the plate) at Gamma = 0.6 | roughly constant below Gamma_c | "
     << pm(s06.with_plate.value, s06.with_plate.error) << " | "
     << pm(e06.with_plate.value, e06.with_plate.error) << " |\n";
  md << "| P_0 at Gamma = 6 | vanishes | " << pm(s6.with_plate.value, s6.with_plate.error) << " | "
     << pm(e6.with_plate.value, e6.with_plate.error) << " |\n";
  md << "| hexagonal fraction at Gamma = 0.6 | clusters | " << fmt(s06.hexagonal.value) << " | "
     << fmt(e06.hexagonal.value) << " |\n";
  md << "| immobile fraction at Gamma = 0.6 | clusters immobile | " << fmt(s06.immobile.value) << " | "
     << fmt(e06.immobile.value) << " |\n\n";
  Scene soft_law = default_scene();
  md << "The paper's contact law gives pair restitution " << fmt(restitution(soft_law, ContactGeometry::pair))
     << " and plate restitution " << fmt(restitution(soft_law, ContactGeometry::wall))
     << ", not its stated 0.95 (`shaker laws default`).\n\n";
  if (!quick) {
    md << "## Robustness of Gamma_c\n\nEach row: 3 seeds; their mean ± the larger of the standard error over "
          "seeds and "
          "the fits' combined errors, and each seed's "
          "fit.\n\n"
       << "| variant | Gamma_c | T_H at Gamma = 2 [cm^2/s^2] | per seed |\n|---|---|---|---|\n";
    for (const auto& v : all_variants) {
      std::vector<CriticalFit> fits;
      std::string per;
      for (long long seed : seeds)
        if (const VariantSweep* j = find(v.key, seed); j && j->result.fit.ok) {
          fits.push_back(j->result.fit);
          per += (per.empty() ? "" : ", ") + pm(j->result.fit.gamma_c, j->result.fit.gamma_c_err);
        }
      CombinedFit c = combine_fits(fits);
      // T_H at Gamma = 2 over the seeds: mean and standard error.
      std::vector<double> th2;
      for (long long seed : seeds)
        if (const VariantSweep* j = find(v.key, seed))
          if (const SweepPoint* p = nearest(j->result, 2.0); p && std::abs(p->gamma - 2.0) < 1e-9)
            th2.push_back(p->run.T_H.value * 1e4);
      std::string t2 = "—";
      if (!th2.empty()) {
        const Estimate m = mean_and_standard_error(th2);
        t2 = th2.size() > 1 ? pm(m.value, m.error) : fmt(m.value);
      }
      md << "| " << v.title << " | " << (c.fits == 0 ? "—" : pm(c.gamma_c, c.gamma_c_err)) << " | " << t2
         << " | " << per << " |\n";
    }
    md << "\n";
  }
  md << claims_md;
  md << "## Figures of the paper\n\nFrom the main sweeps (seed 1) of both backends; temperatures in cm²/s², "
        "the paper's unit, so that each figure reads against its own. Scripts: `scripts/figures/`; data: "
        "`plots/` in the work directory.\n\n";
  for (const auto& [file, caption] : figure_captions(paper))
    md << "![" << file << "](figures/" << file << ".png)\n\n*" << caption << "*\n\n";
  md << "Data: `" << out
     << "/` (per variant and seed: `sweep.csv`, `fit.json`, one run directory per point).\n";
  write_text_atomically(docs + "/RESULTS.md", md.str());
  std::cout << "Gamma_c soft " << pm(fs_.gamma_c, fs_.gamma_c_err) << ", event-driven "
            << pm(fe_.gamma_c, fe_.gamma_c_err) << "; wrote " << docs << "/RESULTS.md ("
            << std::setprecision(3) << total << " s)\n";
  return 0;
}

}  // namespace shaker
