#pragma once
// Hard spheres cannot overlap, but a state written by the soft backend carries the overlaps of its
// contacts (up to its watchdog's 0.5 R). Before the event-driven backend starts from such a state it moves
// the spheres apart by the smallest means at hand: each overlapping pair is pushed apart symmetrically
// along its centre line to contact, and a sphere below the plate is lifted onto it, repeated
// (Gauss-Seidel) until no pair overlaps by more than 1e-10 of the contact distance. A compressed cluster
// relaxes slowly (its overlaps spread out sweep by sweep), hence the generous budget. Velocities are left
// alone. What it did is counted in summary.json.
#include <vector>

namespace shaker {

struct OverlapProjection {
  long long pair_pushes = 0;    // pair separations applied (over all sweeps)
  long long plate_lifts = 0;    // spheres lifted onto the plate
  double max_displacement = 0;  // m, the largest distance any sphere moved
  int sweeps = 0;               // Gauss-Seidel sweeps until nothing overlapped
  bool resolved = true;
};

// x, y wrapped into [0, box); plate_height the plate's height now (or -infinity without a plate).
OverlapProjection project_overlaps(std::vector<double>& x, std::vector<double>& y, std::vector<double>& z,
                                   double box, double R, double plate_height, int max_sweeps = 100000);

}  // namespace shaker
