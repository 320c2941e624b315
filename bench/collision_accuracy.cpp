// Accuracy of the soft-sphere contact law as integrated, over time steps from t_c/10 to t_c/1000, against the
// same collisions integrated exactly (softsphere/collision_reference: GSL rk8pd, the full 3D law): normal
// restitution, contact duration and tangential restitution for a head-on pair, an oblique pair, an oblique
// impact on a still plate and a spinning sphere falling under gravity onto the paper's vibrating plate. Each
// error is the worst over 60 contact-onset phases spread over one step; with the CPU time per collision, the
// shrink per halving of dt and the observed order. Writes a CSV and, with --plot DIR, a log-log figure.
// --baseline CSV adds another run's restitution errors to the figure against CPU time (bench/results/
// collision_accuracy_pointwise.csv: the pointwise forces of the first-order integrator, docs/BENCHMARKS.md).
//   shaker_bench_collision_accuracy [--plot docs/figures] [--csv FILE] [--phases K] [--baseline CSV]
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/scene.hpp"
#include "core/spring_dashpot.hpp"
#include "softsphere/collision_probe.hpp"
#include "softsphere/collision_reference.hpp"

using namespace shaker;

namespace {
struct Case {
  const char* name;
  bool tangential;
  Collision (*stage)(const Scene&, double dt, double phase);
};

const Case kCases[] = {
    {"pair head-on", false,
     [](const Scene& s, double dt, double f) { return stage_pair(s, 0.1, 0.0, dt, f); }},
    {"pair oblique", true,
     [](const Scene& s, double dt, double f) { return stage_pair(s, 0.05, 0.03, dt, f); }},
    {"wall oblique", true,
     [](const Scene& s, double dt, double f) { return stage_wall(s, 0.05, 0.02, dt, f); }},
    // Onto the plate at Gamma = 2, 70 Hz, while it rises (phase 5 pi/3).
    {"drop on vibrating plate", true,
     [](const Scene& s, double dt, double f) { return stage_drop(s, 0.07, 0.02, dt, f, 5.236); }},
};
}  // namespace

