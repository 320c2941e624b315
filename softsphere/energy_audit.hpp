#pragma once
// The energy balance of a soft-sphere run, measured from outside the engine: the backend is stepped one
// step at a time and, at every step, the state's kinetic, gravitational and elastic energy (1/2 m Y delta^2
// per contact) and the contacts' powers are computed again by brute force over all pairs, with the law's
// pointwise evaluators. The plate's work (m F_z v_plate) and the dissipation (what the contacts take from
// the spheres less what they store) are integrated by the trapezoid rule, a contact's first and last step by
// the fraction of the step it is in contact, so the quadrature is second order in dt. The residual
//   E(t) - E(0) - plate work + dissipation
// is then the integrator's energy error. O(N^2) a step: for tests and benchmarks of small layers.
#include <vector>

#include "core/backend.hpp"
#include "core/drive.hpp"
#include "core/scene.hpp"

namespace shaker {

struct EnergyAccount {
  double energy = 0;      // J: kinetic (translation and spin), gravitational and elastic, now
  double initial = 0;     // J, at the audit's start
  double plate_work = 0;  // J, since the start
  double dissipated = 0;  // J, since the start
  double residual() const { return energy - initial - plate_work + dissipated; }
};

class SoftEnergyAudit {
 public:
  // `backend` is a soft backend built for `scene`, at its start or anywhere.
  SoftEnergyAudit(const Scene& scene, Backend& backend);
  // Steps the backend to t (on its step grid), auditing every step.
  void advance_to(double t);
  const EnergyAccount& account() const { return account_; }

 private:
  struct Contacts {
    std::vector<double> overlap;  // per pair (i < j, row by row) then per sphere on the plate, m
    std::vector<double> work;     // the plate's power, W (plate entries only)
    std::vector<double> loss;     // the dissipated power, W
  };
  void measure(Contacts& into, double& energy);

  const Scene& scene_;
  Backend& backend_;
  Drive drive_;
  double step_;
  Contacts last_, now_;  // the previous step's contacts and this one's
  EnergyAccount account_;
};

}  // namespace shaker
