#include "eventdriven/plate_prediction.hpp"

#include <algorithm>
#include <cmath>

#include "eventdriven/first_root.hpp"

namespace shaker {

double next_plate_impact(const FlightPlateGap& gap, double now, double not_before, double horizon,
                         double max_gap_acceleration) {
  const double tol = 1e-9 * gap.R, g = gap.g, z0 = gap.z0, v0 = gap.v0, t0 = gap.t0;
  double start = std::max(now, not_before);
  // The plate never rises above its largest amplitude: skip the flight above that height in closed form.
  double above = z0 + (v0 - 0.5 * g * (now - t0)) * (now - t0) - gap.R - gap.drive.max_amplitude();
  if (above > 0) {
    double v = v0 - g * (now - t0);
    start = std::max(start, now + (v + std::sqrt(v * v + 2 * g * above)) / g * (1 - 1e-12));
  }
  if (start >= horizon) return INFINITY;
  double f, df;
  gap(start, f, df);
  if (f <= tol) {
    if (df <= 0) return start;           // touching and approaching (or tangent): collide now
    start += df / max_gap_acceleration;  // f(start + s) >= df s - M s^2/2 > 0 for s <= df / M
  }
  RootSearch r = first_root(gap, start, horizon, max_gap_acceleration, tol);
  return r.found ? r.time : INFINITY;
}

}  // namespace shaker
