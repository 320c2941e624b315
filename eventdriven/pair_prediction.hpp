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

}  // namespace shaker
