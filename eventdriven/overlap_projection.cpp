#include "eventdriven/overlap_projection.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/cell_grid.hpp"

namespace shaker {

OverlapProjection project_overlaps(std::vector<double>& x, std::vector<double>& y, std::vector<double>& z,
                                   double box, double R, double plate_height, int max_sweeps) {
  OverlapProjection result;
  const int n = static_cast<int>(x.size());
  const std::vector<double> x0 = x, y0 = y, z0 = z;
  // Pushed to a hair beyond contact; a pair closer than a hair inside contact (or a sphere a hair below the
  // plate) counts as overlapping. The event-driven backend resolves contacts to 1e-9 of the contact distance,
  // so what is left is below that; without the hair, a pair pushed into the plate and lifted again would
  // trade ever smaller moves forever.
  const double contact = 2 * R * (1 + 1e-10), overlapping = 2 * R * (1 - 1e-10);
  CellGrid grid(box, 2 * R);
  for (result.sweeps = 0; result.sweeps < max_sweeps; ++result.sweeps) {
    bool moved = false;
    for (int i = 0; i < n; ++i)
      if (z[i] - R < plate_height - 1e-10 * R) z[i] = plate_height + R, ++result.plate_lifts, moved = true;
    grid.bin(x.data(), y.data(), n);
    for (int i = 0; i < n; ++i)
      grid.for_each_in_block(grid.cell_of(x[i], y[i]), [&](int j) {
        if (j <= i) return;
        double rx = minimum_image(x[j] - x[i], box), ry = minimum_image(y[j] - y[i], box), rz = z[j] - z[i];
        const double d = std::sqrt(rx * rx + ry * ry + rz * rz);
        if (d >= overlapping) return;
        // Coincident centres have no centre line: part them horizontally.
        if (d == 0) rx = 1, ry = 0, rz = 0;
        const double scale = 0.5 * (contact - d) / (d > 0 ? d : 1.0);
        x[i] = wrap_periodic(x[i] - scale * rx, box), y[i] = wrap_periodic(y[i] - scale * ry, box);
        x[j] = wrap_periodic(x[j] + scale * rx, box), y[j] = wrap_periodic(y[j] + scale * ry, box);
        z[i] -= scale * rz, z[j] += scale * rz;
        ++result.pair_pushes, moved = true;
      });
    if (!moved) break;
  }
  for (int i = 0; i < n; ++i) {
    const double dx = minimum_image(x[i] - x0[i], box), dy = minimum_image(y[i] - y0[i], box),
                 dz = z[i] - z0[i];
    result.max_displacement = std::max(result.max_displacement, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  result.resolved = result.sweeps < max_sweeps;
  return result;
}

}  // namespace shaker
