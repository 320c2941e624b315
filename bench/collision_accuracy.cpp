// Accuracy of the soft-sphere contact law as integrated, against its analytic values, over time steps from
// t_c/5 to t_c/1000: restitution, contact duration and tangential restitution for head-on and oblique pair
// collisions and for wall impacts, each the worst over five contact-onset phases within a step, with the CPU
// time per collision and the observed order. Writes a CSV and, with --plot DIR, a log-log figure.
//   shaker_bench_collision_accuracy [--plot docs/figures] [--csv FILE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "core/spring_dashpot.hpp"
#include "softsphere/collision_probe.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  std::string plot_dir, csv = "collision_accuracy.csv";
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--plot") && k + 1 < argc)
      plot_dir = argv[++k];
    else if (!std::strcmp(argv[k], "--csv") && k + 1 < argc)
      csv = argv[++k];
    else {
      std::fprintf(stderr, "usage: %s [--plot DIR] [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  Scene scene = default_scene();
  const double tc = contact_duration(scene, ContactGeometry::pair);
  const double e_pair = restitution(scene, ContactGeometry::pair),
               e_wall = restitution(scene, ContactGeometry::wall);
  const double tc_wall = contact_duration(scene, ContactGeometry::wall);
  const double bt_pair = tangential_restitution(scene, ContactGeometry::pair);
  const double bt_wall = tangential_restitution(scene, ContactGeometry::wall);
  std::FILE* out = std::fopen(csv.c_str(), "w");
  std::fprintf(
      out, "dt_fraction,dt,case,err_restitution,err_duration_rel,err_tangential,cpu_seconds_per_collision\n");
  std::printf(
      "| t_c/dt | case | restitution error | duration error (rel.) | tangential error | CPU s per collision "
      "|\n"
      "|---|---|---|---|---|---|\n");
  const std::vector<double> fractions = {5, 10, 20, 50, 100, 200, 500, 1000};
  const double phases[] = {0.05, 0.27, 0.49, 0.71, 0.93};
  std::vector<std::vector<double>> err_by_case(3);
  for (double f : fractions) {
    const double dt = tc / f;
    for (int which = 0; which < 3; ++which) {
      double e_err = 0, t_err = 0, b_err = 0, cpu = 0;
      for (double phase : phases) {
        auto start = std::chrono::steady_clock::now();
        // Slow normal approach for the oblique cases, so that the line of centres barely turns
        // (see the tests).
        ProbeResult r = which == 0   ? probe_pair(scene, 0.1, 0.0, dt, phase)
                        : which == 1 ? probe_pair(scene, 0.002, 0.001, dt, phase)
                                     : probe_wall(scene, 0.05, 0.02, dt, phase);
        cpu += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 5;
        double e = which == 2 ? e_wall : e_pair, t = which == 2 ? tc_wall : tc,
               b = which == 2 ? bt_wall : bt_pair;
        e_err = std::max(e_err, std::abs(r.restitution - e));
        t_err = std::max(t_err, std::abs(r.contact_duration - t) / t);
        if (which > 0) b_err = std::max(b_err, std::abs(r.tangential_restitution - b));
      }
      const char* name = which == 0 ? "pair head-on" : which == 1 ? "pair oblique" : "wall oblique";
      err_by_case[which].push_back(e_err);
      std::fprintf(out, "%g,%.6g,%s,%.6g,%.6g,%.6g,%.6g\n", f, dt, name, e_err, t_err, b_err, cpu);
      std::printf("| %g | %s | %.3g | %.3g | %s | %.2g |\n", f, name, e_err, t_err,
                  which ? (std::to_string(b_err).substr(0, 8)).c_str() : "-", cpu);
    }
  }
  std::fclose(out);
  // Observed order: slope of log(error) against log(dt) between t_c/20 and t_c/200.
  for (int which = 0; which < 3; ++which) {
    double a = err_by_case[which][2], b = err_by_case[which][5];
    std::printf("observed order of the restitution error (%s, t_c/20 .. t_c/200): %.2f\n",
                which == 0   ? "pair head-on"
                : which == 1 ? "pair oblique"
                             : "wall oblique",
                std::log(a / b) / std::log(10.0));
  }
  if (!plot_dir.empty()) {
    std::string script =
        "set terminal pngcairo size 900,600 font 'Sans,12'\nset output '" + plot_dir +
        "/bench_collision_accuracy.png'\nset logscale xy\nset datafile separator ','\n"
        "set xlabel 't_c / dt'\nset ylabel 'restitution error'\nset key bottom left\n"
        "set title 'Soft contact law: restitution error against time step (worst of 5 onset phases)'\n"
        "plot '" +
        csv + "' u ($3 eq 'pair head-on' ? $1 : 1/0):4 w lp pt 7 t 'pair head-on', '" + csv +
        "' u (strcol(3) eq 'pair oblique' ? $1 : 1/0):4 w lp pt 5 t 'pair oblique', '" + csv +
        "' u (strcol(3) eq 'wall oblique' ? $1 : 1/0):4 w lp pt 9 t 'wall oblique', "
        "0.3*(x/5)**-2 dt 2 lc rgb 'black' t 'slope -2'\n";
    for (size_t p; (p = script.find("$3 eq")) != std::string::npos;) script.replace(p, 5, "strcol(3) eq");
    std::ofstream(plot_dir + "/bench_collision_accuracy.gp") << script;
    if (std::system(("gnuplot '" + plot_dir + "/bench_collision_accuracy.gp'").c_str()) != 0)
      std::fprintf(stderr, "gnuplot failed; the CSV is in %s\n", csv.c_str());
  }
  return 0;
}
