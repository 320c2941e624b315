// The event-driven backend's energy ledger (ed_backend.hpp): where the layer's energy comes from and goes.
// Flights conserve kinetic plus gravitational energy exactly, so every change happens at an event and is
// booked there: the plate's work, the collision rules' losses, the remedies' additions. The balance
//   E(t) - E(0) = plate work - pair loss - plate loss + remedies
// then holds to rounding, and its residual (diagnostics' energy_balance_error_J) tests the bookkeeping and
// every rule that changes a velocity.
#include <cmath>

#include "eventdriven/collision_rules.hpp"
#include "eventdriven/ed_backend.hpp"
#include "eventdriven/trajectory.hpp"

namespace shaker {

double EventDrivenBackend::sphere_energy(int i) const {
  const SphereVelocity s{{vx_[i], vy_[i], vz_[i]}, {wx_[i], wy_[i], wz_[i]}};
  return kinetic_energy(s, R_) + g_ * z_[i];
}

double EventDrivenBackend::total_energy_now() const {
  double total = 0;
  for (int i = 0; i < n_; ++i) {
    double x, y, z, vz;
    position_at(i, now_, x, y, z, vz);
    const SphereVelocity s{{vx_[i], vy_[i], vz}, {wx_[i], wy_[i], wz_[i]}};
    total += kinetic_energy(s, R_) + g_ * z;
  }
  return total;
}

double EventDrivenBackend::pending_rest_work() const {
  double work = 0, zp = 0, vp = 0;
  if (scene_.plate) plate_at(now_, zp, vp);
  for (int i = 0; i < n_; ++i)
    if (resting_[i]) work += 0.5 * vp * vp + g_ * (zp + R_) - (0.5 * vz_[i] * vz_[i] + g_ * z_[i]);
  return work;
}

void EventDrivenBackend::add_energy_diagnostics(Measures& out) const {
  const double m = scene_.m, injected = energy_.plate_work + pending_rest_work();
  const double dissipated = energy_.pair_loss + energy_.plate_loss;
  const double change = total_energy_now() - energy_.initial;
  out["energy_injected_J"] = m * injected;
  out["energy_dissipated_pair_J"] = m * energy_.pair_loss;
  out["energy_dissipated_plate_J"] = m * energy_.plate_loss;
  out["energy_remedies_J"] = m * energy_.remedy_gain;
  out["energy_change_J"] = m * change;
  out["energy_balance_error_J"] = m * (change - injected + dissipated - energy_.remedy_gain);
}

}  // namespace shaker
