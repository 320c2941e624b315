// The energy balance along the stiffness sweep, both backends: for each stiffness scale s and soft step
// t_c/f, a small layer is warmed for some cycles, then audited over more (softsphere/energy_audit.hpp), and
// the matched hard spheres (match = soft) run from the same warm state with their exact ledger
// (eventdriven/ed_energy.cpp). Per cycle: the plate's work, the soft residual relative to it, the
// event-driven residual (rounding only) and what its remedies add.
//   shaker_bench_energy_balance [--gammas 2,0.7] [--scales 1,4,16] [--fractions 50,200] [--N 60]
//                               [--warmup 20] [--cycles 5]
// Prints a markdown table (bench/results/energy_balance.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "core/initial_state.hpp"
#include "core/scene.hpp"
#include "eventdriven/ed_backend.hpp"
#include "softsphere/energy_audit.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;

int main(int argc, char** argv) {
  std::vector<double> gammas = {2, 0.7}, scales = {1, 4, 16}, fractions = {50, 200};
  int N = 60;
  double warmup = 20, cycles = 5;
  for (int k = 1; k < argc; ++k) {
    auto is = [&](const char* name) { return std::strcmp(argv[k], name) == 0 && k + 1 < argc; };
    if (is("--gammas"))
      gammas = bench::number_list(argv[++k]);
    else if (is("--scales"))
      scales = bench::number_list(argv[++k]);
    else if (is("--fractions"))
      fractions = bench::number_list(argv[++k]);
    else if (is("--N"))
      N = std::atoi(argv[++k]);
    else if (is("--warmup"))
      warmup = std::atof(argv[++k]);
    else if (is("--cycles"))
      cycles = std::atof(argv[++k]);
    else {
      std::fprintf(stderr,
                   "usage: %s [--gammas list] [--scales list] [--fractions list] [--N n] [--warmup C] "
                   "[--cycles C]\n",
                   argv[0]);
      return 2;
    }
  }
  std::printf(
      "| Gamma | s | soft dt | plate work per cycle [J] | soft residual / work | event-driven residual / "
      "work "
      "| event-driven remedies / work |\n| --- | --- | --- | --- | --- | --- | --- |\n");
  for (double gamma : gammas)
    for (double s : scales)
      for (double f : fractions) {
        const std::vector<std::string> keys = {"N=" + std::to_string(N), "Gamma=" + exact_value(gamma),
                                               "stiffness_scale=" + exact_value(s),
                                               "dt_fraction=" + exact_value(f)};
        const Scene soft_scene = default_scene(keys);
        SoftSphereBackend soft(soft_scene, initial_state(soft_scene));
        soft.advance_to(warmup / soft_scene.nu);
        const State warm = soft.state();
        SoftEnergyAudit audit(soft_scene, soft);
        audit.advance_to(warm.time + cycles / soft_scene.nu);
        const EnergyAccount& a = audit.account();

        std::vector<std::string> hard_keys = keys;
        hard_keys.push_back("match=soft");
        const Scene hard_scene = default_scene(hard_keys);
        EventDrivenBackend hard(hard_scene, warm);
        const Measures before = hard.diagnostics();
        hard.advance_to(warm.time + cycles / hard_scene.nu);
        const Measures after = hard.diagnostics();
        const double hard_work = after.at("energy_injected_J") - before.at("energy_injected_J");
        const double hard_residual = after.at("energy_balance_error_J") - before.at("energy_balance_error_J");
        const double hard_remedies = after.at("energy_remedies_J") - before.at("energy_remedies_J");
        std::printf("| %g | %g | t_c/%g | %.4g | %+.2e | %+.1e | %+.2e |\n", gamma, s, f,
                    a.plate_work / cycles, a.residual() / a.plate_work, hard_residual / hard_work,
                    hard_remedies / hard_work);
        std::fflush(stdout);
      }
  return 0;
}