int main(int argc, char** argv) {
  std::string plot_dir, csv = "collision_accuracy.csv", baseline;
  int phases = 60;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--plot") && k + 1 < argc)
      plot_dir = argv[++k];
    else if (!std::strcmp(argv[k], "--csv") && k + 1 < argc)
      csv = argv[++k];
    else if (!std::strcmp(argv[k], "--baseline") && k + 1 < argc)
      baseline = argv[++k];
    else if (!std::strcmp(argv[k], "--phases") && k + 1 < argc)
      phases = std::atoi(argv[++k]);
    else {
      std::fprintf(stderr, "usage: %s [--plot DIR] [--csv FILE] [--phases K] [--baseline CSV]\n", argv[0]);
      return 2;
    }
  }
  if (phases < 1) {
    std::fprintf(stderr, "--phases: expected a whole number >= 1\n");
    return 2;
  }
  Scene scene = default_scene();
  const double tc = contact_duration(scene, ContactGeometry::pair);
  std::FILE* out = std::fopen(csv.c_str(), "w");
  std::fprintf(
      out, "dt_fraction,dt,case,err_restitution,err_duration_rel,err_tangential,cpu_seconds_per_collision\n");
  std::printf(
      "| t_c/dt | case | restitution error | duration error (rel.) | tangential error | CPU s per collision "
      "|\n"
      "|---|---|---|---|---|---|\n");
  const std::vector<double> fractions = {10, 20, 50, 100, 200, 400, 1000};
  const int n_cases = sizeof kCases / sizeof kCases[0];
  std::vector<std::vector<std::array<double, 3>>> errors(n_cases);
  for (double f : fractions) {
    const double dt = tc / f;
    for (int which = 0; which < n_cases; ++which) {
      const Case& kase = kCases[which];
      double e_err = 0, t_err = 0, b_err = 0, cpu = 0;
      for (int k = 0; k < phases; ++k) {
        const Collision c = kase.stage(scene, dt, (k + 0.5) / phases);
        auto start = std::chrono::steady_clock::now();
        const ProbeResult r = probe(c);
        cpu += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / phases;
        const ProbeResult exact = reference_collision(c, r.measured_at);
        e_err = std::max(e_err, std::abs(r.restitution - exact.restitution));
        t_err =
            std::max(t_err, std::abs(r.contact_duration - exact.contact_duration) / exact.contact_duration);
        if (kase.tangential)
          b_err = std::max(b_err, std::abs(r.tangential_restitution - exact.tangential_restitution));
      }
      errors[which].push_back({e_err, t_err, b_err});
      std::fprintf(out, "%g,%.6g,%s,%.6g,%.6g,%.6g,%.6g\n", f, dt, kase.name, e_err, t_err, b_err, cpu);
      char tangential[32] = "-";
      if (kase.tangential) std::snprintf(tangential, sizeof tangential, "%.3g", b_err);
      std::printf("| %g | %s | %.3g | %.3g | %s | %.2g |\n", f, kase.name, e_err, t_err, tangential, cpu);
    }
  }
  std::fclose(out);
  // The shrink when dt halves from t_c/50 to t_c/100 (4 at second order), and the slope of log(error)
  // against log(dt) between t_c/20 and t_c/200.
  std::printf(
      "\n| case | quantity | error at t_c/50 | shrink t_c/50 -> t_c/100 | order (t_c/20 .. t_c/200) |\n"
      "|---|---|---|---|---|\n");
  const char* quantity[] = {"restitution", "duration", "tangential"};
  for (int which = 0; which < n_cases; ++which)
    for (int q = 0; q < 3; ++q) {
      if (q == 2 && !kCases[which].tangential) continue;
      const auto& e = errors[which];
      std::printf("| %s | %s | %.3g | %.2f | %.2f |\n", kCases[which].name, quantity[q], e[2][q],
                  e[2][q] / e[3][q], std::log(e[1][q] / e[4][q]) / std::log(10.0));
    }
  if (!plot_dir.empty()) {
    std::string script = "set terminal pngcairo size 900,600 font 'Sans,12'\nset output '" + plot_dir +
                         "/bench_collision_accuracy.png'\nset logscale xy\nset datafile separator ','\n"
                         "set xlabel 't_c / dt'\nset ylabel 'error against the exact (GSL) collision'\n"
                         "set key bottom left\nset format y '10^{%L}'\n"
                         "set title 'Soft contact law as integrated: worst of " +
                         std::to_string(phases) + " onset phases'\nplot ";
    const char* points[] = {"7", "5", "9", "11"};
    for (int which = 0; which < n_cases; ++which) {
      std::string name = kCases[which].name;
      // One case's rows, contiguous, so that gnuplot joins them.
      const std::string rows = "'< grep \"" + name + "\" " + csv + "'";
      script += rows + " u 1:4 w lp pt " + points[which] + " t '" + name + ", restitution', ";
      if (kCases[which].tangential)
        script += rows + " u 1:6 w lp dt 3 pt " + points[which] + " t '" + name + ", tangential', ";
    }
    script += "0.3*(x/5)**-2 dt 2 lc rgb 'black' t 'slope -2'\n";
    if (!baseline.empty()) {
      // Cost as steps per contact: the cell average adds a few flops to a step, and one collision is too
      // short to time reliably.
      script +=
          "set output '" + plot_dir +
          "/bench_collision_accuracy_cost.png'\nset xlabel 'cost: steps per pair contact (t_c / dt)'\n"
          "set ylabel 'worst restitution error'\n"
          "set title 'What second order buys: restitution error at equal cost'\nset key bottom left\nplot ";
      for (const char* name : {"pair head-on", "drop on vibrating plate"})
        for (const auto& [file, label, style] :
             {std::tuple{csv, std::string("cell-averaged (second order)"), std::string("w lp pt 7")},
              std::tuple{baseline, std::string("pointwise (first order)"), std::string("w lp dt 2 pt 6")}})
          script += "'< grep \"" + std::string(name) + "\" " + file + "' u 1:4 " + style + " t '" + name +
                    ", " + label + "', ";
      script.resize(script.size() - 2);
      script += "\n";
    }
    std::ofstream(plot_dir + "/bench_collision_accuracy.gp") << script;
    if (std::system(("gnuplot '" + plot_dir + "/bench_collision_accuracy.gp'").c_str()) != 0)
      std::fprintf(stderr, "gnuplot failed; the CSV is in %s\n", csv.c_str());
  }
  return 0;
}
