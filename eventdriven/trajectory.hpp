#pragma once
// How a hard sphere moves between events: free flight (linear horizontally, a parabola vertically, constant
// spin) or, resting, with the plate (z = z_p(t) + R; core/drive). Each sphere carries its own time t0, and
// these give its state a time s = t - t0 later.
namespace shaker {

inline double flight_height(double z0, double vz0, double s, double g) {
  return z0 + (vz0 - 0.5 * g * s) * s;
}
inline double flight_vertical_velocity(double vz0, double s, double g) {
  return vz0 - g * s;
}
// The exact integral of vz^2 over the flight's first s seconds, m^2/s.
inline double flight_vz2_integral(double vz0, double s, double g) {
  return vz0 * vz0 * s - vz0 * g * s * s + g * g * s * s * s / 3;
}

}  // namespace shaker
