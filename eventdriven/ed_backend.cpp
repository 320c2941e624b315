#include "eventdriven/ed_backend.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/spring_dashpot.hpp"
#include "eventdriven/collapse_remedies.hpp"
#include "eventdriven/collision_rules.hpp"
#include "eventdriven/first_root.hpp"
#include "eventdriven/pair_prediction.hpp"
#include "eventdriven/plate_prediction.hpp"

namespace shaker {

namespace {
constexpr double kInf = INFINITY;
}  // namespace

EventDrivenBackend::EventDrivenBackend(const Scene& scene, const State& initial)
    : scene_(scene),
      drive_(scene),
      grid_(initial.box, 2 * scene.R),
      n_(initial.size()),
      box_(initial.box),
      R_(scene.R),
      g_(scene.g) {
  if (scene.match == EdMatch::soft) {
    e_ = restitution(scene, ContactGeometry::pair);
    e_wall_ = restitution(scene, ContactGeometry::wall);
    beta_ = tangential_restitution(scene, ContactGeometry::pair);
    beta_wall_ = tangential_restitution(scene, ContactGeometry::wall);
  } else {
    e_ = scene.e, e_wall_ = scene.e_wall, beta_ = scene.beta, beta_wall_ = scene.beta_wall;
  }
  tc_ = tc_window(scene);
  rest_speed_ = shaker::rest_speed(scene);
  max_accel_ = g_ + (scene.plate ? drive_.max_plate_acceleration() : 0.0);
  now_ = start_time_ = rate_time_ = initial.time;

  auto load = [&](std::vector<double>& dst, const Eigen::ArrayXd& src) {
    dst.assign(src.data(), src.data() + n_);
  };
  load(x_, initial.x), load(y_, initial.y), load(z_, initial.z);
  load(vx_, initial.vx), load(vy_, initial.vy), load(vz_, initial.vz);
  load(wx_, initial.wx), load(wy_, initial.wy), load(wz_, initial.wz);
  t0_.assign(n_, now_);
  last_collision_.assign(n_, -kInf);
  plate_clear_until_.assign(n_, -kInf);
  vz2_integral_.assign(n_, 0.0);
  resting_.assign(n_, 0);
  count_.assign(n_, 0);
  pending_.assign(n_, Pending{});
  plate_cache_time_.assign(n_, -kInf);
  plate_cache_kind_.assign(n_, Kind::none);
  plate_cache_count_.assign(n_, ~std::uint64_t(0));
  plate_cache_epoch_.assign(n_, ~size_t(0));
  cell_.assign(n_, -1), next_.assign(n_, -1), prev_.assign(n_, -1);
  head_.assign(grid_.cell_count(), -1);
  calendar_.reset(n_);
  sync_.resize(n_);
  sync_.box = box_, sync_.radius = R_;

  for (int i = 0; i < n_; ++i) {
    x_[i] = wrap_periodic(x_[i], box_), y_[i] = wrap_periodic(y_[i], box_);
    link(i, grid_.cell_of(x_[i], y_[i]));
    if (!scene.plate) continue;
    // A state handed over from the soft backend may carry its small plate overlaps: lift them onto the plate.
    double zp = drive_.plate_height(now_), vp = drive_.plate_velocity(now_);
    if (z_[i] - R_ < zp) z_[i] = zp + R_, ++initial_projections_;
    if (rests_on_plate(z_[i] - R_ - zp, R_, vz_[i] - vp, drive_.plate_acceleration(now_), g_, rest_speed_))
      resting_[i] = 1, vz_[i] = vp, z_[i] = zp + R_;
  }
  for (double t : drive_.change_times())
    if (t > now_) changes_.push_back(t);
  predict_all();
}

void EventDrivenBackend::link(int i, int cell) {
  cell_[i] = cell;
  prev_[i] = -1;
  next_[i] = head_[cell];
  if (head_[cell] >= 0) prev_[head_[cell]] = i;
  head_[cell] = i;
}

void EventDrivenBackend::unlink(int i) {
  int c = cell_[i];
  if (prev_[i] >= 0)
    next_[prev_[i]] = next_[i];
  else
    head_[c] = next_[i];
  if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
  cell_[i] = -1;
}

void EventDrivenBackend::position_at(int i, double t, double& x, double& y, double& z, double& vz) const {
  double s = t - t0_[i];
  x = x_[i] + vx_[i] * s;
  y = y_[i] + vy_[i] * s;
  if (resting_[i]) {
    z = drive_.plate_height(t) + R_;
    vz = drive_.plate_velocity(t);
  } else {
    z = z_[i] + (vz_[i] - 0.5 * g_ * s) * s;
    vz = vz_[i] - g_ * s;
  }
}

void EventDrivenBackend::update(int i, double t) {
  double s = t - t0_[i];
  if (s == 0) return;
  x_[i] += vx_[i] * s;
  y_[i] += vy_[i] * s;
  if (resting_[i]) {
    vz2_integral_[i] += drive_.plate_speed_square_integral(t0_[i], t);
    z_[i] = drive_.plate_height(t) + R_;
    vz_[i] = drive_.plate_velocity(t);
  } else {
    double v = vz_[i];
    vz2_integral_[i] += v * v * s - v * g_ * s * s + g_ * g_ * s * s * s / 3;
    z_[i] += (v - 0.5 * g_ * s) * s;
    vz_[i] = v - g_ * s;
  }
  t0_[i] = t;
}

double EventDrivenBackend::plate_event(int i, Kind& kind) const {
  kind = Kind::none;
  if (!scene_.plate) return kInf;
  if (resting_[i]) {
    double t = drive_.next_departure(now_);
    if (t < kInf) kind = Kind::leave;
    return t;
  }
  double horizon = next_change_ < changes_.size() ? changes_[next_change_] : kInf;
  double t = next_plate_impact({drive_, z_[i], vz_[i], t0_[i], g_, R_}, now_, plate_clear_until_[i], horizon,
                               max_accel_);
  if (t < kInf) kind = Kind::plate;
  return t;
}

double EventDrivenBackend::pair_event(int i, int j, double horizon) const {
  double xi, yi, zi, vzi, xj, yj, zj, vzj;
  position_at(i, now_, xi, yi, zi, vzi);
  position_at(j, now_, xj, yj, zj, vzj);
  double dx = xj - xi, dy = yj - yi;
  const double half = 0.5 * box_;  // positions stay within a cell of [0, L): one image shift at most
  double sx = dx > half ? -box_ : (dx < -half ? box_ : 0.0),
         sy = dy > half ? -box_ : (dy < -half ? box_ : 0.0);
  dx += sx, dy += sy;
  double dz = zj - zi;
  double ux = vx_[j] - vx_[i], uy = vy_[j] - vy_[i], uz = vzj - vzi;
  const double contact2 = 4 * R_ * R_;
  if (resting_[i] == resting_[j]) {
    // Both free (gravity cancels) or both on the plate (same vertical motion): relative motion is linear.
    double s = linear_contact_time(dx * dx + dy * dy + dz * dz, dx * ux + dy * uy + dz * uz,
                                   ux * ux + uy * uy + uz * uz, contact2);
    return now_ + s;
  }
  // One on the plate, one in flight: the vertical gap is a parabola against a cosine; search safely.
  double end = std::min(horizon, now_ + 0.25 * drive_.period());
  double T = end - now_;
  double dv0 = std::sqrt(ux * ux + uy * uy + uz * uz), dr0 = std::sqrt(dx * dx + dy * dy + dz * dz);
  double a = max_accel_;
  double M = 2 * (dv0 + a * T) * (dv0 + a * T) + 2 * a * (dr0 + dv0 * T + 0.5 * a * T * T);
  auto gap = [&](double t, double& f, double& df) {
    double x1, y1, z1, w1, x2, y2, z2, w2;
    position_at(i, t, x1, y1, z1, w1);
    position_at(j, t, x2, y2, z2, w2);
    double rx = x2 - x1 + sx, ry = y2 - y1 + sy, rz = z2 - z1;
    f = rx * rx + ry * ry + rz * rz - contact2;
    df = 2 * (rx * ux + ry * uy + rz * (w2 - w1));
  };
  const double tol = 1e-9 * contact2;
  double f, df;
  gap(now_, f, df);
  double start = now_;
  if (f <= tol) {
    if (df < 0) return now_;
    start += (df + 1e-300) / M;
  }
  RootSearch r = first_root(gap, start, end, M, tol);
  return r.found ? r.time : kInf;
}

void EventDrivenBackend::predict(int i) {
  Pending best_event;
  double best = kInf;
  // Cell crossings: the cell index is authoritative, positions are kept in that cell's frame.
  {
    double x, y, z, vz;
    position_at(i, now_, x, y, z, vz);
    const int n = grid_.cells_per_side();
    const double cs = grid_.cell_size();
    int cx = cell_[i] % n, cy = cell_[i] / n;
    auto consider = [&](double v, double pos, int c, std::int8_t plus, std::int8_t minus) {
      if (v > 0) {
        double t = now_ + std::max(0.0, ((c + 1) * cs - pos) / v);
        if (t < best) best = t, best_event = {Kind::cell, plus, -1, 0};
      } else if (v < 0) {
        double t = now_ + std::max(0.0, (c * cs - pos) / v);
        if (t < best) best = t, best_event = {Kind::cell, minus, -1, 0};
      }
    };
    if (n > 1) {
      consider(vx_[i], x, cx, 0, 1);
      consider(vy_[i], y, cy, 2, 3);
    }
  }
  // The plate event depends only on the sphere's own trajectory: a cell crossing or a stale partner does not
  // change it, so it is searched once per trajectory (count_) and drive segment.
  if (plate_cache_count_[i] != count_[i] || plate_cache_epoch_[i] != next_change_ ||
      plate_cache_time_[i] < now_) {
    Kind kind;
    plate_cache_time_[i] = plate_event(i, kind);
    plate_cache_kind_[i] = kind;
    plate_cache_count_[i] = count_[i];
    plate_cache_epoch_[i] = next_change_;
  }
  if (plate_cache_time_[i] < best) best = plate_cache_time_[i], best_event = {plate_cache_kind_[i], 0, -1, 0};

  int count;
  const std::array<int, 9>& cells = grid_.neighbour_table(cell_[i], count);
  // Exact (linear) pairs first; pairs of a resting and a flying sphere search only up to the best so far.
  bool mixed = false;
  for (int k = 0; k < count; ++k)
    for (int j = head_[cells[k]]; j >= 0; j = next_[j]) {
      if (j == i) continue;
      if (resting_[i] != resting_[j]) {
        mixed = true;
        continue;
      }
      double t = pair_event(i, j, best);
      if (t < best) best = t, best_event = {Kind::pair, 0, j, count_[j]};
    }
  if (mixed) {
    double cap = now_ + 0.25 * drive_.period();
    if (best > cap) best = cap, best_event = {Kind::recheck, 0, -1, 0};
    for (int k = 0; k < count; ++k)
      for (int j = head_[cells[k]]; j >= 0; j = next_[j]) {
        if (j == i || resting_[i] == resting_[j]) continue;
        double t = pair_event(i, j, best);
        if (t < best) best = t, best_event = {Kind::pair, 0, j, count_[j]};
      }
  }
  pending_[i] = best_event;
  calendar_.set(i, best);
}

void EventDrivenBackend::predict_all() {
  for (int i = 0; i < n_; ++i) predict(i);
}

void EventDrivenBackend::do_pair(int i, int j) {
  update(i, now_);
  update(j, now_);
  Eigen::Vector3d n(x_[j] - x_[i], y_[j] - y_[i], z_[j] - z_[i]);
  n.x() = minimum_image(n.x(), box_), n.y() = minimum_image(n.y(), box_);
  n.normalize();
  double e = e_, beta = beta_;
  if (tc_elastic(now_, last_collision_[i], last_collision_[j], tc_)) e = 1, beta = -1, ++tc_elastic_;
  SphereVelocity a{{vx_[i], vy_[i], vz_[i]}, {wx_[i], wy_[i], wz_[i]}};
  SphereVelocity b{{vx_[j], vy_[j], vz_[j]}, {wx_[j], wy_[j], wz_[j]}};
  collide_pair(a, b, n, R_, e, beta);
  // A sphere leaning on or supported by another cannot stay in contact in hard-sphere dynamics: gravity
  // and the plate would make the pair collide again at once, forever.
  if (double boost = min_rebound_boost(n.z(), (b.v - a.v).dot(n), rest_speed_); boost > 0) {
    Eigen::Vector3d kick = 0.5 * boost * n;
    a.v -= kick, b.v += kick;
    ++min_rebounds_;
  }
  vx_[i] = a.v.x(), vy_[i] = a.v.y(), vz_[i] = a.v.z(), wx_[i] = a.w.x(), wy_[i] = a.w.y(), wz_[i] = a.w.z();
  vx_[j] = b.v.x(), vy_[j] = b.v.y(), vz_[j] = b.v.z(), wx_[j] = b.w.x(), wy_[j] = b.w.y(), wz_[j] = b.w.z();
  if (resting_[i] && resting_[j]) {
    // Both on the plate at the same height: the impulse is horizontal and both stay on the plate.
    vz_[i] = vz_[j] = drive_.plate_velocity(now_);
  } else if (scene_.plate) {
    // A sphere touching the plate after the collision with a vertical speed relative to it below rest_speed
    // rests (as after a slow plate impact); otherwise it flies, or hits the plate again at once. Without this
    // a sphere wedged between a neighbour and the plate trades zero-time collisions with both forever.
    double zp = drive_.plate_height(now_), vp = drive_.plate_velocity(now_);
    double plate_acceleration = drive_.plate_acceleration(now_);
    for (int k : {i, j}) {
      if (rests_on_plate(z_[k] - R_ - zp, R_, vz_[k] - vp, plate_acceleration, g_, rest_speed_)) {
        if (!resting_[k]) ++rest_entries_;
        resting_[k] = 1, vz_[k] = vp, z_[k] = zp + R_;
      } else {
        resting_[k] = 0;
      }
    }
  } else {
    resting_[i] = resting_[j] = 0;
  }
  // Putting a sphere on the plate removes its vertical speed, which can leave a gentle pair still
  // approaching: it would collide again at once. Part such a pair horizontally at a tiny speed instead
  // (counted).
  Eigen::Vector3d va(vx_[i], vy_[i], vz_[i]), vb(vx_[j], vy_[j], vz_[j]);
  double parting = (vb - va).dot(n), nh2 = n.x() * n.x() + n.y() * n.y();
  const double tiny = kHorizontalPartingFraction * rest_speed_;
  if (parting < tiny && nh2 > 0) {
    double k = 0.5 * (tiny - parting) / nh2;
    vx_[i] -= k * n.x(), vy_[i] -= k * n.y(), vx_[j] += k * n.x(), vy_[j] += k * n.y();
    ++min_rebounds_;
  }
  last_collision_[i] = last_collision_[j] = now_;
  // The no-contact window after leaving the plate held only for the trajectory it was computed for.
  plate_clear_until_[i] = plate_clear_until_[j] = -kInf;
  ++count_[i], ++count_[j];
  ++pair_events_;
  predict(i);
  predict(j);
}

void EventDrivenBackend::do_plate(int i) {
  update(i, now_);
  double vp = drive_.plate_velocity(now_);
  SphereVelocity s{{vx_[i], vy_[i], vz_[i]}, {wx_[i], wy_[i], wz_[i]}};
  collide_plate(s, vp, R_, e_wall_, beta_wall_);
  vx_[i] = s.v.x(), vy_[i] = s.v.y(), vz_[i] = s.v.z(), wx_[i] = s.w.x(), wy_[i] = s.w.y(), wz_[i] = s.w.z();
  if (rests_on_plate(z_[i] - R_ - drive_.plate_height(now_), R_, vz_[i] - vp, drive_.plate_acceleration(now_),
                     g_, rest_speed_)) {
    resting_[i] = 1, vz_[i] = vp, z_[i] = drive_.plate_height(now_) + R_;
    ++rest_entries_;
  }
  plate_clear_until_[i] = -kInf;
  ++count_[i];
  ++plate_events_;
  predict(i);
}

void EventDrivenBackend::do_cell(int i, int direction) {
  update(i, now_);
  const int n = grid_.cells_per_side();
  int cx = cell_[i] % n, cy = cell_[i] / n;
  if (direction == 0 && ++cx == n) cx = 0, x_[i] -= box_;
  if (direction == 1 && --cx < 0) cx = n - 1, x_[i] += box_;
  if (direction == 2 && ++cy == n) cy = 0, y_[i] -= box_;
  if (direction == 3 && --cy < 0) cy = n - 1, y_[i] += box_;
  unlink(i);
  link(i, cy * n + cx);
  ++cell_events_;
  predict(i);
}

void EventDrivenBackend::do_leave(int i) {
  update(i, now_);
  double gamma = drive_.gamma(now_);
  if (drive_.plate_acceleration(now_) <= -g_ * (1 - 1e-9) && gamma > 1) {
    resting_[i] = 0;
    // Until the plate's acceleration returns to -g (the middle of the window is a safe bound) the gap only
    // grows.
    plate_clear_until_[i] = now_ + drive_.departure_half_window(now_);
    ++count_[i];
    ++leave_events_;
  }
  plate_cache_count_[i] = ~std::uint64_t(0);  // search again even when the ramp kept it on the plate
  predict(i);
}

void EventDrivenBackend::check_rate() {
  double span = now_ - rate_time_;
  double events = double(events_ - rate_events_);
  double allowed = max_events_per_particle_second * n_ * span + 100.0 * n_ + 1e5;
  if (events > allowed) {
    std::ostringstream msg;
    msg << "event-driven watchdog: " << events << " events for " << n_ << " spheres in " << span
        << " s of simulated time at t = " << now_
        << " s (inelastic collapse the remedies did not stop); last events:";
    static const char* names[] = {"none", "pair", "plate", "cell", "leave", "recheck"};
    for (size_t k = 0; k < 6; ++k) {
      const auto& r = recent_[(events_ - k) % recent_.size()];
      msg << " " << names[r.kind] << "(" << r.particle;
      if (r.partner >= 0) msg << "," << r.partner;
      msg << ")";
    }
    const auto& last = recent_[events_ % recent_.size()];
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
    }
    msg << "; raise tc_model or rest_speed";
    throw IntegrityError(msg.str());
  }
  if (span > drive_.period()) rate_time_ = now_, rate_events_ = events_;
}

