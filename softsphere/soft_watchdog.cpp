#include "softsphere/soft_watchdog.hpp"

#include <cmath>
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
  if (partner < 0)
    msg << "; here the plate moves at up to A omega = " << drive.amplitude(t) * drive.omega()
        << " m/s (Gamma = " << drive.gamma(t) << " at nu = " << drive.omega() / (2 * M_PI)
        << " Hz): a lower Gamma, as a sweep's --gammas starting lower, keeps the impacts slower";
  return msg.str();
}

}  // namespace shaker
