#pragma once
// The viscous tangential force of a soft contact, shared by the laws (linear_spring_dashpot.hpp,
// viscoelastic_hertz.hpp): -gs times the contact point's slip, capped by Coulomb at mu |fn| when the scene
// sets mu, and the torque it gives. Per unit mass of one sphere; gs is gamma_s times the cell's share of
// contact.
#include "softsphere/contact_law.hpp"

namespace shaker {

// A pair: n the unit vector from i to j, (ux, uy, uz) = v_i - v_j, (ox, oy, oz) = w_i + w_j; adds the force
// on i to f and sets the torque both spheres get.
template <bool kSpinSlip, bool kCoulomb>
inline void add_pair_tangential(PairContactForce& f, double nx, double ny, double nz, double ux, double uy,
                                double uz, double ox, double oy, double oz, double lever, double gs,
                                double fn, double mu, double R) {
  double sx = ux, sy = uy, sz = uz;
  if constexpr (kSpinSlip) {
    // + lever (w_i + w_j) x n: the slip of the contact point
    sx += lever * (oy * nz - oz * ny);
    sy += lever * (oz * nx - ox * nz);
    sz += lever * (ox * ny - oy * nx);
  }
  double sn = sx * nx + sy * ny + sz * nz;
  double ftx = -gs * (sx - sn * nx), fty = -gs * (sy - sn * ny), ftz = -gs * (sz - sn * nz);
  if constexpr (kCoulomb) {
    const double k = coulomb_scale(ftx * ftx + fty * fty + ftz * ftz, fn, mu);
    ftx *= k, fty *= k, ftz *= k;
  }
  f.fx += ftx, f.fy += fty, f.fz += ftz;
  // Both spheres get the torque (lever n) x F_t(i) / I.
  const double gain = 2.5 / (R * R) * lever;
  f.tx = gain * (ny * ftz - nz * fty);
  f.ty = gain * (nz * ftx - nx * ftz);
  f.tz = gain * (nx * fty - ny * ftx);
}

// The plate: (vx, vy) and (wx, wy) the sphere's horizontal velocity and spin; sets f's tangential force and
// angular acceleration. Branch-free, for the vectorised plate loop.
template <bool kSpinSlip, bool kCoulomb>
inline void add_plate_tangential(PlateContactForce& f, double vx, double vy, double wx, double wy,
                                 double lever, double gs, double fn, double mu, double R) {
  double ux = vx, uy = vy;
  if constexpr (kSpinSlip) ux -= lever * wy, uy += lever * wx;
  double ftx = -gs * ux, fty = -gs * uy;
  if constexpr (kCoulomb) {
    const double k = coulomb_scale(ftx * ftx + fty * fty, fn, mu);
    ftx *= k, fty *= k;
  }
  f.fx = ftx, f.fy = fty;
  const double gain = 2.5 * lever / (R * R);  // m lever / I for the torque (-lever z) x F_t
  f.bx = gain * fty, f.by = -gain * ftx;
}

}  // namespace shaker
