#include "core/sample_watchdog.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"

namespace shaker {

void SampleWatchdog::check(const State& s, double t) const {
  // Without a plate nothing holds the layer up: free fall gains g t, which is no error of the integration.
  const double free_fall = scene.plate ? 0.0 : scene.g * (t - run_start);
  const double speed_limit =
      std::max({1.0, 100 * drive.max_amplitude() * drive.omega(), 10 * initial_speed_bound}) + free_fall;
  const double floor = scene.plate ? drive.plate_height(t) - scene.R : -INFINITY;
  const double limit2 = speed_limit * speed_limit;
  auto passes = [&](int i) {
    const double v2 = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
    return std::abs(v2 + s.x[i] + s.y[i] + s.z[i]) <= DBL_MAX && v2 <= limit2 && s.z[i] >= floor;  // finite
  };
  // A branch-free count first (it vectorises); the loop that names the sphere runs only on a failure.
  int failures = 0;
  for (int i = 0; i < s.size(); ++i) failures += !passes(i);
  if (failures == 0) return;
  for (int i = 0; i < s.size(); ++i) {
    if (passes(i)) continue;
    const double v2 = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
    const bool finite = std::isfinite(v2 + s.x[i] + s.y[i] + s.z[i]);
    std::ostringstream
        msg;  // only on the way out: a stream per sphere per sample costs more than the physics
    msg << std::setprecision(4) << "watchdog: sphere " << i << " at t = " << t << " s ";
    if (!finite)
      msg << "has a non-finite position or velocity; the integration is unstable (soft: lower dt)";
    else if (v2 > limit2)
      msg << "moves at " << std::sqrt(v2) << " m/s, beyond the " << speed_limit
          << " m/s the drive can explain (100 A omega" << (scene.plate ? "" : " plus free fall g t")
          << "); the integration gains energy: lower dt (soft) or "
             "check e <= 1";
    else
      msg << "is below the plate by " << (floor - s.z[i]) / scene.R + 1
          << " R: it passed through the plate; raise Y or lower dt (soft), or report a prediction failure "
             "(ed)";
    throw IntegrityError(msg.str());
  }
}

}  // namespace shaker
