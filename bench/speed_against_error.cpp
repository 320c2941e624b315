// Speed against error across the two backends and the stiffness: at each Gamma and stiffness scale s, the
// soft backend at several time steps and the event-driven backend matched to the soft law (match = soft, the
// same s), all from one warm soft state, each with its CPU seconds per simulated cycle and T_H, T_V, kappa
// and P_0 with their block-averaging errors. The soft run at t_c/200 is each s's converged reference. The
// table is raw; bench/speed_against_error.py turns it into errors (against the reference at the same s and
// against the s -> infinity limit of the references) and the figure.
//   shaker_bench_speed_against_error [--gammas 2,1] [--stiffness 1,4,16] [--fractions 25,50,100]
//                                    [--cycles 200] [--csv FILE]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "apps/backend_registry.hpp"
#include "bench/bench_common.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/run.hpp"

using namespace shaker;

namespace {

struct Options {
  std::vector<double> gammas = {2, 1}, stiffness = {1, 4, 16}, fractions = {25, 50, 100};
  double cycles = 200;
  std::string csv = "speed_against_error.csv";
};

bool parse(int argc, char** argv, Options& o) {
  for (int k = 1; k < argc; ++k) {
    auto is = [&](const char* name) { return std::strcmp(argv[k], name) == 0 && k + 1 < argc; };
    if (is("--gammas"))
      o.gammas = bench::number_list(argv[++k]);
    else if (is("--stiffness"))
      o.stiffness = bench::number_list(argv[++k]);
    else if (is("--fractions"))
      o.fractions = bench::number_list(argv[++k]);
    else if (is("--cycles"))
      o.cycles = std::stod(argv[++k]);
    else if (is("--csv"))
      o.csv = argv[++k];
    else
      return false;
  }
  return true;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// One run from the warm state: its summary and CPU seconds per simulated cycle (equilibration included).
RunSummary measure(const std::string& backend, const std::vector<std::string>& keys, const State& warm,
                   double& cpu_per_cycle) {
  const Scene s = default_scene(keys);
  auto b = make_backend(backend, s, warm);
  RunOptions o;
  o.quiet = true;
  const auto start = std::chrono::steady_clock::now();
  RunSummary r = run_scene(*b, s, o);
  cpu_per_cycle = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                  (s.equilibrate_cycles + s.average_cycles);
  return r;
}

void write_row(std::ofstream& out, double gamma, double s, const std::string& run, double fraction,
               double cpu, const RunSummary& r) {
  out << number(gamma) << "," << number(s) << "," << run << "," << number(fraction) << "," << number(cpu);
  for (const Estimate* e : {&r.T_H, &r.T_V, &r.kurtosis, &r.with_plate})
    out << "," << number(e->value) << "," << number(e->error);
  out << "\n" << std::flush;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(
        stderr, "usage: %s [--gammas list] [--stiffness list] [--fractions list] [--cycles C] [--csv FILE]\n",
        argv[0]);
    return 2;
  }
  std::ofstream out(o.csv);
  out << "Gamma,stiffness_scale,run,dt_fraction,cpu_s_per_cycle,T_H,T_H_err,T_V,T_V_err,kappa,kappa_err,P0,"
         "P0_"
         "err\n";
  for (double gamma : o.gammas)
    for (double s : o.stiffness) {
      const std::vector<std::string> base = {"Gamma=" + number(gamma), "stiffness_scale=" + number(s),
                                             "equilibrate_cycles=20", "average_cycles=" + number(o.cycles)};
      const Scene scene = default_scene(base);
      State warm;
      {
        auto b = make_backend("soft", scene, initial_state(scene));
        b->advance_to(30 / scene.nu);
        warm = b->state();
      }
      // The event-driven run between the soft ones, so that a drift of the machine's speed is shared.
      std::vector<std::pair<std::string, double>> runs;
      for (double f : o.fractions) runs.push_back({"soft", f});
      runs.insert(runs.begin() + static_cast<long>(runs.size() / 2), {"ed", 0.0});
      runs.push_back({"soft", 200});
      for (const auto& [backend, fraction] : runs) {
        std::vector<std::string> keys = base;
        keys.push_back(backend == "ed" ? "match=soft" : "dt_fraction=" + number(fraction));
        const std::string label = backend == "ed" ? "ed matched" : "soft t_c/" + number(fraction);
        double cpu = 0;
        try {
          const RunSummary r = measure(backend, keys, warm, cpu);
          write_row(out, gamma, s, label, fraction, cpu, r);
          std::printf("Gamma %g s %g %-14s %.4g s/cycle  T_H %.4g +- %.2g cm^2/s^2\n", gamma, s,
                      label.c_str(), cpu, 1e4 * r.T_H.value, 1e4 * r.T_H.error);
        } catch (const IntegrityError& stopped) {
          // A watchdog stop is a result of the run: reported, not fatal to the table.
          out << number(gamma) << "," << number(s) << "," << label << "," << number(fraction)
              << ",stopped,,,,,,,,\n";
          std::printf("Gamma %g s %g %s stopped: %s\n", gamma, s, label.c_str(), stopped.what());
        }
        std::fflush(stdout);
      }
    }
  return 0;
}
