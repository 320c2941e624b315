#pragma once
// The hexagonal bond order psi_6 = (1/n) sum exp(6 i theta) over a sphere's horizontal neighbours: one bond's
// term, shared by the layer's hexagonal fraction and the clusters' local order.

namespace shaker {

// Adds exp(6 i theta) of the bond (dx, dy), r2 = dx^2 + dy^2, to (re, im), without the angle:
// z = (dx + i dy) / r, z^2, z^4, then z^6 = z^4 z^2. A bond straight above counts as angle 0 (atan2(0, 0)).
inline void add_psi6_bond(double dx, double dy, double r2, double& re, double& im) {
  if (r2 == 0) {
    re += 1;
    return;
  }
  const double a = dx * dx - dy * dy, b = 2 * dx * dy;  // z^2
  const double e = a * a - b * b, d = 2 * a * b;        // z^4
  const double inv = 1 / (r2 * r2 * r2);
  re += (e * a - d * b) * inv, im += (e * b + d * a) * inv;
}

}  // namespace shaker
