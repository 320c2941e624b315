#include "softsphere/soft_watchdog.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace shaker {

std::string overlap_watchdog_message(double overlap_R, int particle, int partner, double t, double limit_R,
                                     const Drive& drive) {
  std::ostringstream msg;
  msg << "soft-sphere watchdog: overlap " << overlap_R << " R of sphere " << particle;
  if (partner >= 0)
    msg << " with sphere " << partner;
  else
    msg << " with the plate";
  msg << " at t = " << t << " s exceeds " << limit_R
      << " R: the impact is too fast for Y (raise Y) or the time step too long (lower dt)";
  if (partner < 0 && drive.amplitude(t) * drive.omega() > 0)  // a still plate: no speed to name
    msg << "; here the plate moves at up to A omega = " << drive.amplitude(t) * drive.omega()
        << " m/s (Gamma = " << drive.gamma(t) << " at nu = " << drive.omega() / (2 * M_PI)
        << " Hz): a lower Gamma, as a sweep's --gammas starting lower, keeps the impacts slower";
  return msg.str();
}

double fast_plate_overlap_forecast_R(const Scene& scene, double gamma_max) {
  return kFastestImpactOverPlateSpeed * gamma_max * scene.g / scene.omega() / std::sqrt(scene.Y) / scene.R;
}

std::optional<std::string> fast_plate_warning(const Scene& scene, double gamma_max) {
  const double plate_speed = gamma_max * scene.g / scene.omega();
  const double forecast_R = fast_plate_overlap_forecast_R(scene, gamma_max);
  if (forecast_R < kForecastWarningR) return std::nullopt;
  std::ostringstream msg;
  msg << std::setprecision(3);  // a forecast, not a measurement
  msg << "at Gamma = " << gamma_max << " and nu = " << scene.nu
      << " Hz the plate moves at up to A omega = " << plate_speed << " m/s; the gas's fastest impacts, about "
      << kFastestImpactOverPlateSpeed << " times that, overlap by about " << forecast_R
      << " R, near or past the soft watchdog's " << kMaxOverlapFraction
      << " R, so the run will likely stop; start lower (Gamma or --gammas below "
      << gamma_max * kForecastWarningR / forecast_R << "), or raise Y";
  return msg.str();
}

}  // namespace shaker