void EventDrivenBackend::advance_to(double t) {
  if (t < now_) throw std::logic_error("EventDrivenBackend::advance_to: time runs backwards");
  for (;;) {
    double change = next_change_ < changes_.size() ? changes_[next_change_] : kInf;
    double te = calendar_.top_time();
    if (std::min(te, change) > t) break;
    if (change <= te) {
      // The plate's velocity (or its slope) jumps: bring everyone here and predict anew.
      now_ = change;
      for (int i = 0; i < n_; ++i) update(i, now_);
      ++next_change_;
      ++drive_changes_;
      predict_all();
      continue;
    }
    int i = calendar_.top();
    now_ = te;
    ++events_;
    const Pending p = pending_[i];
    recent_[events_ % recent_.size()] = {now_, i, p.kind == Kind::pair ? p.partner : -1,
                                         static_cast<int>(p.kind)};
    switch (p.kind) {
      case Kind::pair:
        if (count_[p.partner] != p.partner_count) {
          ++stale_events_;
          predict(i);
        } else {
          do_pair(i, p.partner);
        }
        break;
      case Kind::plate:
        do_plate(i);
        break;
      case Kind::cell:
        do_cell(i, p.direction);
        break;
      case Kind::leave:
        do_leave(i);
        break;
      case Kind::recheck:
        ++recheck_events_;
        predict(i);
        break;
      case Kind::none:
        calendar_.set(i, kInf);
        break;
    }
    if ((events_ & 0xFFFF) == 0) check_rate();
  }
  now_ = t;
  check_rate();
#if !defined(NDEBUG) || defined(SHAKER_CHECKS)
  // Debug and sanitizer builds verify every advance: no overlap beyond rounding, nobody under the plate,
  // calendar in order.
  if (std::string broken = check_consistency(1e-9); !broken.empty())
    throw IntegrityError("event-driven consistency check failed at t = " + std::to_string(now_) +
                         " s: " + broken);
#endif
}

