#pragma once
// The paper's contact law (a contact law in the sense of contact_law.hpp): a linear spring Y delta and a
// normal dashpot gamma_n on the approach speed, a viscous tangential force gamma_s on the slip, all per unit
// mass of one sphere, for pair and plate alike. core/spring_dashpot.hpp has its closed forms (restitution,
// contact time); the engine's loops gather positions and predicted velocities and hand them here, so the
// law never sees an array, the neighbour list or the integrator.
//
// Second order through contact onset and end. The integrator applies the force at step t_k as the impulse of
// the cell [t_k - h/2, t_k + h/2]. The dashpot and the tangential force jump when a contact opens or closes,
// so the value at t_k is a first-order estimate of that impulse (up to a whole step of dashpot misplaced).
// Each law therefore returns the cell average of the force with the overlap taken linear across the cell:
// delta(t_k + s) = delta + rate s. Inside a contact that is the value at t_k (the midpoint rule); in a cell
// the contact enters or leaves it is the exact integral of that line. half_step = 0 gives the pointwise law.
//
// The template flags are the physics a scene switches off (rotation when gamma_s = 0, clipping of the
// attractive end of a contact, spin in the slip, the Coulomb cap: SoftModel in contact_law.hpp).
//
// The Coulomb cap (mu, as LAMMPS' xmu) scales the cell-averaged tangential force down to mu times the
// magnitude of the cell-averaged normal force, dashpot included. Capping the averages rather than averaging
// the capped force differs only in the cells a contact opens or closes in.
#include <cmath>

#include "core/scene.hpp"
#include "softsphere/contact_law.hpp"
#include "softsphere/viscous_tangential.hpp"

namespace shaker {

struct SpringDashpotParameters {
  double R, Y, gamma_n, gamma_s;
  // Tangential lever = base + scale * (distance from the centre to the contact point): (0, 1) to the
  // contact point, (R, 0) for lever_arm = radius (LAMMPS' choice).
  double lever_base, lever_scale;
  double mu;  // Coulomb coefficient, read with kCoulomb only

  bool tangential() const { return gamma_s > 0; }

  static SpringDashpotParameters of(const Scene& s) {
    const bool radius = s.lever_arm == LeverArm::radius;
    return {s.R, s.Y, s.gamma_n, s.gamma_s, radius ? s.R : 0.0, radius ? 0.0 : 1.0, s.mu};
  }
};

// The cell's share of a contact with overlap `overlap` at the cell's centre, changing at `rate`: the fraction
// of the cell in contact and the mean positive overlap. Branch-free (selects), for the vectorised plate loop.
struct CellShare {
  double in_contact, mean_overlap;
};
inline CellShare cell_share(double overlap, double rate, double half_step) {
  const double reach = std::abs(rate) * half_step, deepest = overlap + reach;
  const bool apart = deepest <= 0, throughout = overlap >= reach;
  // The crossing case has reach > 0; the division is discarded by the selects otherwise.
  const double crossing = deepest / (2 * reach + (reach > 0 ? 0.0 : 1.0));
  const double in_contact = apart ? 0.0 : throughout ? 1.0 : crossing;
  const double mean_overlap = apart ? 0.0 : throughout ? overlap : 0.5 * deepest * crossing;
  return {in_contact, mean_overlap};
}

// The cell average of max(F, 0), F the normal force per unit mass: where the clip engages, the dashpot has
// outrun the spring and F is near zero, so the relative acceleration is too and F runs linearly at Y rate
// through the cell. A cell that also holds onset or end (slow contacts only) is clipped pointwise.
inline double clipped_in_cell(double force, double rate, const CellShare& share, double Y, double half_step) {
  const double positive = Y * cell_share(force / Y, rate, half_step).mean_overlap;
  const double pointwise = force > 0 ? force : 0.0;
  return share.in_contact == 1.0 ? positive : pointwise;
}

template <bool kRotation, bool kClip, bool kSpinSlip, bool kCoulomb = false>
struct PairContactLaw {
  SpringDashpotParameters p;
  double half_step = 0;     // h/2 of the integrator's cell, 0 for the pointwise law
  double reach_square = 0;  // (2R + largest |rate| h/2)^2: pairs beyond it cannot touch within the cell

