#pragma once
// When a sphere in flight next meets the plate: the gap between its parabola and the plate's motion, and the
// search for the gap's first root (first_root.hpp), which never misses one. The drive's waveform is known
// only through core/drive, so a new waveform needs a new Drive, not a change here.
#include "core/drive.hpp"

namespace shaker {

// Gap between the bottom of a sphere in free flight and the plate, and its rate, at time t: the sphere was at
// height z0 with vertical velocity v0 at its own time t0.
struct FlightPlateGap {
  const Drive& drive;
  double z0, v0, t0, g, R;

  void operator()(double t, double& f, double& df) const {
    double s = t - t0, zp, vp;
    drive.plate_motion(t, zp, vp);
    f = z0 + (v0 - 0.5 * g * s) * s - R - zp;
    df = v0 - g * s - vp;
  }
};

// A lower bound of the flight's next impact from max(now, not_before), with at most one evaluation of the
// plate: the time it comes down to the plate's largest height (closed form), or, inside that band, past the
// first safe step of the root search. max_gap_acceleration as below.
double plate_band_entry(const FlightPlateGap& gap, double now, double not_before,
                        double max_gap_acceleration);

// The earliest impact of the flight on the plate in [max(now, not_before), horizon), or +inf.
// max_gap_acceleration bounds |f''| (g plus the plate's largest acceleration); contacts resolve to 1e-9 R.
double next_plate_impact(const FlightPlateGap& gap, double now, double not_before, double horizon,
                         double max_gap_acceleration);
// The same search from band_entry = plate_band_entry(gap, now, not_before, ...), for a caller that has it.
double next_plate_impact_from(const FlightPlateGap& gap, double band_entry, double horizon,
                              double max_gap_acceleration);

}  // namespace shaker
