#pragma once
// The axes of a phase diagram: which scene keys vary and over which values (shaker phase-diagram --vary
// KEY=LIST, at most two; by default the paper's closing proposal, rho and nu). Every refusal names the option
// and says what is allowed, before any work starts.
#include <string>
#include <vector>

namespace shaker {

struct GridAxis {
  std::string key;
  std::vector<double> values;  // distinct, in the order given
};

// vary: the --vary arguments (empty: rho and nu from rho_list and nu_list).
std::vector<GridAxis> phase_grid_axes(const std::vector<std::string>& vary, const std::string& rho_list,
                                      const std::string& nu_list);

// The key as a physicist writes it (rho: ρ, gamma_s: γ_s; others as they are).
std::string axis_symbol(const std::string& key);
// An axis title for the figure: the key with its meaning and unit from `shaker keys`.
std::string axis_title(const std::string& key);

}  // namespace shaker
