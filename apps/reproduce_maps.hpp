#pragma once
// The paper's two claims as maps inside shaker reproduce: Gamma_c (the linear fit and the collapse point)
// and the clusters below it over each backend's normal and tangential dissipation, the verdicts on both
// claims, and the grid readings that give the paper's 0.763.
#include <string>
#include <vector>

#include "apps/reproduce_claims.hpp"

namespace shaker {

// One map: two scene keys (the second may set a partner key to the same value, as beta_wall follows beta).
struct MapAxes {
  std::string backend, first, second, second_partner;
  std::vector<double> firsts, seconds;
  double frictionless;  // the second axis' value without tangential dissipation
  std::string title, first_symbol, second_symbol, csv;
};
std::vector<MapAxes> map_axes(bool quick);

// Writes plots/BACKEND_map.csv under data/, appends claims_maps.png's gnuplot commands to `script`, returns
// the section, and appends the grid readings near the paper's Gamma_c to `candidates` (table rows).
std::string map_section(const ClaimsPlan& plan, const std::vector<SweepOutcome>& outcomes,
                        const std::string& data, const std::string& figures, std::string& script,
                        std::string& candidates);

}  // namespace shaker
