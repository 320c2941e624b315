// How much the event-driven gas depends on the collapse remedies' thresholds: T_H and T_V of the paper's
// scene at each Gamma with every threshold (TC window, rest speed, leaning |n_z|, horizontal parting speed)
// at x0.1, x1 and x10 of its default, means over seeds, and each remedy's share of the collisions it can
// touch (of those it could).
//   shaker_bench_remedy_sensitivity [--gammas 2,1] [--seeds 3] [--cycles 200]
// Prints a markdown table (bench/results/remedy_sensitivity.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "apps/backend_registry.hpp"
#include "bench/bench_common.hpp"
#include "core/initial_state.hpp"
#include "core/observers.hpp"
#include "core/run.hpp"
#include "eventdriven/collapse_remedies.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  std::vector<double> gammas = {2, 1};
  int seeds = 3;
  double cycles = 200;
  for (int k = 1; k < argc; ++k) {
    auto is = [&](const char* name) { return std::strcmp(argv[k], name) == 0 && k + 1 < argc; };
    if (is("--gammas"))
      gammas = bench::number_list(argv[++k]);
    else if (is("--seeds"))
      seeds = std::atoi(argv[++k]);
    else if (is("--cycles"))
      cycles = std::atof(argv[++k]);
    else {
      std::fprintf(stderr, "usage: %s [--gammas list] [--seeds S] [--cycles C]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<RemedyThreshold> thresholds = remedy_thresholds(default_scene());
  std::printf(
      "| Gamma | threshold | factor | T_H [cm^2/s^2] | change | T_V [cm^2/s^2] | change | TC | min rebound "
      "| parting | rest |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (double gamma : gammas) {
    Estimate th0{}, tv0{};
    auto measure = [&](const std::string& key, double value, double factor) {
      std::vector<double> th, tv, tc, mr, hp, rp;
      for (int seed = 1; seed <= seeds; ++seed) {
        std::vector<std::string> o = {"Gamma=" + std::to_string(gamma), "seed=" + std::to_string(seed),
                                      "equilibrate_cycles=300", "average_cycles=" + std::to_string(cycles)};
        if (!key.empty()) {
          std::ostringstream v;
          v.precision(17);
          v << value * factor;
          o.push_back(key + "=" + v.str());
        }
        Scene s = default_scene(o);
        auto b = make_backend("ed", s, initial_state(s));
        RunOptions quiet;
        quiet.quiet = true;
        RunSummary r = run_scene(*b, s, quiet);
        th.push_back(r.T_H.value * 1e4), tv.push_back(r.T_V.value * 1e4);
        tc.push_back(r.diagnostics.at("remedy_tc_elastic_fraction"));
        mr.push_back(r.diagnostics.at("remedy_min_rebound_fraction"));
        hp.push_back(r.diagnostics.at("remedy_horizontal_parting_fraction"));
        rp.push_back(r.diagnostics.at("remedy_rest_on_plate_fraction"));
      }
      Estimate a = mean_and_standard_error(th), v = mean_and_standard_error(tv);
      if (key.empty()) th0 = a, tv0 = v;
      std::printf(
          "| %g | %s | %g | %.4g ± %.2g | %+.2f%% | %.4g ± %.2g | %+.2f%% | %.4f%% | %.4f%% | %.4f%% | "
          "%.4f%% |\n",
          gamma, key.empty() ? "defaults" : key.c_str(), factor, a.value, a.error,
          100 * (a.value / th0.value - 1), v.value, v.error, 100 * (v.value / tv0.value - 1),
          100 * mean_and_standard_error(tc).value, 100 * mean_and_standard_error(mr).value,
          100 * mean_and_standard_error(hp).value, 100 * mean_and_standard_error(rp).value);
      std::fflush(stdout);
    };
    measure("", 1, 1);
    for (const RemedyThreshold& t : thresholds)
      for (double factor : {0.1, 10.0}) measure(t.key, t.value, factor);
  }
  std::printf(
      "(means over %d seeds ± their standard error; %g cycles averaged after 300; remedy columns: share of "
      "the collisions each could touch)\n",
      seeds, cycles);
  return 0;
}
