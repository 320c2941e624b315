#pragma once
// The paper's contact law as two evaluators, pair and plate, sharing one parameter set: a linear spring
// Y delta and a normal dashpot gamma_n on the approach speed, a viscous tangential force gamma_s on the slip,
// all per unit mass of one sphere. core/spring_dashpot.hpp has the law's closed forms (restitution, contact
// time); the loops in soft_backend.cpp gather positions and predicted velocities and hand them here, so the
// law never sees an array, the neighbour list or the integrator.
//
// Template flags are the physics a scene switches off (rotation when gamma_s = 0, clipping of the
// attractive end of a contact, spin in the slip); they are compile-time so that the hot loops carry no
// branches for them.
#include <cmath>

#include "core/scene.hpp"

namespace shaker {

struct ContactParameters {
  double R, Y, gamma_n, gamma_s;
  // Tangential lever = base + scale * (distance from the centre to the contact point): (0, 1) to the
  // contact point, (R, 0) for lever_arm = radius (LAMMPS' choice).
  double lever_base, lever_scale;

  static ContactParameters of(const Scene& s) {
    const bool radius = s.lever_arm == LeverArm::radius;
    return {s.R, s.Y, s.gamma_n, s.gamma_s, radius ? s.R : 0.0, radius ? 0.0 : 1.0};
  }
};

// Force on sphere i per unit mass (on j it is the opposite) and the angular acceleration both spheres get.
struct PairContactForce {
  double fx, fy, fz, tx, ty, tz, overlap;
};

template <bool kRotation, bool kClip, bool kSpinSlip>
struct PairContactLaw {
  ContactParameters p;

  bool touches(double d2) const { return d2 < 4 * p.R * p.R; }

  // r from i to j with |r|^2 = d2 (touching); u = v_i - v_j; omega_sum = w_i + w_j (used with kSpinSlip).
  PairContactForce operator()(double rx, double ry, double rz, double d2, double ux, double uy, double uz,
                              double ox, double oy, double oz) const {
    PairContactForce f;
    double d = std::sqrt(d2), inv = 1.0 / d;
    double nx = rx * inv, ny = ry * inv, nz = rz * inv;
    f.overlap = 2 * p.R - d;
    double approach = ux * nx + uy * ny + uz * nz;
    double fn = p.Y * f.overlap + p.gamma_n * approach;  // along -n on i
    if constexpr (kClip) fn = fn > 0 ? fn : 0.0;
    f.fx = -fn * nx, f.fy = -fn * ny, f.fz = -fn * nz;
    f.tx = f.ty = f.tz = 0;
    if constexpr (kRotation) {
      // With the lever d/2 to the contact point the torques conserve angular momentum exactly; with R they
      // do not, by overlap x F_t.
      const double lever = p.lever_base + p.lever_scale * (0.5 * d);
      double sx = ux, sy = uy, sz = uz;
      if constexpr (kSpinSlip) {
        // + lever (w_i + w_j) x n: the slip of the contact point
        sx += lever * (oy * nz - oz * ny);
        sy += lever * (oz * nx - ox * nz);
        sz += lever * (ox * ny - oy * nx);
      }
      double sn = sx * nx + sy * ny + sz * nz;
      double ftx = -p.gamma_s * (sx - sn * nx), fty = -p.gamma_s * (sy - sn * ny),
             ftz = -p.gamma_s * (sz - sn * nz);
      f.fx += ftx, f.fy += fty, f.fz += ftz;
      // Both spheres get the torque (lever n) x F_t(i) / I.
      const double gain = 2.5 / (p.R * p.R) * lever;
      f.tx = gain * (ny * ftz - nz * fty);
      f.ty = gain * (nz * ftx - nx * ftz);
      f.tz = gain * (nx * fty - ny * ftx);
    }
    return f;
  }
};

// The plate's force on a sphere per unit mass, zero when apart; gravity is the caller's.
struct PlateContactForce {
  double fx, fy, fz, bx, by;
  double overlap;  // R - height; positive when touching
  bool touching;
};

template <bool kRotation, bool kClip, bool kSpinSlip>
struct PlateContactLaw {
  ContactParameters p;

  // height = z - z_p of the centre above the plate; closing = v_plate - v_z; (vx, vy) and (wx, wy) the
  // sphere's horizontal velocity and spin (the plate does not move sideways). Branch-free: the particle loop
  // calling it vectorises.
  PlateContactForce operator()(double height, double closing, double vx, double vy, double wx,
                               double wy) const {
    PlateContactForce f;
    f.overlap = p.R - height;
    f.touching = f.overlap > 0;
    double fn = p.Y * f.overlap + p.gamma_n * closing;
    if constexpr (kClip) fn = fn > 0 ? fn : 0.0;
    f.fz = f.touching ? fn : 0.0;
    f.fx = 0, f.fy = 0, f.bx = 0, f.by = 0;
    if constexpr (kRotation) {
      const double lever = p.lever_base + p.lever_scale * height;
      double ux = vx, uy = vy;
      if constexpr (kSpinSlip) ux -= lever * wy, uy += lever * wx;
      double ftx = f.touching ? -p.gamma_s * ux : 0.0, fty = f.touching ? -p.gamma_s * uy : 0.0;
      f.fx = ftx, f.fy = fty;
      const double gain = 2.5 * lever / (p.R * p.R);  // m lever / I for the torque (-lever z) x F_t
      f.bx = gain * fty, f.by = -gain * ftx;
    }
    return f;
  }
};

}  // namespace shaker
