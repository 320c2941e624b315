#pragma once
// The paper's ramp inside shaker reproduce: Gamma_c from the ramps A/A0 = 1 - t/tau at each rate against
// the quasi-static sweeps, by two markers (the linear fit and the collapse point), and the figure of T_H
// through the transition at each rate.
#include <string>
#include <vector>

#include "apps/reproduce_claims.hpp"

namespace shaker {

// Copies each ramp's seed-1 table under data/ (plots/ramp_BACKEND_tauTAU.csv), appends ramp_tau.png's
// gnuplot commands to `script` and returns the section. outcomes[k] belongs to plan.sweeps[k].
std::string ramp_section(const ClaimsPlan& plan, const std::vector<SweepOutcome>& outcomes,
                         const QuasiStatic& quasi, const std::string& data, const std::string& figures,
                         std::string& script);

}  // namespace shaker
