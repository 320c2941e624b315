// Throughput of both backends on the paper's scene: particle-steps per second (soft) and events per second
// and per sphere per cycle (event-driven), medians of repeated runs alternated within one invocation.
//   shaker_bench_throughput [--repeats 5] [--cycles 10] [--warmup 10] [--N 2000] [--gammas 2,1,0.7]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/backend_registry.hpp"
#include "bench/bench_common.hpp"
#include "core/initial_state.hpp"
#include "core/scene.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;

namespace {

struct Sample {
  double seconds, work, cycles, collisions;  // collisions: pair collisions and plate impacts (event-driven)
};

Sample measure(const std::string& backend, const Scene& scene, const State& warm) {
  auto b = make_backend(backend, scene, warm);
  Counters before = b->counters();
  double t0 = b->time(), cycles = scene.average_cycles;
  auto start = std::chrono::steady_clock::now();
  b->advance_to(t0 + cycles / scene.nu);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Counters after = b->counters();
  return {seconds, double(after[b->work_unit()] - before[b->work_unit()]), cycles,
          double(after["collisions"] - before["collisions"])};
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  double cycles = 10, warmup = 10;
  std::vector<double> Ns = {2000}, gammas = {2, 1, 0.7};
  std::vector<std::string> extra;
  for (int k = 1; k < argc; ++k) {
    auto arg = [&](const char* name) { return std::strcmp(argv[k], name) == 0 && k + 1 < argc; };
    if (arg("--repeats"))
      repeats = std::atoi(argv[++k]);
    else if (arg("--cycles"))
      cycles = std::atof(argv[++k]);
    else if (arg("--warmup"))
      warmup = std::atof(argv[++k]);
    else if (arg("--N"))
      Ns = bench::number_list(argv[++k]);
    else if (arg("--gammas"))
      gammas = bench::number_list(argv[++k]);
    else if (arg("--set"))
      extra.push_back(argv[++k]);
    else if (arg("--csv") || arg("--plot"))
      ++k;
    else {
      std::fprintf(
          stderr,
          "usage: %s [--repeats R] [--cycles C] [--warmup W] [--N list] [--gammas list] [--set K=V]\n",
          argv[0]);
      return 2;
    }
  }
  std::vector<std::pair<double, double>> soft_cost, ed_cost;  // (N, seconds per simulated cycle), first Gamma
  std::string csv_path, plot_dir;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--csv") && k + 1 < argc) csv_path = argv[k + 1];
    if (!std::strcmp(argv[k], "--plot") && k + 1 < argc) plot_dir = argv[k + 1];
  }
  std::printf(
      "| backend | N | Gamma | median rate | min | max | collisions/s | per sphere per cycle | ms per cycle "
      "| "
      "peak RSS so far |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (double N : Ns)
    for (double gamma : gammas) {
      std::vector<std::string> overrides = {"N=" + std::to_string(int(N)), "Gamma=" + std::to_string(gamma),
                                            "average_cycles=" + std::to_string(cycles)};
      overrides.insert(overrides.end(), extra.begin(), extra.end());
      Scene scene = default_scene(overrides);
      // One warm state, reached by the soft backend, shared by every timed run.
      State warm;
      {
        auto b = make_backend("soft", scene, initial_state(scene));
        b->advance_to(warmup / scene.nu);
        warm = b->state();
      }
      std::vector<double> soft_rate, soft_ms, ed_rate, ed_per, ed_collisions, ed_ms;
      for (int r = 0; r < repeats; ++r) {  // alternate the backends so drifts of the machine hit both
        Sample s = measure("soft", scene, warm);
        soft_rate.push_back(s.work * N / s.seconds);
        soft_ms.push_back(1e3 * s.seconds / s.cycles);
        Sample e = measure("ed", scene, warm);
        ed_rate.push_back(e.work / e.seconds);
        ed_per.push_back(e.work / (N * e.cycles));
        ed_collisions.push_back(e.collisions / e.seconds);
        ed_ms.push_back(1e3 * e.seconds / e.cycles);
      }
      auto row = [&](const char* name, const std::vector<double>& rate, const char* unit, double collisions,
                     double per, double ms) {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        char collision_rate[32] = "-";
        if (collisions > 0) std::snprintf(collision_rate, sizeof collision_rate, "%.3g", collisions);
        std::printf("| %s | %.0f | %.2f | %.3g %s | %.3g | %.3g | %s | %s | %.3g | %.0f MiB |\n", name, N,
                    gamma, bench::median(rate), unit, *std::min_element(rate.begin(), rate.end()),
                    *std::max_element(rate.begin(), rate.end()), collision_rate,
                    per > 0 ? (std::to_string(per) + " events").c_str() : "-", ms, usage.ru_maxrss / 1024.0);
        std::fflush(stdout);
      };
      row("soft", soft_rate, "particle-steps/s", 0, 0, bench::median(soft_ms));
      row("ed", ed_rate, "events/s", bench::median(ed_collisions), bench::median(ed_per),
          bench::median(ed_ms));
      if (gamma == gammas.front()) {
        double steps_per_cycle = 1 / (scene.nu * SoftSphereBackend::fitted_time_step(scene));
        soft_cost.push_back({N, N * steps_per_cycle / bench::median(soft_rate)});
        ed_cost.push_back({N, bench::median(ed_per) * N / bench::median(ed_rate)});
      }
    }
  // Cost growth: least-squares slope of log(seconds per cycle) against log(N).
  auto exponent = [](const std::vector<std::pair<double, double>>& c) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = c.size();
    for (auto [x, y] : c)
      sx += std::log(x), sy += std::log(y), sxx += std::log(x) * std::log(x),
          sxy += std::log(x) * std::log(y);
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  };
  if (soft_cost.size() > 1)
    std::printf("cost per simulated cycle grows as N^%.3f (soft) and N^%.3f (event-driven) at Gamma = %.2f\n",
                exponent(soft_cost), exponent(ed_cost), gammas.front());
  if (!csv_path.empty()) {
    std::FILE* f = std::fopen(csv_path.c_str(), "w");
    std::fprintf(f, "N,soft_seconds_per_cycle,ed_seconds_per_cycle\n");
    for (size_t k = 0; k < soft_cost.size(); ++k)
      std::fprintf(f, "%g,%.6g,%.6g\n", soft_cost[k].first, soft_cost[k].second, ed_cost[k].second);
    std::fclose(f);
    if (!plot_dir.empty()) {
      std::string gp = plot_dir + "/bench_cost_growth.gp";
      std::FILE* g = std::fopen(gp.c_str(), "w");
      std::fprintf(
          g,
          "set terminal pngcairo size 900,600 font 'Sans,12'\nset output '%s/bench_cost_growth.png'\n"
          "set datafile separator ','\nset logscale xy\nset xlabel 'N'\nset ylabel 'CPU seconds per "
          "simulated cycle'\n"
          "set key top left\nset title 'Cost growth at the paper''s density, Gamma = %.1f'\n"
          "plot '%s' u 1:2 w lp pt 7 t 'soft (dt = t_c/50)', '%s' u 1:3 w lp pt 5 t 'event-driven', "
          "x*%g dt 2 t 'linear'\n",
          plot_dir.c_str(), gammas.front(), csv_path.c_str(), csv_path.c_str(),
          soft_cost.front().second / soft_cost.front().first);
      std::fclose(g);
      if (std::system(("gnuplot '" + gp + "'").c_str()) != 0) std::fprintf(stderr, "gnuplot failed\n");
    }
  }
  return 0;
}
