// What stops a bad event-driven run instead of letting it return wrong numbers: the collapse-rate watchdog
// (with the last events named) and the consistency check that debug and sanitizer builds run every advance.
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "eventdriven/ed_backend.hpp"

namespace shaker {

void EventDrivenBackend::check_rate() {
  double span = now_ - rate_time_;
  double events = double(counts_.events - rate_events_);
  double allowed = max_events_per_particle_second * n_ * span + 100.0 * n_ + 1e5;
  if (events > allowed) {
    std::ostringstream msg;
    msg << "event-driven watchdog: " << events << " events for " << n_ << " spheres in " << span
        << " s of simulated time at t = " << now_
        << " s (inelastic collapse the remedies did not stop); last events:";
    static const char* names[] = {"none", "pair", "plate", "cell", "leave", "search_horizon"};
    for (size_t k = 0; k < 6; ++k) {
      const auto& r = recent_[(counts_.events - k) % recent_.size()];
      msg << " " << names[r.kind] << "(" << r.particle;
      if (r.partner >= 0) msg << "," << r.partner;
      msg << ")";
    }
    const auto& last = recent_[counts_.events % recent_.size()];
    double leaning_nz = 0;  // |n_z| of the last pair's contact
    if (last.partner >= 0) {
      int i = last.particle, j = last.partner;
      double xi, yi, zi, vzi, xj, yj, zj, vzj;
      position_at(i, now_, xi, yi, zi, vzi);
      position_at(j, now_, xj, yj, zj, vzj);
      Eigen::Vector3d n(minimum_image(xj - xi, box_), minimum_image(yj - yi, box_), zj - zi);
      double d = n.norm();
      n /= d;
      Eigen::Vector3d dv(vx_[j] - vx_[i], vy_[j] - vy_[i], vzj - vzi);
      double zp = drive_.plate_height(now_);
      msg << " [pair " << i << "," << j << ": resting " << int(resting_[i]) << int(resting_[j]) << ", gap "
          << (d - 2 * R_) / R_ << " R, parting speed " << dv.dot(n) << " m/s, n_z " << n.z() << ", heights "
          << (zi - R_ - zp) / R_ << ", " << (zj - R_ - zp) / R_ << " R]";
      leaning_nz = std::abs(n.z());
    }
    // Advice for the kind of storm: which threshold would end it.
    int plate_events = 0, pair_events = 0;
    for (size_t k = 0; k < recent_.size(); ++k) {
      const int kind = recent_[(counts_.events - k) % recent_.size()].kind;
      plate_events += kind == static_cast<int>(Kind::plate),
          pair_events += kind == static_cast<int>(Kind::pair);
    }
    if (plate_events > pair_events) {
      const int i = last.particle;
      double x, y, z, vz, zp, vp;
      position_at(i, now_, x, y, z, vz);
      drive_.plate_motion(now_, zp, vp);
      msg << " [sphere " << i << " against the plate: gap " << (z - R_ - zp) / R_
          << " R, speed relative to it " << vz - vp << " m/s, plate acceleration "
          << drive_.plate_acceleration(now_) << " m/s^2 against g = " << g_
          << "]; a sphere this slow on the plate should rest: raise rest_speed (now " << rest_speed_
          << " m/s) or e_wall";
    } else if (leaning_nz > scene_.leaning_nz) {
      msg << "; a sphere leaning on another parts from it at rest_speed: raise rest_speed (now "
          << rest_speed_ << " m/s)";
    } else {
      msg << "; a pair this close in time should collide elastically: raise tc_model (now " << tc_ << " s)";
    }
    throw IntegrityError(msg.str());
  }
  if (span > drive_.period()) rate_time_ = now_, rate_events_ = counts_.events;
}

std::string EventDrivenBackend::check_consistency(double tolerance) const {
  std::ostringstream out;
  if (!calendar_.consistent()) out << "calendar heap order broken; ";
  for (int i = 0; i < n_; ++i) {
    double xi, yi, zi, vzi;
    position_at(i, now_, xi, yi, zi, vzi);
    if (scene_.plate && zi - R_ < drive_.plate_height(now_) - tolerance * R_)
      out << "sphere " << i << " below the plate by " << (drive_.plate_height(now_) - zi + R_) / R_ << " R; ";
    if (calendar_.time_of(i) < now_) out << "sphere " << i << " has an event in the past; ";
    cells_.for_each_neighbour(grid_, i, [&](int j) {
      if (j <= i) return;
      double xj, yj, zj, vzj;
      position_at(j, now_, xj, yj, zj, vzj);
      double dx = minimum_image(xj - xi, box_), dy = minimum_image(yj - yi, box_), dz = zj - zi;
      double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (d < 2 * R_ * (1 - tolerance))
        out << "spheres " << i << ", " << j << " overlap by " << (2 * R_ - d) / R_ << " R; ";
    });
  }
  return out.str();
}

}  // namespace shaker
