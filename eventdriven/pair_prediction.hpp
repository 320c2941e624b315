#pragma once
// Contact time of two spheres in relative linear motion (gravity cancels between free spheres; two spheres
// resting on the plate share its vertical motion): the earliest s >= 0 with |dr + dv s| = 2R.
#include <cmath>

namespace shaker {

// dr2 = |dr|^2, b = dr . dv, dv2 = |dv|^2, contact2 = (2R)^2. Returns +inf when they never touch.
inline double linear_contact_time(double dr2, double b, double dv2, double contact2) {
  if (b >= 0) return INFINITY;  // separating, or moving tangentially: includes touching pairs that part
  double c = dr2 - contact2;
  if (c <= 0) return 0.0;  // overlapping by rounding while approaching: collide now
  double disc = b * b - dv2 * c;
  if (disc < 0) return INFINITY;  // passes by
  // c / (-b + sqrt(disc)) is the smaller root without the cancellation of (-b - sqrt(disc)) / dv2.
  return c / (-b + std::sqrt(disc));
}

// While one sphere rests on the plate and the other flies, the gap has no closed form, but their horizontal
// motion is still linear, and they can touch only while horizontally within the contact distance. The window
// [s_in, s_out] (from now) of that, for horizontal separation (dx, dy) and relative velocity (ux, uy); false
// when there is none ahead. The distance is widened by a part in 10^6 so that rounding cannot shut a window
// that grazes contact.
inline bool horizontal_contact_window(double dx, double dy, double ux, double uy, double contact2,
                                      double& s_in, double& s_out) {
  const double c = dx * dx + dy * dy - contact2 * (1 + 2e-6), b = dx * ux + dy * uy, u2 = ux * ux + uy * uy;
  if (c <= 0) {  // within it now
    s_in = 0;
    s_out = u2 > 0 ? (-b + std::sqrt(b * b - u2 * c)) / u2 : INFINITY;
    return true;
  }
  const double disc = b * b - u2 * c;
  if (b >= 0 || disc < 0) return false;  // moving apart, or passing by
  const double root = -b + std::sqrt(disc);
  s_in = c / root, s_out = root / u2;  // the two roots without cancellation
  return true;
}

}  // namespace shaker
