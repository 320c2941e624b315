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
#include "apps/report_text.hpp"
#include "apps/reproduce_claims.hpp"
#include "apps/reproduce_figures.hpp"
#include "apps/reproduce_report.hpp"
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

// Sphere-cycles, for ordering the pool (the event-driven backend costs about a third of the soft one's per
// cycle in the gas).
// A finished reproduction leaves kCompleteMarker in its work directory; a second one is refused there, as
// `run` refuses a complete run directory.
constexpr const char* kCompleteMarker = "reproduce_complete.txt";
void refuse_complete_reproduction(const std::string& out) {
  if (std::filesystem::exists(out + "/" + kCompleteMarker))
    throw InputError("--out " + out + ": holds a complete reproduction already (" + kCompleteMarker +
                     "); choose another directory");
}
void mark_complete_reproduction(const std::string& out, const std::string& report, double seconds) {
  std::ostringstream text;
  text << "shaker reproduce: finished (" << std::fixed << std::setprecision(0) << seconds
       << " s); its report is " << report << "\n";
  write_text_atomically(out + "/" + kCompleteMarker, text.str());
  std::cout << text.str();
}

// "Written by `shaker reproduce` (T s on J threads)", and how much of it was read back from an earlier run.
std::string written_by(bool quick, double total, int jobs, const std::vector<SweepOutcome>& outcomes) {
  int reused = 0;
  double sweep_seconds = 0;  // each sweep's own wall time, on its one thread
  for (const SweepOutcome& o : outcomes) reused += o.reused, sweep_seconds += o.result.wall_seconds;
  std::ostringstream text;
  text << std::fixed << std::setprecision(0) << "Written by `shaker reproduce" << (quick ? " --quick" : "")
       << "` (" << total << " s on "
       << (world::size() > 1 ? std::to_string(world::size()) + " MPI ranks x " : std::string()) << jobs
       << " threads";
  if (reused > 0)
    text << "; " << reused << " of the " << outcomes.size()
         << " sweeps read back from an earlier run of the same command, whose sweeps took " << sweep_seconds
         << " s on one thread each";
  text << ")";
  return text.str();
}

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

double sweep_cost_estimate(const SweepJob& job) {
  const Scene& s = job.scene;
  double cycles = 0;
  if (job.options.mode != SweepMode::quasistatic)  // either ramp covers Gamma_min .. Gamma at Gamma/tau
    cycles = s.equilibrate_cycles + s.nu * s.tau * (1 - job.options.gamma_min / s.Gamma);
  else
    cycles = static_cast<double>(job.options.gammas.size()) * (s.equilibrate_cycles + s.average_cycles);
  return cycles * s.N * (job.backend == "ed" ? 0.3 : 1.0);
}

// The variant the robustness table holds v against: its own backend's main sweep, and the soft one for the
// hard law matched to the soft law; none for the two main sweeps.
std::string reference_of(const Variant& v) {
  if (v.key == "soft" || v.key == "ed") return "";
  return v.key == "ed_matched" ? "soft" : v.backend;
}

