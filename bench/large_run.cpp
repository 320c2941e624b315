// One large soft-sphere run on threads: particle-steps per second (total and per core) and memory per sphere
// from N = 2·10^3 to 10^6 at the paper's density, and the speed-up of T threads over one, as medians of
// repeated runs that alternate the thread counts within this invocation (so drifts of the machine hit all).
//   shaker_bench_large [--N 2000,20000,200000,1000000] [--threads 1,2] [--repeats 3] [--steps 400]
//                      [--warmup 2] [--set K=V] [--csv FILE] [--plot DIR]
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "core/initial_state.hpp"
#include "core/scene.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;

namespace {

double resident_mib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> Ns = {2000, 20000, 200000, 1000000}, thread_counts = {1, 2};
  int repeats = 3;
  double steps = 400;  // timed steps per repeat (0.4 cycles at the paper's step)
  double warmup = 2;   // cycles before timing: the flat initial layer has a denser list than the gas
  std::vector<std::string> extra;
  std::string csv_path, plot_dir;
  for (int k = 1; k < argc; ++k) {
    auto arg = [&](const char* name) { return std::strcmp(argv[k], name) == 0 && k + 1 < argc; };
    if (arg("--N"))
      Ns = bench::number_list(argv[++k]);
    else if (arg("--threads"))
      thread_counts = bench::number_list(argv[++k]);
    else if (arg("--repeats"))
      repeats = std::atoi(argv[++k]);
    else if (arg("--steps"))
      steps = std::atof(argv[++k]);
    else if (arg("--warmup"))
      warmup = std::atof(argv[++k]);
    else if (arg("--set"))
      extra.push_back(argv[++k]);
    else if (arg("--csv"))
      csv_path = argv[++k];
    else if (arg("--plot"))
      plot_dir = argv[++k];
    else {
      std::fprintf(stderr,
                   "usage: %s [--N list] [--threads list] [--repeats R] [--steps S] [--warmup C] [--set K=V] "
                   "[--csv FILE] "
                   "[--plot DIR]\n",
                   argv[0]);
      return 2;
    }
  }
  std::printf(
      "| N | threads | median particle-steps/s | per core | speed-up over 1 thread | min | max | "
      "steps per list rebuild | memory | bytes per sphere |\n|---|---|---|---|---|---|---|---|---|---|\n");
  std::FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (csv) std::fprintf(csv, "N,threads,particle_steps_per_second,speedup,bytes_per_sphere\n");
  for (double N : Ns) {
    std::vector<std::string> overrides = {"N=" + std::to_string(static_cast<long long>(N)), "Gamma=2"};
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    Scene scene = default_scene(overrides);
    const double before = resident_mib();
    SoftSphereBackend b(scene, initial_state(scene));
    // Warm-up on all threads: the flat seeded layer becomes the gas that is then timed.
    b.set_threads(static_cast<int>(*std::max_element(thread_counts.begin(), thread_counts.end())));
    b.advance_to(b.time() + warmup / scene.nu);
    std::vector<std::vector<double>> rates(thread_counts.size());
    const double steps0 = b.counters()["steps"], rebuilds0 = b.counters()["neighbour_rebuilds"];
    for (int r = 0; r < repeats; ++r)
      for (size_t k = 0; k < thread_counts.size(); ++k) {
        b.set_threads(static_cast<int>(thread_counts[k]));
        double s0 = b.counters()["steps"];
        auto start = std::chrono::steady_clock::now();
        b.advance_to(b.time() + steps * b.time_step());
        double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        rates[k].push_back((b.counters()["steps"] - s0) * N / seconds);
      }
    // What the running backend holds (state, lists, buffers), after many list builds: a buffer that only a
    // rebuild touches is not resident right after construction.
    const double memory = resident_mib() - before;
    const double base = bench::median(rates[0]);
    const double steps_per_rebuild =
        (b.counters()["steps"] - steps0) / std::max(1.0, b.counters()["neighbour_rebuilds"] - rebuilds0);
    for (size_t k = 0; k < thread_counts.size(); ++k) {
      double m = bench::median(rates[k]);
      std::printf("| %.0f | %.0f | %.3g | %.3g | %.2f | %.3g | %.3g | %.1f | %.0f MiB | %.0f |\n", N,
                  thread_counts[k], m, m / thread_counts[k], m / base,
                  *std::min_element(rates[k].begin(), rates[k].end()),
                  *std::max_element(rates[k].begin(), rates[k].end()), steps_per_rebuild, memory,
                  memory * (1 << 20) / N);
      if (csv)
        std::fprintf(csv, "%.0f,%.0f,%.6g,%.4f,%.1f\n", N, thread_counts[k], m, m / base,
                     memory * (1 << 20) / N);
      std::fflush(stdout);
    }
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak resident memory of the whole benchmark: %.0f MiB\n", usage.ru_maxrss / 1024.0);
  if (csv) std::fclose(csv);
  if (csv && !plot_dir.empty()) {
    std::string gp = plot_dir + "/bench_large_run.gp";
    std::FILE* g = std::fopen(gp.c_str(), "w");
    std::fprintf(
        g,
        "set terminal pngcairo size 900,600 font 'Sans,12'\nset output '%s/bench_large_run.png'\n"
        "set datafile separator ','\nset logscale x\nset xlabel 'N'\n"
        "set ylabel 'particle-steps per second'\nset key top right\n"
        "set title 'One soft-sphere run on threads, paper density, Gamma = 2'\n"
        "plot for [t in '%s'] sprintf(\"< awk -F, '$2 == %%s' %s\", t) u 1:3 w lp pt 7 lw 2 t sprintf('%%s "
        "thread(s)', t)\n",
        plot_dir.c_str(),
        [&] {
          std::string list;
          for (double t : thread_counts) list += std::to_string(static_cast<int>(t)) + " ";
          return list;
        }()
            .c_str(),
        csv_path.c_str());
    std::fclose(g);
    if (std::system(("gnuplot '" + gp + "'").c_str()) != 0) std::fprintf(stderr, "gnuplot failed\n");
  }
  return 0;
}
