#pragma once
// What the layer's observers (and the per-cycle rows) give a run's summary.
#include <vector>

#include "core/layer_observer.hpp"
#include "core/run.hpp"
#include "core/run_outputs.hpp"

namespace shaker {

// N times the variance of P_0 from cycle to cycle over the averaged rows: the with-plate fraction's
// susceptibility, which peaks where the layer hesitates between gas and collapse. Its error is the spread of
// the same quantity over 5 consecutive blocks of cycles, over sqrt(5) (NaN under 10 averaged cycles).
Estimate with_plate_susceptibility(const std::vector<CycleRow>& rows, int n);

// Fills the summary's layer fields: P_0, slow and hexagonal fractions, the gas energy, E_1, the clusters and
// the MSD, and the susceptibility.
void read_layer(const LayerObserver& layer, const std::vector<CycleRow>& rows, int n, RunSummary& r);

}  // namespace shaker
