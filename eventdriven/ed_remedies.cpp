// The collapse remedies applied to the event-driven backend's state (ed_backend.hpp), each counted in
// summary.json; the rules and their thresholds are collapse_remedies.hpp's, argued in docs/MODEL.md.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "eventdriven/collapse_remedies.hpp"
#include "eventdriven/ed_backend.hpp"

namespace shaker {

bool EventDrivenBackend::within_tc_window(int i, int j) {
  if (!tc_elastic(now_, last_collision_[i], last_collision_[j], tc_)) return false;
  ++counts_.remedy_tc_elastic;
  return true;
}

void EventDrivenBackend::rebound_at_least(Eigen::Vector3d& va, Eigen::Vector3d& vb,
                                          const Eigen::Vector3d& n) {
  // A sphere leaning on or supported by another cannot stay in contact in hard-sphere dynamics: gravity
  // and the plate would make the pair collide again at once, forever.
  if (double boost = min_rebound_boost(n.z(), (vb - va).dot(n), rest_speed_, scene_.leaning_nz); boost > 0) {
    Eigen::Vector3d kick = 0.5 * boost * n;
    va -= kick, vb += kick;
    ++counts_.remedy_min_rebound;
  }
}

void EventDrivenBackend::settle_pair_on_plate(int i, int j, double clearance[2]) {
  if (resting_[i] && resting_[j]) {
    // Both on the plate at the same height: the impulse is horizontal and both stay on the plate.
    double zp, vp;
    plate_at(now_, zp, vp);
    vz_[i] = vz_[j] = vp;
  } else if (scene_.plate && std::min(z_[i], z_[j]) - R_ - plate_top_ <= 1e-6 * R_) {
    // A sphere touching the plate after the collision with a vertical speed relative to it below rest_speed
    // rests (as after a slow plate impact); otherwise it flies, or hits the plate again at once. Without this
    // a sphere wedged between a neighbour and the plate trades zero-time collisions with both forever.
    // (Above the plate's highest reach, with a margin far above rounding, neither can touch it.)
    double zp, vp;
    plate_at(now_, zp, vp);
    auto plate_acceleration = [&] { return drive_.plate_acceleration(now_); };
    for (int k : {i, j}) {
      if (rests_on_plate(z_[k] - R_ - zp, R_, vz_[k] - vp, plate_acceleration, g_, rest_speed_)) {
        if (!resting_[k]) ++counts_.remedy_rest_on_plate;
        resting_[k] = 1, vz_[k] = vp, z_[k] = zp + R_;
      } else {
        resting_[k] = 0;
        clearance[k == j] = plate_clearance(k, zp, vp);
      }
    }
  } else {
    resting_[i] = resting_[j] = 0;
  }
}

void EventDrivenBackend::part_horizontally(int i, int j, const Eigen::Vector3d& n) {
  // Putting a sphere on the plate removes its vertical speed, which can leave a gentle pair
  // still approaching: it would collide again at once. Part such a pair horizontally at a tiny
  // speed instead (counted).
  Eigen::Vector3d va(vx_[i], vy_[i], vz_[i]), vb(vx_[j], vy_[j], vz_[j]);
  double parting = (vb - va).dot(n), nh2 = n.x() * n.x() + n.y() * n.y();
  const double tiny = scene_.parting_fraction * rest_speed_;
  if (parting < tiny && nh2 > 0) {
    double k = 0.5 * (tiny - parting) / nh2;
    vx_[i] -= k * n.x(), vy_[i] -= k * n.y(), vx_[j] += k * n.x(), vy_[j] += k * n.y();
    ++counts_.remedy_horizontal_parting;
  }
}

void EventDrivenBackend::settle_after_plate_impact(int i, double zp, double vp) {
  if (rests_on_plate(
          z_[i] - R_ - zp, R_, vz_[i] - vp, [&] { return drive_.plate_acceleration(now_); }, g_,
          rest_speed_)) {
    resting_[i] = 1, vz_[i] = vp, z_[i] = zp + R_;
    ++counts_.remedy_rest_on_plate;
  }
}

double EventDrivenBackend::plate_clearance(int i, double zp, double vp) const {
  // Touching the plate and parting from it slower than rest_speed while it falls faster than gravity: the
  // sphere cannot rest, and the gap only grows until the plate's acceleration is back at -g. Without this
  // bound a sphere touching with no relative speed met the plate again at once, forever (e_wall <= 0.2).
  const double v = vz_[i] - vp;
  if (z_[i] - R_ - zp <= kPlateTouchFraction * R_ && v >= 0 && v < rest_speed_ &&
      drive_.plate_acceleration(now_) < -g_)
    return drive_.departure_window_end(now_);
  return -kInf;
}

}  // namespace shaker
