// shaker phase-diagram: the paper's closing proposal. A Gamma sweep at every point of a grid over one or two
// scene keys (rho and nu by default; --vary, apps/phase_grid) and every seed; Gamma_c at each point from the
// seeds' fits; a table, JSON and a gnuplot map.
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "apps/figure_templates.hpp"
#include "apps/phase_grid.hpp"
#include "apps/sweep_jobs.hpp"
#include "apps/world.hpp"
#include "core/atomic_file.hpp"
#include "core/directory_lock.hpp"
#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "core/number_format.hpp"

namespace po = boost::program_options;

namespace shaker {

namespace {

// Small enough for two cores: 22 min 44 s with the soft backend (docs/PHASE_DIAGRAM.md).
const char* default_rho = "0.2,0.35,0.5,0.65";
const char* default_nu = "30,50,70,100";
// Random sequential addition jams near rho = 0.547; denser grid points start from a lattice, which the
// Gamma = 6 gas at the top of every schedule melts long before the averaging starts.
constexpr double rsa_limit = 0.5;
// From Gamma = 1.4, not 6: with Y = 1e7 s^-2 the hot sparse gas at low frequency drives plate overlaps
// past the 0.5 R watchdog (Gamma = 6 fails at 30-50 Hz; Gamma = 2 at rho = 0.2, 30 Hz, for one seed in
// two). Gamma = 1.4 is a gas at every grid point, well above Gamma_c. Down to 0.4: sparse layers lose
// their gas below 0.5.
const char* default_gammas =
    "1.4,1.2,1.1,1,0.95,0.9,0.86,0.83,0.8,0.78,0.76,0.74,0.72,0.7,0.65,0.6,0.55,0.5,0.45,0.4";

std::string tag(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

struct GridPoint {
  std::vector<double> values;  // one per axis
  std::vector<size_t> jobs;    // indices into the plan, one per seed
  double gamma_c = NAN, gamma_c_err = NAN;
  int fits = 0, failed = 0;
};

void combine(GridPoint& g, const std::vector<SweepOutcome>& outcomes) {
  std::vector<CriticalFit> fits;
  for (size_t k : g.jobs) {
    if (!outcomes[k].error.empty())
      ++g.failed;
    else
      fits.push_back(outcomes[k].result.fit);
  }
  CombinedFit c = combine_fits(fits);
  g.gamma_c = c.gamma_c, g.gamma_c_err = c.gamma_c_err, g.fits = c.fits;
}

// The map: Gamma_c over the two keys, and Gamma_c against the first with a curve for each value of the
// second; with one key, that curve alone.
std::string gnuplot_map(const std::string& data, const std::string& png, const std::string& backend,
                        const std::vector<GridAxis>& axes) {
  std::map<std::string, std::string> fill = {{"data", gnuplot_path(data)},
                                             {"png", gnuplot_path(png)},
                                             {"backend", backend},
                                             {"x_key", axis_symbol(axes[0].key)},
                                             {"x_title", axis_title(axes[0].key)}};
  if (axes.size() == 1) return figure_script("phase_curve.gp", fill);
  std::vector<double> ascending = axes[1].values;  // distinct: repeated values are refused
  std::sort(ascending.begin(), ascending.end());
  std::ostringstream list;
  for (double v : ascending) list << (list.tellp() > 0 ? " " : "") << v;
  fill["y_key"] = axis_symbol(axes[1].key);
  fill["y_title"] = axis_title(axes[1].key);
  fill["y_values"] = list.str();
  fill["curve_title"] = axes[1].key == "nu" ? "ν = %s Hz" : axis_symbol(axes[1].key) + " = %s";
  return figure_script("phase_diagram.gp", fill);
}

// The table's column heading of a key.
std::string heading(const std::string& key) {
  return key == "nu" ? "nu Hz" : key;
}

// The map (or curve) of Gamma_c over the grid, by gnuplot from its template; false when none was drawn.
bool draw_phase_diagram(const std::string& out, const std::vector<GridPoint>& grid,
                        const std::string& backend, const std::vector<GridAxis>& axes) {
  const std::string gp = out + "/phase_diagram.gp";
  write_atomically(gp, [&](std::ostream& f) {
    f << gnuplot_map(out + "/phase_diagram.csv", out + "/phase_diagram.png", backend, axes);
  });
  // No finite Gamma_c leaves nothing to draw: said as that, not as a gnuplot failure with an empty figure.
  if (std::none_of(grid.begin(), grid.end(), [](const GridPoint& g) { return std::isfinite(g.gamma_c); })) {
    std::filesystem::remove(out + "/phase_diagram.png");
    std::cerr
        << "shaker phase-diagram: no grid point has a Gamma_c, so no figure (phase_diagram.gp is kept)\n";
    return false;
  }
  if (!run_gnuplot(gp, out + "/gnuplot.log")) {
    std::cerr << "shaker phase-diagram: gnuplot failed or is missing (scripts/setup installs it); see " << out
              << "/gnuplot.log\n";
    return false;
  }
  return true;
}

}  // namespace

namespace {
// One warning, for the grid point whose drive is forecast the hardest on the law.
void warn_about_fastest_point(const std::string& backend, const std::vector<SweepJob>& plan,
                              const SweepOptions& options) {
  const auto forecast = [&](const SweepJob& j) {
    return drive_forecast(backend, j.scene, sweep_gamma_max(j.scene, options));
  };
  const auto fastest = std::max_element(plan.begin(), plan.end(), [&](const SweepJob& a, const SweepJob& b) {
    return forecast(a) < forecast(b);
  });
  warn_if_plate_too_fast(backend, fastest->scene, sweep_gamma_max(fastest->scene, options));
}
}  // namespace

namespace {
void refuse_unless_grid_fits(const std::string& backend, const Scene& scene, int at_once) {
  refuse_unless_memory_fits(at_once * run_memory_estimate(backend, scene),
                            "phase diagram (" + std::to_string(at_once) +
                                " sweeps at a time, N = " + std::to_string(scene.N) + ")");
}
}  // namespace

int command_phase_diagram(const std::vector<std::string>& args) {
  po::options_description desc("shaker phase-diagram options");
  add_scene_options(desc);
  desc.add_options()("vary", po::value<std::vector<std::string>>()->composing(),
                     "KEY=LIST: a scene key and its comma-separated values, once or twice (e.g. --vary "
                     "gamma_n=100,200 --vary gamma_s=0,100); replaces --rho and --nu")(
      "rho", po::value<std::string>()->default_value(default_rho),
      "comma-separated filling fractions N pi R^2 / L^2 (N stays the scene's; above 0.5 the layer starts "
      "from a lattice unless the scene sets layout)")(
      "nu", po::value<std::string>()->default_value(default_nu), "comma-separated plate frequencies, Hz")(
      "seeds", po::value<std::string>()->default_value("1,2"), "comma-separated seeds at every grid point");
  add_sweep_options(desc, default_gammas);
  desc.add_options()("out,o", po::value<std::string>()->default_value("phase-diagram"),
                     "directory: phase_diagram.csv/.json/.png, sweeps.csv, rho_R_nu_F/seed_K/")(
      "part", po::value<std::string>(),
      "K/P: run only the sweeps k with k mod P = K (K from 0), for a job array; then --collect")(
      "collect",
      "run nothing: read the finished sweeps' fit.json files under --out, write the table and map");
  auto parsed =
      parse(args, desc,
            "usage: shaker phase-diagram SCENE [--rho LIST] [--nu LIST | --vary KEY=LIST [--vary KEY=LIST]] "
            "[--backend soft|ed] [--seeds LIST] [--out DIR]\n\n"
            "A Gamma sweep at every grid point and seed; Gamma_c at each point is the mean of the "
            "seeds' fits, with\nthe larger of the standard error over seeds and the fits' combined "
            "errors. Under mpirun the sweeps\nare spread over the ranks; with --part K/P and "
            "--collect, over a job array.\n");
  if (parsed.help) return 0;
  const po::variables_map& vm = parsed.vm;
  const std::string scene_path = vm["scene"].as<std::string>(),
                    out = plottable_path("--out", output_path("--out", vm["out"].as<std::string>()));
  const std::string backend = vm["backend"].as<std::string>();
  backend_factory(backend);
  std::vector<std::string> common = overrides_of(vm);
  SweepOptions options = sweep_options_from(vm);
  if (!vm.count("gammas") && !vm.count("quick")) options.gammas = number_list(default_gammas, "--gammas");
  const std::vector<std::string> vary =
      vm.count("vary") ? vm["vary"].as<std::vector<std::string>>() : std::vector<std::string>{};
  if (!vary.empty() && (!vm["rho"].defaulted() || !vm["nu"].defaulted()))
    throw InputError("--vary and --rho/--nu: --vary replaces them (--vary rho=LIST --vary nu=LIST)");
  const std::vector<GridAxis> axes =
      phase_grid_axes(vary, vm["rho"].as<std::string>(), vm["nu"].as<std::string>());
  for (const auto& axis : axes)
    for (const auto& o : common)
      if (o.rfind(axis.key + "=", 0) == 0)
        throw InputError("--set " + o + " and the grid's " + axis.key + ": a key is varied or set, not both");
  const auto seeds = seed_list(vm["seeds"].as<std::string>());
  const int threads = jobs_from(vm);
  if (out.empty()) throw InputError("--out: a directory is needed for the table and the map");
  JobArrayPart part;
  if (vm.count("part")) {
    const std::string text = vm["part"].as<std::string>();
    char slash = 0;
    std::istringstream in(text);
    if (!(in >> part.index >> slash >> part.count) || slash != '/' || !in.eof() || part.index < 0 ||
        part.count < 1 || part.index >= part.count || part.count > 1000000)
      throw InputError("--part " + text + ": expected K/P with 0 <= K < P (e.g. $SLURM_ARRAY_TASK_ID/16)");
    if (world::size() > 1) throw InputError("--part: a job-array task runs without mpirun");
  }
  const bool collect = vm.count("collect") > 0;
  if (collect && part.count) throw InputError("--collect and --part: collect once, after every part");
  if (collect && !std::filesystem::is_directory(out))
    throw InputError("--collect: --out " + out + " is not a directory (the parts' --out)");
  if (!collect && !part.count && std::filesystem::exists(out + "/phase_diagram.csv"))
    throw InputError("--out " + out + ": holds a phase diagram already; choose another directory");
  const Scene base_scene = scene_from_argument(scene_path, common);
  const bool layout_given = base_scene.raw.count("layout") > 0;

  // Every scene is built (and so checked) before any work starts.
  std::vector<GridPoint> grid;
  std::vector<SweepJob> plan;
  // The first key runs fastest (the table reads as curves over it). Directories and labels name every key.
  const size_t inner = axes[0].values.size(), outer = axes.size() > 1 ? axes[1].values.size() : 1;
  std::vector<std::string> keys;
  for (const auto& axis : axes) keys.push_back(axis.key);
  for (size_t b = 0; b < outer; ++b)
    for (size_t a = 0; a < inner; ++a) {
      GridPoint g;
      g.values.push_back(axes[0].values[a]);
      if (axes.size() > 1) g.values.push_back(axes[1].values[b]);
      std::vector<std::string> o = common;
      std::string point = out + "/", label = backend;
      for (size_t k = 0; k < axes.size(); ++k) {
        const std::string value = exact_value(g.values[k]);
        o.push_back(axes[k].key + "=" + value);
        point += (k ? "_" : "") + axes[k].key + "_" + value;
        label += " " + axes[k].key + " " + value;
        if (axes[k].key == "rho" && g.values[k] > rsa_limit && !layout_given) o.push_back("layout=lattice");
      }
      Scene scene;
      try {
        scene = scene_from_argument(scene_path, o);
      } catch (const InputError& e) {
        // The grid's values reach the scene as overrides: name the option they came from.
        std::string why = e.what();
        for (const auto& key : keys)
          if (why.rfind("--set " + key + ":", 0) == 0)
            why.replace(0, 5, vary.empty() ? "--" + key : "--vary");
        throw InputError(why);
      }
      for (auto& job : seed_jobs(backend, scene, seeds, options, point)) {
        job.label = label + " seed " + std::to_string(job.scene.seed);
        g.jobs.push_back(plan.size());
        plan.push_back(std::move(job));
      }
      grid.push_back(g);
    }
  if (!collect && !plan.empty()) warn_about_fastest_point(backend, plan, options);
  // Rank 0's lock, and none for a job array's part: ranks and parts share the directory by design.
  DirectoryLock lock;
  world::agree([&] {  // what a rank's node or the directory decides: no rank starts unless all passed
    if (!collect) refuse_unless_grid_fits(backend, base_scene, std::min<int>(threads, plan.size()));
    if (!world::rank() && !part.count) lock = DirectoryLock(out, "--out");
  });
  std::vector<SweepOutcome> outcomes;
  if (collect) {
    for (const auto& job : plan) outcomes.push_back(read_finished_sweep(job));
  } else {
    if (world::rank() == 0)
      std::cerr << "shaker phase-diagram: " << grid.size() << " grid points x " << seeds.size()
                << " seeds = " << plan.size() << " sweeps on "
                << (part.count ? "part " + tag(part.index) + " of " + tag(part.count)
                               : tag(world::size()) + " rank(s)")
                << " x " << threads << " thread(s)\n";
    outcomes = run_sweep_jobs(plan, threads, true, part);
  }
  if (world::rank() != 0) return 0;
  if (part.count) {
    int ran = 0, failed = 0;
    for (size_t k = 0; k < plan.size(); ++k)
      if (static_cast<int>(k % part.count) == part.index) ++ran, failed += !outcomes[k].error.empty();
    std::cout << "part " << part.index << "/" << part.count << ": " << ran << " sweeps, " << failed
              << " failed; when every part has run: shaker phase-diagram (same options) --collect\n";
    return failed ? 3 : 0;
  }

  std::vector<std::string> columns = keys;
  columns.push_back("seed");
  write_sweep_table(out + "/sweeps.csv", plan, outcomes, columns);
  nlohmann::json j = {{"backend", backend},
                      {"scene", scene_path},
                      {"keys", keys},
                      {"seeds", seeds},
                      {"points", nlohmann::json::array()}};
  int failures = 0, extrapolated = 0;
  // A Gamma_c below the schedule's last point is the linear law's intercept where the gas had not yet
  // vanished: flagged, since only a longer schedule (--gammas) can confirm it.
  double lowest =
      options.gammas.empty() ? 0 : *std::min_element(options.gammas.begin(), options.gammas.end());
  if (options.mode != SweepMode::quasistatic) lowest = options.gamma_min;
  std::cout << std::setprecision(4) << " ";
  for (const auto& key : keys) std::cout << std::setw(9) << heading(key);
  std::cout << "   Gamma_c          seeds fitted\n";
  write_atomically(out + "/phase_diagram.csv", [&](std::ostream& csv) {
    for (const auto& key : keys) csv << key << ",";
    csv << "Gamma_c,Gamma_c_err,seeds_fitted,seeds_failed,below_schedule\n" << std::setprecision(8);
    for (auto& g : grid) {
      combine(g, outcomes);
      failures += g.failed;
      const bool below = std::isfinite(g.gamma_c) && g.gamma_c < lowest;
      extrapolated += below;
      for (double v : g.values) csv << v << ",";
      csv << g.gamma_c << "," << g.gamma_c_err << "," << g.fits << "," << g.failed << "," << below << "\n";
      std::cout << " ";
      for (double v : g.values) std::cout << std::setw(9) << exact_value(v);  // 0.3 and 0.3000001 differ
      std::cout << "   " << std::left << std::setw(18) << with_error(g.gamma_c, g.gamma_c_err) << std::right
                << g.fits << "/" << g.jobs.size()
                << (below ? "   below the schedule's last Gamma: extrapolated" : "") << "\n";
      nlohmann::json point = {
          {"gamma_c", std::isfinite(g.gamma_c) ? nlohmann::json(g.gamma_c) : nullptr},
          {"gamma_c_err", std::isfinite(g.gamma_c_err) ? nlohmann::json(g.gamma_c_err) : nullptr},
          {"seeds_fitted", g.fits},
          {"seeds_failed", g.failed},
          {"below_schedule", below}};
      for (size_t k = 0; k < keys.size(); ++k) point[keys[k]] = g.values[k];
      j["points"].push_back(point);
    }
  });
  write_atomically(out + "/phase_diagram.json", [&](std::ostream& f) { f << j.dump(2) << "\n"; });
  const bool plotted = draw_phase_diagram(out, grid, backend, axes);
  report_failures("phase-diagram", plan, outcomes);
  if (stop_signal() != 0) report_interruption("phase-diagram", outcomes, out);
  if (extrapolated)
    std::cout << extrapolated << " point(s) have Gamma_c below " << lowest
              << ", where the gas had not vanished: extend --gammas to confirm them\n";
  std::cout << "wrote " << out << "/phase_diagram.csv, .json" << (plotted ? ", .png" : "")
            << " and sweeps.csv\n";
  return sweep_exit_status(failures);
}

}  // namespace shaker