  static PairContactLaw in_cell(const SpringDashpotParameters& p, double half_step, double reach) {
    return {p, half_step, (2 * p.R + reach) * (2 * p.R + reach)};
  }
  // Pointwise law: touching pairs only.
  static PairContactLaw pointwise(const SpringDashpotParameters& p) { return in_cell(p, 0.0, 0.0); }

  bool may_touch(double d2) const { return d2 < reach_square; }

  // r from i to j with |r|^2 = d2 (may_touch); u = v_i - v_j; omega_sum = w_i + w_j (used with kSpinSlip).
  // All zero when the cell holds no contact.
  PairContactForce operator()(double rx, double ry, double rz, double d2, double ux, double uy, double uz,
                              double ox, double oy, double oz) const {
    PairContactForce f;
    double d = std::sqrt(d2), inv = 1.0 / d;
    double nx = rx * inv, ny = ry * inv, nz = rz * inv;
    f.overlap = 2 * p.R - d;
    double approach = ux * nx + uy * ny + uz * nz;  // the overlap's rate
    const CellShare share = cell_share(f.overlap, approach, half_step);
    double fn = p.Y * share.mean_overlap + p.gamma_n * approach * share.in_contact;  // along -n on i
    if constexpr (kClip) fn = clipped_in_cell(fn, approach, share, p.Y, half_step);
    f.fx = -fn * nx, f.fy = -fn * ny, f.fz = -fn * nz;
    f.tx = f.ty = f.tz = 0;
    if constexpr (kRotation) {
      // With the lever d/2 to the contact point the torques conserve angular momentum exactly; with R they
      // do not, by overlap x F_t.
      const double lever = p.lever_base + p.lever_scale * (0.5 * d);
      add_pair_tangential<kSpinSlip, kCoulomb>(f, nx, ny, nz, ux, uy, uz, ox, oy, oz, lever,
                                               p.gamma_s * share.in_contact, fn, p.mu, p.R);
    }
    return f;
  }
};

template <bool kRotation, bool kClip, bool kSpinSlip, bool kCoulomb = false>
struct PlateContactLaw {
  SpringDashpotParameters p;
  double half_step = 0;  // h/2 of the integrator's cell, 0 for the pointwise law

  // height = z - z_p of the centre above the plate; closing = v_plate - v_z; (vx, vy) and (wx, wy) the
  // sphere's horizontal velocity and spin (the plate does not move sideways). Branch-free: the particle loop
  // calling it vectorises.
  PlateContactForce operator()(double height, double closing, double vx, double vy, double wx,
                               double wy) const {
    PlateContactForce f;
    f.overlap = p.R - height;
    f.touching = f.overlap > 0;
    const CellShare share = cell_share(f.overlap, closing, half_step);
    double fn = p.Y * share.mean_overlap + p.gamma_n * closing * share.in_contact;
    if constexpr (kClip) fn = clipped_in_cell(fn, closing, share, p.Y, half_step);
    f.fz = fn;
    f.fx = 0, f.fy = 0, f.bx = 0, f.by = 0;
    if constexpr (kRotation) {
      const double lever = p.lever_base + p.lever_scale * height;
      add_plate_tangential<kSpinSlip, kCoulomb>(f, vx, vy, wx, wy, lever, p.gamma_s * share.in_contact, fn,
                                                p.mu, p.R);
    }
    return f;
  }
};

// The law as the engine takes it (contact_law.hpp).
struct LinearSpringDashpot {
  using Parameters = SpringDashpotParameters;
  template <class Model>
  using Pair = PairContactLaw<Model::rotation, Model::clip, Model::spin_slip, Model::coulomb>;
  template <class Model>
  using Plate = PlateContactLaw<Model::rotation, Model::clip, Model::spin_slip, Model::coulomb>;
  static bool applies(const Scene& s) { return s.law == ContactLawKind::linear; }
};

}  // namespace shaker
