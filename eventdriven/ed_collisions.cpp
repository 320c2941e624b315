// The event-driven backend's event handlers (ed_backend.hpp): a pair collision, a plate impact, a cell
// crossing, a resting sphere leaving the plate. The collapse remedies they apply are in ed_remedies.cpp.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "eventdriven/collision_rules.hpp"
#include "eventdriven/ed_backend.hpp"
#include "eventdriven/trajectory.hpp"

namespace shaker {

void EventDrivenBackend::do_pair(int i, int j) {
  update(i, now_);
  update(j, now_);
  Eigen::Vector3d n(x_[j] - x_[i], y_[j] - y_[i], z_[j] - z_[i]);
  n.x() = minimum_image(n.x(), box_), n.y() = minimum_image(n.y(), box_);
  n.normalize();
  double e = e_, beta = beta_;
  if (pair_law_) {
    const double approach = (vx_[i] - vx_[j]) * n.x() + (vy_[i] - vy_[j]) * n.y() + (vz_[i] - vz_[j]) * n.z();
    pair_law_->at(approach, e, beta);
  }
  if (within_tc_window(i, j)) e = 1, beta = -1;
  SphereVelocity a{{vx_[i], vy_[i], vz_[i]}, {wx_[i], wy_[i], wz_[i]}};
  SphereVelocity b{{vx_[j], vy_[j], vz_[j]}, {wx_[j], wy_[j], wz_[j]}};
  const double before = sphere_energy(i) + sphere_energy(j);
  collide_pair(a, b, n, R_, e, beta, scene_.mu);
  const double collided = kinetic_energy(a, R_) + kinetic_energy(b, R_) + g_ * (z_[i] + z_[j]);
  energy_.pair_loss += before - collided;
  rebound_at_least(a.v, b.v, n);
  vx_[i] = a.v.x(), vy_[i] = a.v.y(), vz_[i] = a.v.z(), wx_[i] = a.w.x(), wy_[i] = a.w.y(), wz_[i] = a.w.z();
  vx_[j] = b.v.x(), vy_[j] = b.v.y(), vz_[j] = b.v.z(), wx_[j] = b.w.x(), wy_[j] = b.w.y(), wz_[j] = b.w.z();
  double clearance[2] = {-kInf, -kInf};  // plate_clear_until_ of i and j after the collision
  settle_pair_on_plate(i, j, clearance);
  part_horizontally(i, j, n);
  energy_.remedy_gain += sphere_energy(i) + sphere_energy(j) - collided;
  last_collision_[i] = last_collision_[j] = now_;
  // The no-contact window after leaving the plate held only for the trajectory it was computed for.
  plate_clear_until_[i] = clearance[0], plate_clear_until_[j] = clearance[1];
  ++collisions_[i], ++collisions_[j];
  ++counts_.pair_collisions;
  predict(i);
  predict(j);
}

void EventDrivenBackend::do_plate(int i) {
  update(i, now_);
  double zp, vp;
  plate_at(now_, zp, vp);
  SphereVelocity s{{vx_[i], vy_[i], vz_[i]}, {wx_[i], wy_[i], wz_[i]}};
  const double before = sphere_energy(i), vz_before = vz_[i];
  const double closing = vp - vz_[i];
  double e = e_wall_, beta = beta_wall_;
  if (wall_law_) wall_law_->at(closing, e, beta);
  collide_plate(s, vp, R_, e, beta, scene_.mu);
  vx_[i] = s.v.x(), vy_[i] = s.v.y(), vz_[i] = s.v.z(), wx_[i] = s.w.x(), wy_[i] = s.w.y(), wz_[i] = s.w.z();
  // The plate moves vertically only: its work is the vertical impulse times its speed.
  const double work = vp * (vz_[i] - vz_before), collided = sphere_energy(i);
  energy_.plate_work += work;
  energy_.plate_loss += work - (collided - before);
  settle_after_plate_impact(i, zp, vp);
  energy_.remedy_gain += sphere_energy(i) - collided;
  plate_clear_until_[i] = resting_[i] ? -kInf : plate_clearance(i, zp, vp);
  ++collisions_[i];
  ++counts_.plate_collisions;
  predict(i);
}

void EventDrivenBackend::do_cell(int i, int direction) {
  // The trajectory goes on unchanged (no update): only the cell, and at the box edge the frame, change.
  const int n = grid_.cells_per_side();
  int cx = cells_.cell[i] % n, cy = cells_.cell[i] / n;
  if (direction == 0 && ++cx == n) cx = 0, x_[i] -= box_;
  if (direction == 1 && --cx < 0) cx = n - 1, x_[i] += box_;
  if (direction == 2 && ++cy == n) cy = 0, y_[i] -= box_;
  if (direction == 3 && --cy < 0) cy = n - 1, y_[i] += box_;
  cells_.unlink(i);
  cells_.link(i, cy * n + cx);
  ++counts_.cell_crossings;
  predict_after_crossing(i, direction);
}

void EventDrivenBackend::do_leave(int i) {
  update(i, now_);
  if (drive_.releases_resting_sphere(now_)) {
    resting_[i] = 0;
    // Until the plate's acceleration returns to -g (the middle of the window is a safe bound) the
    // gap only grows.
    plate_clear_until_[i] = now_ + drive_.departure_half_window(now_);
    ++collisions_[i];
    ++counts_.plate_departures;
  }
  plate_cache_count_[i] = ~std::uint64_t(0);  // search again even when the ramp kept it on the plate
  predict(i);
}

}  // namespace shaker
