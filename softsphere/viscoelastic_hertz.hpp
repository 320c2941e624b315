#pragma once
// The viscoelastic Hertz law (a contact law in the sense of contact_law.hpp; its collision's closed forms and
// GSL integration: core/hertz_law.hpp): per unit mass of one sphere, pair and plate alike,
//     F_n = hertz_K (delta^{3/2} + (3/2) hertz_A delta^{1/2} d(delta)/dt)        (Kuwabara and Kono)
// and the linear law's viscous tangential force gamma_s on the slip (viscous_tangential.hpp). The
// restitution then rises to 1 as the impact speed falls, as 1 - e ~ v^{1/5}.
//
// Second order through onset and end, as the linear law: the force is the cell average over
// [t - h/2, t + h/2] with the overlap linear across the cell, delta + rate s; with that line the average
// has a closed form.
#include <algorithm>
#include <cmath>

#include "core/scene.hpp"
#include "softsphere/contact_law.hpp"
#include "softsphere/viscous_tangential.hpp"

namespace shaker {

struct HertzParameters {
  double R, K, A, gamma_s;
  double lever_base, lever_scale;  // as SpringDashpotParameters
  double mu;

  bool tangential() const { return gamma_s > 0; }

  static HertzParameters of(const Scene& s) {
    const bool radius = s.lever_arm == LeverArm::radius;
    return {s.R, s.hertz_K, s.hertz_A, s.gamma_s, radius ? s.R : 0.0, radius ? 0.0 : 1.0, s.mu};
  }
};

// The cell's share of contact and the cell average of F_n / hertz_K = delta^{1/2} (delta + c), c = (3/2) A
// rate, the overlap `overlap` at the cell's centre changing at `rate`. With kClip the force's positive part:
// where delta + c < 0 (the dashpot outruns the spring as the spheres part) the force is zero, which with the
// line is a bound of the integral, so the clipped law stays second order too.
struct HertzCell {
  double in_contact, force_over_K;
};
template <bool kClip>
inline HertzCell hertz_cell(double overlap, double rate, double half_step, double A) {
  const double reach = std::abs(rate) * half_step, hi = overlap + reach, lo = overlap - reach;
  const double c = 1.5 * A * rate;
  if (hi <= 0) return {0, 0};
  if (lo >= 0 && reach <= 1e-3 * overlap && !(kClip && lo + c < 0)) {
    // Inside a contact the differences below cancel: the mean of (1 + x)^p over |x| <= eps is
    // 1 + p (p - 1) eps^2 / 6 + O(eps^4).
    const double e2 = (reach / overlap) * (reach / overlap), root = std::sqrt(overlap);
    return {1.0, overlap * root * (1 + 0.125 * e2) + c * root * (1 - e2 / 24)};
  }
  if (!(reach > 0)) {  // a resting contact: the pointwise law
    const double f = std::sqrt(overlap) * (overlap + c);
    return {1.0, kClip ? std::max(f, 0.0) : f};
  }
  const double width = 2 * reach, touching = std::max(lo, 0.0),
               from = kClip ? std::max(touching, -c) : touching;
  if (from >= hi) return {(hi - touching) / width, 0.0};
  const double rh = std::sqrt(hi), rf = std::sqrt(from);
  return {(hi - touching) / width,
          (hi * hi * rh - from * from * rf) / (2.5 * width) + c * (hi * rh - from * rf) / (1.5 * width)};
}

template <bool kRotation, bool kClip, bool kSpinSlip, bool kCoulomb>
struct HertzPairLaw {
  HertzParameters p;
  double half_step = 0;
  double reach_square = 0;  // (2R + largest |rate| h/2)^2

  static HertzPairLaw in_cell(const HertzParameters& p, double half_step, double reach) {
    return {p, half_step, (2 * p.R + reach) * (2 * p.R + reach)};
  }
  bool may_touch(double d2) const { return d2 < reach_square; }

  PairContactForce operator()(double rx, double ry, double rz, double d2, double ux, double uy, double uz,
                              double ox, double oy, double oz) const {
    PairContactForce f;
    const double d = std::sqrt(d2), inv = 1.0 / d;
    const double nx = rx * inv, ny = ry * inv, nz = rz * inv;
    f.overlap = 2 * p.R - d;
    const double approach = ux * nx + uy * ny + uz * nz;
    const HertzCell share = hertz_cell<kClip>(f.overlap, approach, half_step, p.A);
    const double fn = p.K * share.force_over_K;
    f.fx = -fn * nx, f.fy = -fn * ny, f.fz = -fn * nz;
    f.tx = f.ty = f.tz = 0;
    if constexpr (kRotation)
      add_pair_tangential<kSpinSlip, kCoulomb>(f, nx, ny, nz, ux, uy, uz, ox, oy, oz,
                                               p.lever_base + p.lever_scale * (0.5 * d),
                                               p.gamma_s * share.in_contact, fn, p.mu, p.R);
    return f;
  }
};

template <bool kRotation, bool kClip, bool kSpinSlip, bool kCoulomb>
struct HertzPlateLaw {
  HertzParameters p;
  double half_step = 0;

  PlateContactForce operator()(double height, double closing, double vx, double vy, double wx,
                               double wy) const {
    PlateContactForce f;
    f.overlap = p.R - height;
    f.touching = f.overlap > 0;
    const HertzCell share = hertz_cell<kClip>(f.overlap, closing, half_step, p.A);
    const double fn = p.K * share.force_over_K;
    f.fz = fn;
    f.fx = 0, f.fy = 0, f.bx = 0, f.by = 0;
    if constexpr (kRotation)
      add_plate_tangential<kSpinSlip, kCoulomb>(f, vx, vy, wx, wy, p.lever_base + p.lever_scale * height,
                                                p.gamma_s * share.in_contact, fn, p.mu, p.R);
    return f;
  }
};

// The law as the engine takes it (contact_law.hpp).
struct ViscoelasticHertz {
  using Parameters = HertzParameters;
  template <class Model>
  using Pair = HertzPairLaw<Model::rotation, Model::clip, Model::spin_slip, Model::coulomb>;
  template <class Model>
  using Plate = HertzPlateLaw<Model::rotation, Model::clip, Model::spin_slip, Model::coulomb>;
  static bool applies(const Scene& s) { return s.law == ContactLawKind::hertz; }
};

}  // namespace shaker
