#pragma once
// What the soft engine's overlap watchdog says when it stops a run: which contact, how deep, and what to
// change; on the plate, the drive's speed too: a strongly driven gas at a low frequency is the usual
// cause of it.
#include <optional>
#include <string>

#include "core/drive.hpp"
#include "core/scene.hpp"

namespace shaker {

// The overlap, in R, past which a run stops: so deep an overlap means the time step or the stiffness is
// wrong for the impact speeds.
constexpr double kMaxOverlapFraction = 0.5;

// The paper's gas at Gamma = 6 (N = 2000, 200 cycles, nu = 70 and 90 Hz) reached a deepest overlap of
// kFastestImpactOverPlateSpeed A omega / sqrt(Y): its fastest impacts are six times the plate's speed. Runs
// forecast at 0.46 R (65 Hz) stopped on the watchdog, at 0.43 R (70 Hz) did not: a warning from 0.45 R.
constexpr double kFastestImpactOverPlateSpeed = 6.0;
constexpr double kForecastWarningR = 0.9 * kMaxOverlapFraction;

// That forecast, in R.
double fast_plate_overlap_forecast_R(const Scene& scene, double gamma_max);
// A warning, before any work, when that forecast at the largest Gamma the command runs (gamma_max) reaches
// the watchdog's limit: a strongly driven gas at a low frequency then stops at its first point.
std::optional<std::string> fast_plate_warning(const Scene& scene, double gamma_max);

// overlap_R: the deepest overlap in R; partner < 0 for the plate; limit_R: the watchdog's limit in R.
std::string overlap_watchdog_message(double overlap_R, int particle, int partner, double t, double limit_R,
                                     const Drive& drive);

}  // namespace shaker
