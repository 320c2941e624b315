#include "eventdriven/plate_prediction.hpp"

#include <algorithm>
#include <cmath>

#include "eventdriven/first_root.hpp"

namespace shaker {

double plate_band_entry(const FlightPlateGap& gap, double now, double not_before,
                        double max_gap_acceleration) {
  const double g = gap.g, z0 = gap.z0, v0 = gap.v0, t0 = gap.t0, top = gap.drive.max_amplitude();
  const double M = max_gap_acceleration, tol = 1e-9 * gap.R;
  // The bottom of the sphere above the plate's largest height (closed form), at time t.
  auto above = [&](double t) { return z0 + (v0 - 0.5 * g * (t - t0)) * (t - t0) - gap.R - top; };
  // The plate never rises above its largest amplitude: skip the flight above that height in closed form,
  // from t to where the parabola comes back down to it.
  auto reentry = [&](double t) {
    const double h = above(t), v = v0 - g * (t - t0);
    return t + (v + std::sqrt(v * v + 2 * g * h)) / g * (1 - 1e-12);
  };
  double start = now;
  if (above(now) > 0) {
    start = reentry(now);
  } else {
    // Inside the plate's band: f(now + s) >= f + f' s - M s^2 / 2 keeps the gap open for the safe step s of
    // first_root (or f' / M when touching and separating, as after a bounce). A flight that is then above
    // the band is clear until it comes back down.
    double f, df;
    gap(now, f, df);
    if (f <= tol && df <= 0) return std::max(now, not_before);  // touching and approaching: now
    const double s = f <= tol ? df / M : (df + std::sqrt(df * df + 2 * M * f)) / M * (1 - 1e-12);
    start = now + s;
    if (above(start) > 0) start = reentry(start);
  }
  return std::max(start, not_before);
}

double next_plate_impact(const FlightPlateGap& gap, double now, double not_before, double horizon,
                         double max_gap_acceleration) {
  return next_plate_impact_from(gap, plate_band_entry(gap, now, not_before, max_gap_acceleration), horizon,
                                max_gap_acceleration);
}

double next_plate_impact_from(const FlightPlateGap& gap, double band_entry, double horizon,
                              double max_gap_acceleration) {
  const double tol = 1e-9 * gap.R;
  double start = band_entry;
  if (start >= horizon) return INFINITY;
  double f, df;
  gap(start, f, df);
  if (f <= tol) {
    if (df <= 0) return start;           // touching and approaching (or tangent): collide now
    start += df / max_gap_acceleration;  // f(start + s) >= df s - M s^2/2 > 0 for s <= df / M
    gap(start, f, df);
  }
  RootSearch r = first_root_from(gap, start, f, df, horizon, max_gap_acceleration, tol);
  return r.found ? r.time : INFINITY;
}

}  // namespace shaker