const State& EventDrivenBackend::state() {
  if (sync_time_ == now_) return sync_;
  for (int i = 0; i < n_; ++i) {
    double x, y, z, vz;
    position_at(i, now_, x, y, z, vz);
    sync_.x[i] = wrap_periodic(x, box_), sync_.y[i] = wrap_periodic(y, box_), sync_.z[i] = z;
    sync_.vx[i] = vx_[i], sync_.vy[i] = vy_[i], sync_.vz[i] = vz;
    sync_.wx[i] = wx_[i], sync_.wy[i] = wy_[i], sync_.wz[i] = wz_[i];
  }
  sync_.time = now_;
  sync_time_ = now_;
  return sync_;
}

double EventDrivenBackend::vertical_square_velocity_integral() const {
  double total = 0;
  for (int i = 0; i < n_; ++i) {
    total += vz2_integral_[i];
    double s = now_ - t0_[i];
    if (resting_[i]) {
      total += drive_.plate_speed_square_integral(t0_[i], now_);
    } else {
      double v = vz_[i];
      total += v * v * s - v * g_ * s * s + g_ * g_ * s * s * s / 3;
    }
  }
  return total;
}

std::string EventDrivenBackend::check_consistency(double tolerance) const {
  std::ostringstream out;
  if (!calendar_.consistent()) out << "calendar heap order broken; ";
  std::array<int, 9> cells;
  for (int i = 0; i < n_; ++i) {
    double xi, yi, zi, vzi;
    position_at(i, now_, xi, yi, zi, vzi);
    if (scene_.plate && zi - R_ < drive_.plate_height(now_) - tolerance * R_)
      out << "sphere " << i << " below the plate by " << (drive_.plate_height(now_) - zi + R_) / R_ << " R; ";
    if (calendar_.time_of(i) < now_) out << "sphere " << i << " has an event in the past; ";
    int count = grid_.neighbour_cells(cell_[i], cells);
    for (int k = 0; k < count; ++k)
      for (int j = head_[cells[k]]; j >= 0; j = next_[j]) {
        if (j <= i) continue;
        double xj, yj, zj, vzj;
        position_at(j, now_, xj, yj, zj, vzj);
        double dx = minimum_image(xj - xi, box_), dy = minimum_image(yj - yi, box_), dz = zj - zi;
        double d = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (d < 2 * R_ * (1 - tolerance))
          out << "spheres " << i << ", " << j << " overlap by " << (2 * R_ - d) / R_ << " R; ";
      }
  }
  return out.str();
}

