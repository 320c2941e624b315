// Observable accuracy against cost: T_H, T_V and kappa at several Gamma from the soft backend at several time
// steps and from the event-driven backend (matched to the soft law), against a converged soft reference
// (dt = t_c/200), all from one warm state; error (relative, with the combined block-averaging error) against
// CPU seconds per simulated cycle. Writes a CSV and, with --plot DIR, a figure.
//   shaker_bench_observable_accuracy [--gammas 6,2,1,0.8] [--cycles 100] [--plot DIR] [--csv FILE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/backend_registry.hpp"
#include "bench/bench_common.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/run.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  std::vector<double> gammas = {6, 2, 1, 0.8};
  double cycles = 100;
  std::string plot_dir, csv = "observable_accuracy.csv";
  for (int k = 1; k < argc; ++k) {
    auto is = [&](const char* name) { return std::strcmp(argv[k], name) == 0 && k + 1 < argc; };
    if (is("--gammas"))
      gammas = bench::number_list(argv[++k]);
    else if (is("--cycles"))
      cycles = std::atof(argv[++k]);
    else if (is("--plot"))
      plot_dir = argv[++k];
    else if (is("--csv"))
      csv = argv[++k];
    else {
      std::fprintf(stderr, "usage: %s [--gammas list] [--cycles C] [--plot DIR] [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  struct Candidate {
    std::string label, backend;
    std::vector<std::string> overrides;
  };
  const std::vector<Candidate> candidates = {
      {"soft t_c/10", "soft", {"dt_fraction=10"}},
      {"soft t_c/20", "soft", {"dt_fraction=20"}},
      {"soft t_c/50", "soft", {"dt_fraction=50"}},
      {"soft t_c/50 mixed", "soft", {"dt_fraction=50", "precision=mixed"}},
      {"soft t_c/100", "soft", {"dt_fraction=100"}},
      {"ed matched", "ed", {"match=soft"}}};
  std::ofstream out(csv);
  out << "Gamma,candidate,cpu_s_per_cycle,T_H_rel_err,T_H_sigma,T_V_rel_err,T_V_sigma,kappa_err,kappa_"
         "sigma\n";
  std::printf(
      "| Gamma | run | CPU s/cycle | T_H error | T_V error | kappa error |\n|---|---|---|---|---|---|\n");
  for (double gamma : gammas) {
    std::vector<std::string> base = {"Gamma=" + std::to_string(gamma), "equilibrate_cycles=20",
                                     "average_cycles=" + std::to_string(cycles)};
    Scene scene = default_scene(base);
    State warm;
    {
      auto b = make_backend("soft", scene, initial_state(scene));
      b->advance_to(30 / scene.nu);
      warm = b->state();
    }
    auto measure = [&](const std::string& backend, std::vector<std::string> extra, double& cpu) {
      extra.insert(extra.begin(), base.begin(), base.end());
      Scene s = default_scene(extra);
      auto b = make_backend(backend, s, warm);
      RunOptions o;
      o.quiet = true;
      auto start = std::chrono::steady_clock::now();
      RunSummary r = run_scene(*b, s, o);
      cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
            (s.equilibrate_cycles + s.average_cycles);
      return r;
    };
    double cpu_ref;
    RunSummary ref = measure("soft", {"dt_fraction=200"}, cpu_ref);
    auto rel = [](const Estimate& a, const Estimate& b) { return (a.value - b.value) / b.value; };
    auto sig = [](const Estimate& a, const Estimate& b) {
      return (a.value - b.value) / std::hypot(a.error, b.error);
    };
    std::vector<RunSummary> at_default;  // soft t_c/50 in double, then mixed
    for (const auto& c : candidates) {
      double cpu;
      RunSummary r;
      try {
        r = measure(c.backend, c.overrides, cpu);
      } catch (const IntegrityError& stopped) {
        // A watchdog stop is a result of the run (the paper's Y is soft for the fastest impacts at large
        // Gamma): reported, not fatal to the table.
        std::printf("| %.1f | %s | stopped: %s | | | |\n", gamma, c.label.c_str(), stopped.what());
        out << gamma << "," << c.label << ",stopped,,,,,,\n";
        continue;
      }
      if (c.label.rfind("soft t_c/50", 0) == 0) at_default.push_back(r);
      double eh = rel(r.T_H, ref.T_H), ev = rel(r.T_V, ref.T_V), ek = r.kurtosis.value - ref.kurtosis.value;
      out << gamma << "," << c.label << "," << cpu << "," << eh << "," << sig(r.T_H, ref.T_H) << "," << ev
          << "," << sig(r.T_V, ref.T_V) << "," << ek << "," << sig(r.kurtosis, ref.kurtosis) << "\n";
      std::printf("| %.1f | %s | %.3g | %+.3f (%+.1f sigma) | %+.3f (%+.1f sigma) | %+.3f (%+.1f sigma) |\n",
                  gamma, c.label.c_str(), cpu, eh, sig(r.T_H, ref.T_H), ev, sig(r.T_V, ref.T_V), ek,
                  sig(r.kurtosis, ref.kurtosis));
      std::fflush(stdout);
    }
    std::printf(
        "| %.1f | reference soft t_c/200 | %.3g | T_H = %.4g cm^2/s^2 | T_V = %.4g cm^2/s^2 | kappa = %.3f "
        "|\n",
        gamma, cpu_ref, ref.T_H.value * 1e4, ref.T_V.value * 1e4, ref.kurtosis.value);
    // precision = mixed against double at the same step: the storage's own error.
    if (at_default.size() < 2) continue;
    const RunSummary &d = at_default[0], &m = at_default[1];
    std::printf(
        "| %.1f | mixed against double, t_c/50 | | %+.4f (%+.1f sigma) | %+.4f (%+.1f sigma) | %+.4f (%+.1f "
        "sigma) |\n",
        gamma, rel(m.T_H, d.T_H), sig(m.T_H, d.T_H), rel(m.T_V, d.T_V), sig(m.T_V, d.T_V),
        m.kurtosis.value - d.kurtosis.value, sig(m.kurtosis, d.kurtosis));
  }
  out.close();
  if (!plot_dir.empty()) {
    std::ofstream gp(plot_dir + "/bench_observable_accuracy.gp");
    gp << "set terminal pngcairo size 900,600 font 'Sans,12'\nset output '" << plot_dir
       << "/bench_observable_accuracy.png'\nset datafile separator ','\nset logscale xy\n"
       << "set xlabel 'CPU seconds per simulated cycle'\nset ylabel '|T_H error| (relative to soft "
          "t_c/200)'\n"
       << "set title 'Accuracy of T_H against cost, N = 2000'\nset key outside right\n"
       << "plot for [G in '6 2 1 0.8'] '" << csv
       << "' u (strcol(1) eq G ? $3 : 1/0):(abs($4)) w p ps 1.5 pt 7 t 'Gamma = '.G\n";
    gp.close();
    if (std::system(("gnuplot '" + plot_dir + "/bench_observable_accuracy.gp'").c_str()) != 0)
      std::fprintf(stderr, "gnuplot failed\n");
  }
  return 0;
}
