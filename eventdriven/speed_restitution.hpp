#pragma once
// A restitution that depends on the impact speed, for the event-driven backend under law = hertz: the soft
// Hertz law's normal restitution e(v_n) and viscous tangential restitution beta(v_n), pair or plate, so that
// hard spheres are matched to the soft law at every speed (core/hertz_law.hpp).
//
// The scaled collision depends on a = hertz_A kappa^{2/5} v^{1/5} alone. It is integrated once per process
// (for each clip setting) at 32 values of a per decade over [1e-4, 10] and interpolated by a cubic spline in
// log a of (1 - e)/a and of t_c/tau, which vary slowly; below a = 1e-4 the first-order forms hold
// (1 - e = 1.73017 a, t_c = 3.21807 tau), above 10 (not reached at speeds under 1e4 m/s for the matched law)
// the last tabulated value.
#include <memory>

#include "core/scene.hpp"
#include "core/spring_dashpot.hpp"

namespace shaker {

class SpeedRestitution {
 public:
  SpeedRestitution(const Scene& scene, ContactGeometry geometry);
  // Normal restitution and tangential restitution (-1 smooth) at normal impact speed v >= 0, m/s.
  double normal(double v) const;
  double tangential(double v) const;
  double contact_duration(double v) const;  // s
  // Both restitutions from one look-up, as a collision takes them.
  void at(double v, double& normal, double& tangential) const;

  struct Table;

 private:
  std::shared_ptr<const Table> table_;
  Scene scene_;  // gamma_s and the slip reading, for beta
  ContactGeometry geometry_;
  double kappa_, A_;
};

}  // namespace shaker