Counters EventDrivenBackend::counters() const {
  return {{"events", double(events_)},
          {"pair_collisions", double(pair_events_)},
          {"plate_collisions", double(plate_events_)},
          {"cell_crossings", double(cell_events_)},
          {"plate_departures", double(leave_events_)},
          {"rechecks", double(recheck_events_)},
          {"stale_events", double(stale_events_)},
          {"remedy_tc_elastic", double(tc_elastic_)},
          {"remedy_rest_on_plate", double(rest_entries_)},
          {"remedy_min_rebound", double(min_rebounds_)},
          {"initial_plate_projections", double(initial_projections_)},
          {"drive_changes", double(drive_changes_)},
          {"restitution_pair", e_},
          {"restitution_wall", e_wall_},
          {"tc_model_s", tc_},
          {"rest_speed_m_s", rest_speed_}};
}

}  // namespace shaker

namespace shaker {

namespace {
template <class F>
void each_array(F&& f, std::vector<double>& t0, std::vector<double>& x, std::vector<double>& y,
                std::vector<double>& z, std::vector<double>& vx, std::vector<double>& vy,
                std::vector<double>& vz, std::vector<double>& wx, std::vector<double>& wy,
                std::vector<double>& wz, std::vector<double>& last, std::vector<double>& clear,
                std::vector<double>& vz2, std::vector<double>& cache_time) {
  f("ed.t0", t0), f("ed.x", x), f("ed.y", y), f("ed.z", z), f("ed.vx", vx), f("ed.vy", vy), f("ed.vz", vz);
  f("ed.wx", wx), f("ed.wy", wy), f("ed.wz", wz), f("ed.last_collision", last), f("ed.plate_clear", clear);
  f("ed.vz2_integral", vz2), f("ed.plate_cache_time", cache_time);
}
}  // namespace

void EventDrivenBackend::save(ArchiveWriter& a) const {
  auto* self = const_cast<EventDrivenBackend*>(this);  // each_array serves save and load; save only reads
  a.put("ed.n", n_);
  a.put("ed.now", now_);
  each_array([&](const char* tag, std::vector<double>& v) { a.put(tag, v); }, self->t0_, self->x_, self->y_,
             self->z_, self->vx_, self->vy_, self->vz_, self->wx_, self->wy_, self->wz_,
             self->last_collision_, self->plate_clear_until_, self->vz2_integral_, self->plate_cache_time_);
  a.put("ed.resting", resting_);
  a.put("ed.count", count_);
  a.put("ed.cell", cell_);
  a.put("ed.head", head_);
  a.put("ed.next", next_);
  a.put("ed.prev", prev_);
  a.put("ed.pending", pending_);
  a.put("ed.plate_cache_kind", plate_cache_kind_);
  a.put("ed.plate_cache_count", plate_cache_count_);
  a.put("ed.plate_cache_epoch", plate_cache_epoch_);
  a.put("ed.next_change", next_change_);
  calendar_.save(a);
  a.put("ed.counters",
        std::vector<std::uint64_t>{events_, pair_events_, plate_events_, cell_events_, leave_events_,
                                   recheck_events_, stale_events_, tc_elastic_, rest_entries_,
                                   initial_projections_, drive_changes_, min_rebounds_, rate_events_});
  a.put("ed.rate_time", rate_time_);
  a.put("ed.recent", recent_);
}

void EventDrivenBackend::load(ArchiveReader& a) {
  int n = 0;
  a.get("ed.n", n);
  if (n != n_) a.fail("sphere count differs from the scene's");
  a.get("ed.now", now_);
  each_array(
      [&](const char* tag, std::vector<double>& v) {
        a.get(tag, v);
        if (static_cast<int>(v.size()) != n_) a.fail(std::string(tag) + " has the wrong length");
      },
      t0_, x_, y_, z_, vx_, vy_, vz_, wx_, wy_, wz_, last_collision_, plate_clear_until_, vz2_integral_,
      plate_cache_time_);
  a.get("ed.resting", resting_);
  a.get("ed.count", count_);
  a.get("ed.cell", cell_);
  a.get("ed.head", head_);
  a.get("ed.next", next_);
  a.get("ed.prev", prev_);
  a.get("ed.pending", pending_);
  a.get("ed.plate_cache_kind", plate_cache_kind_);
  a.get("ed.plate_cache_count", plate_cache_count_);
  a.get("ed.plate_cache_epoch", plate_cache_epoch_);
  a.get("ed.next_change", next_change_);
  const size_t N = n_;
  if (resting_.size() != N || count_.size() != N || cell_.size() != N || next_.size() != N ||
      prev_.size() != N || pending_.size() != N || plate_cache_kind_.size() != N ||
      plate_cache_count_.size() != N || plate_cache_epoch_.size() != N ||
      head_.size() != static_cast<size_t>(grid_.cell_count()) || next_change_ > changes_.size())
    a.fail("event-driven fields disagree with the scene");
  for (int i = 0; i < n_; ++i)
    if (cell_[i] < 0 || cell_[i] >= grid_.cell_count() || next_[i] < -1 || next_[i] >= n_ || prev_[i] < -1 ||
        prev_[i] >= n_ || pending_[i].partner < -1 || pending_[i].partner >= n_)
      a.fail("event-driven indices out of range");
  calendar_.load(a);
  std::vector<std::uint64_t> c;
  a.get("ed.counters", c);
  if (c.size() != 13) a.fail("counter field has the wrong length");
  events_ = c[0], pair_events_ = c[1], plate_events_ = c[2], cell_events_ = c[3], leave_events_ = c[4];
  recheck_events_ = c[5], stale_events_ = c[6], tc_elastic_ = c[7], rest_entries_ = c[8];
  initial_projections_ = c[9], drive_changes_ = c[10], min_rebounds_ = c[11], rate_events_ = c[12];
  a.get("ed.rate_time", rate_time_);
  a.get("ed.recent", recent_);
  sync_time_ = -1;
}

}  // namespace shaker