// The robustness table's variants, the paper's two main sweeps first.
std::vector<Variant> reproduce_variants() {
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
  return all_variants;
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
      "where RESULTS.md and figures/ go (default: OUT/docs; --docs docs regenerates the shipped ones)")(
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
      "--out", output_path("--out", vm.count("out") ? vm["out"].as<std::string>()
                                                    : (quick ? "reproduce-quick" : "reproduce")));
  const std::string docs = plottable_path(
      "--docs", output_path("--docs", vm.count("docs") ? vm["docs"].as<std::string>() : out + "/docs"));
  refuse_complete_reproduction(out);
  std::vector<std::string> common = overrides_of(vm);
  const std::vector<std::string> cycles =
      quick ? std::vector<std::string>{"equilibrate_cycles=20", "average_cycles=40"}
            : std::vector<std::string>{"equilibrate_cycles=50", "average_cycles=100"};
  common.insert(common.begin(), cycles.begin(), cycles.end());
  default_scene(common);  // bad --set values fail here, before any work

  const std::vector<Variant> all_variants = reproduce_variants();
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
      job.options.out_dir = job.dir, job.options.backend = v.backend;  // the checkpoint names it for resume
      plan.push_back(std::move(job));
    }
  }
  const ClaimsPlan claims = plan_claims(overrides_of(vm), quick, out);
  std::vector<SweepJob> sweeps;
  for (const auto& job : plan)
    sweeps.push_back({job.variant->key + " seed " + std::to_string(job.seed), job.variant->backend, job.scene,
                      job.options, job.dir});
  for (const auto& c : claims.sweeps) sweeps.push_back(c.job);
  for (auto& job : sweeps) job.continue_existing = true;  // run again, the command continues itself
  // The dearest first, so the pool does not end waiting on one long sweep; order[k] is the pool's k-th job.
  std::vector<size_t> order(sweeps.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::vector<double> cost(sweeps.size());
  for (size_t k = 0; k < sweeps.size(); ++k) cost[k] = sweep_cost_estimate(sweeps[k]);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
  std::vector<SweepJob> pool;
  for (size_t k : order) pool.push_back(sweeps[k]);
  auto start = std::chrono::steady_clock::now();
  DirectoryLock lock;  // rank 0's: the ranks share the directory
  world::agree([&] {   // what a rank's node or the directory decides: no rank starts unless all passed
    // The pool runs up to `jobs` sweeps at once: bound it by that many of the largest.
    double largest = 0;
    for (const auto& job : sweeps) largest = std::max(largest, run_memory_estimate(job.backend, job.scene));
    const int at_once = std::min<int>(jobs, static_cast<int>(sweeps.size()));
    refuse_unless_memory_fits(at_once * largest,
                              "reproduce (" + std::to_string(at_once) + " sweeps at a time)");
    if (world::rank() == 0) lock = DirectoryLock(out, "--out");
  });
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
  }
  const int failures = report_failures("reproduce", sweeps, outcomes);
  if (stop_signal() != 0) {
    report_interruption("reproduce", outcomes, out);
    std::cerr << "shaker reproduce: no report written\n";
    return sweep_exit_status(failures);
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
  auto seeds_of = [&](const std::string& key) {
    SeedSweeps v;
    for (long long seed : seeds)
      if (const VariantSweep* j = find(key, seed)) v.push_back(&j->result);
    return v;
  };
  BackendSweeps soft_sweeps{seeds_of("soft"), {}}, ed_sweeps{seeds_of("ed"), {}};
  for (size_t k = 0; k < claims.sweeps.size(); ++k) {
    const ClaimSweep& c = claims.sweeps[k];
    if (c.kind != ClaimSweep::Kind::ramp || !claim_outcomes[k].error.empty()) continue;
    (c.backend == "soft" ? soft_sweeps : ed_sweeps)
        .ramps.push_back(
            {"tau = " + fmt(c.tau) + " s, seed " + std::to_string(c.seed), &claim_outcomes[k].result});
  }
  const double soft_matched = kMatchedDistance * backend_transition(soft_sweeps.seeds).linear.mean,
               ed_matched = kMatchedDistance * backend_transition(ed_sweeps.seeds).linear.mean;
  write_plot_data(data, "soft", soft->result, soft_matched);
  write_plot_data(data, "ed", ed->result, ed_matched);
  collect_positions(soft->dir, data, "soft", soft->scene);
  collect_positions(ed->dir, data, "ed", ed->scene);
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
    quasi.soft_collapse = backend_transition(soft_sweeps.seeds).collapse;
    quasi.ed_collapse = backend_transition(ed_sweeps.seeds).collapse;
    quasi.soft_sweep_csv = soft->dir + "/sweep.csv", quasi.ed_sweep_csv = ed->dir + "/sweep.csv";
  }
  std::string claims_script;
  const std::string claims_md = claims_report(claims, claim_outcomes, quasi, data, figures, claims_script);
  const FigureInputs figure_inputs{data_path,
                                   figures_path,
                                   soft->result.fit,
                                   ed->result.fit,
                                   nearest_point(soft->result, soft_matched)->gamma,
                                   nearest_point(ed->result, ed_matched)->gamma};
  write_text_atomically(data + "/figures.gp",
                        paper_figures_script(figure_inputs) +
                            positions_script(data_path, figures_path, "soft", soft->scene) +
                            positions_script(data_path, figures_path, "ed", ed->scene) + claims_script);
  bool plotted = run_gnuplot(data + "/figures.gp", data + "/gnuplot.log");
  if (!plotted)
    std::cerr << "shaker reproduce: gnuplot failed or is missing (scripts/setup installs it); see " << data
              << "/gnuplot.log\n";

  // The report.
  std::ostringstream md;
  Scene paper = default_scene(common);
  md << "# Reproduction of Nie, Ben-Naim & Chen with both backends\n\n"
     << written_by(quick, total, jobs, outcomes)
     << ". Quasi-static sweeps over Gamma = " << (quick ? "13" : "25") << " points from 6 to "
     << (quick ? "0.6" : "0.5") << ", each from the previous state, " << paper.equilibrate_cycles
     << " cycles to equilibrate and " << paper.average_cycles << " averaged, " << seeds.size()
     << (seeds.size() > 1 ? " seeds" : " seed") << ", N = " << paper.N << ", rho = " << exact_value(paper.rho)
     << ", the paper's parameters" << overrides_note(vm)
     << "; the event-driven backend with the paper's stated e = 0.95.\n\n";
  if (quick) md << quick_expectations_section(soft_sweeps, ed_sweeps, overrides_of(vm).empty());
  md << transition_sections(soft_sweeps, ed_sweeps);
  Scene soft_law = default_scene();
  md << "The paper's contact law gives pair restitution " << fmt(restitution(soft_law, ContactGeometry::pair))
     << " and plate restitution " << fmt(restitution(soft_law, ContactGeometry::wall))
     << ", not its stated 0.95 (`shaker laws default`).\n\n";
  if (!quick) {
    std::vector<RobustnessRow> rows;
    for (const auto& v : all_variants) {
      RobustnessRow row{v.title, {}, seeds_of(v.key), {}};
      for (const auto& w : all_variants)
        if (w.key == reference_of(v)) row.reference_title = w.title, row.reference = seeds_of(w.key);
      rows.push_back(std::move(row));
    }
    md << robustness_section(rows) << matched_hard_section(soft_sweeps.seeds, seeds_of("ed_matched"));
  }
  md << claims_md;
  md << "## Figures of the paper\n\nFrom the main sweeps (seed 1) of both backends; temperatures in cm²/s², "
        "the paper's unit, so that each figure reads against its own. Scripts: `scripts/figures/`; data: "
        "`plots/` in the work directory.\n\n";
  for (const auto& [file, caption] :
       figure_captions(paper, figure_inputs.soft_matched_gamma, figure_inputs.ed_matched_gamma))
    md << "![" << file << "](figures/" << file << ".png)\n\n*" << caption << "*\n\n";
  md << "Data: `" << out
     << "/` (per variant and seed: `sweep.csv`, `fit.json`, one run directory per point).\n";
  write_text_atomically(docs + "/RESULTS.md", md.str());
  mark_complete_reproduction(out, docs + "/RESULTS.md", total);
  return 0;
}

}  // namespace shaker
