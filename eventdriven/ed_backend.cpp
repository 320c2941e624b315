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
#include "eventdriven/overlap_projection.hpp"
#include "eventdriven/pair_prediction.hpp"
#include "eventdriven/plate_prediction.hpp"
#include "eventdriven/trajectory.hpp"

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
  spins_change_ = beta_ != -1 || beta_wall_ != -1;
  if (grid_.cells_per_side() < 4) {
    // With fewer cells the 3x3 block wraps onto itself and the nearest image is not the one a collision
    // comes from: spheres passed through each other. Four cells of a diameter make every neighbour's
    // image in the block the nearest one.
    std::ostringstream msg;
    msg << "scene: box side L = " << initial.box / scene.R
        << " R is below the event-driven backend's 8 R (four cells of one diameter per side, which its "
           "nearest-image pair search needs); raise N or lower rho";
    throw InputError(msg.str());
  }
  tc_ = tc_window(scene);
  rest_speed_ = shaker::rest_speed(scene);
  max_accel_ = g_ + (scene.plate ? drive_.max_plate_acceleration() : 0.0);
  plate_top_ = drive_.max_amplitude();
  now_ = start_time_ = rate_time_ = initial.time;

  auto load = [&](std::vector<double>& dst, const Eigen::ArrayXd& src) {
    dst.assign(src.data(), src.data() + n_);
  };
  load(x_, initial.x), load(y_, initial.y), load(z_, initial.z);
  load(vx_, initial.vx), load(vy_, initial.vy), load(vz_, initial.vz);
  load(wx_, initial.wx), load(wy_, initial.wy), load(wz_, initial.wz);
  t0_.assign(n_, now_);
  rest_sine_time_.assign(n_, NAN), rest_sine_.assign(n_, 0.0);
  last_collision_.assign(n_, -kInf);
  plate_clear_until_.assign(n_, -kInf);
  for (auto* a : {&vz2_integral_, &int_horizontal_, &int_fourth_, &int_rest_time_, &int_flight_vz2_})
    a->assign(n_, 0.0);
  resting_.assign(n_, 0);
  collisions_.assign(n_, 0);
  pending_.assign(n_, Pending{});
  physical_.assign(n_, Pending{});
  physical_time_.assign(n_, kInf);
  plate_cache_time_.assign(n_, -kInf);
  plate_cache_kind_.assign(n_, Kind::none);
  plate_cache_count_.assign(n_, ~std::uint64_t(0));
  plate_cache_epoch_.assign(n_, ~size_t(0));
  cells_.reset(n_, grid_.cell_count());
  calendar_.reset(n_);
  sync_.resize(n_);
  sync_.box = box_, sync_.radius = R_;

  for (int i = 0; i < n_; ++i) x_[i] = wrap_periodic(x_[i], box_), y_[i] = wrap_periodic(y_[i], box_);
  // A state handed over from the soft backend carries the overlaps of its contacts: separate them first.
  const OverlapProjection projection =
      project_overlaps(x_, y_, z_, box_, R_, scene.plate ? drive_.plate_height(now_) : -kInf);
  if (!projection.resolved) {
    std::ostringstream msg;
    msg << "initial state: the event-driven backend could not separate its overlapping spheres in "
        << projection.sweeps << " sweeps (largest displacement " << projection.max_displacement / R_
        << " R); start from shaker init, or from a state whose overlaps are smaller";
    throw InputError(msg.str());
  }
  counts_.initial_plate_projections = projection.plate_lifts;
  counts_.initial_pair_separations = projection.pair_pushes;
  initial_max_displacement_ = projection.max_displacement;
  for (int i = 0; i < n_; ++i) {
    cells_.link(i, grid_.cell_of(x_[i], y_[i]));
    if (!scene.plate) continue;
    double zp = drive_.plate_height(now_), vp = drive_.plate_velocity(now_);
    if (rests_on_plate(z_[i] - R_ - zp, R_, vz_[i] - vp, drive_.plate_acceleration(now_), g_, rest_speed_))
      resting_[i] = 1, vz_[i] = vp, z_[i] = zp + R_;
  }
  for (double t : drive_.change_times())
    if (t > now_) changes_.push_back(t);
  predict_all();
}

void EventDrivenBackend::position_at(int i, double t, double& x, double& y, double& z, double& vz) const {
  double s = t - t0_[i];
  x = x_[i] + vx_[i] * s;
  y = y_[i] + vy_[i] * s;
  if (resting_[i]) {
    plate_at(t, z, vz);
    z += R_;
  } else {
    z = flight_height(z_[i], vz_[i], s, g_);
    vz = flight_vertical_velocity(vz_[i], s, g_);
  }
}

void EventDrivenBackend::plate_at(double t, double& height, double& velocity) const {
  if (t != plate_memo_time_)
    drive_.plate_motion(t, plate_memo_height_, plate_memo_velocity_), plate_memo_time_ = t;
  height = plate_memo_height_, velocity = plate_memo_velocity_;
}

KineticIntegrals EventDrivenBackend::segment_integrals(int i, double t) const {
  const double s = t - t0_[i], a2 = vx_[i] * vx_[i], b2 = vy_[i] * vy_[i];
  KineticIntegrals k;
  k.horizontal_square = (a2 + b2) * s, k.horizontal_fourth = (a2 * a2 + b2 * b2) * s;
  double sine_t = NAN;
  if (resting_[i])
    k.vertical_square = resting_speed_square_integral(i, t, sine_t), k.with_plate_time = s;
  else
    k.vertical_square = k.gas_vertical_square = flight_vz2_integral(vz_[i], s, g_);
  return k;
}

void EventDrivenBackend::update(int i, double t) {
  double s = t - t0_[i];
  if (s == 0) return;
  const KineticIntegrals piece = segment_integrals(i, t);
  int_horizontal_[i] += piece.horizontal_square, int_fourth_[i] += piece.horizontal_fourth;
  vz2_integral_[i] += piece.vertical_square, int_rest_time_[i] += piece.with_plate_time;
  int_flight_vz2_[i] += piece.gas_vertical_square;
  x_[i] += vx_[i] * s;
  y_[i] += vy_[i] * s;
  if (resting_[i]) {
    plate_at(t, z_[i], vz_[i]);
    z_[i] += R_;
  } else {
    double v = vz_[i];
    z_[i] = flight_height(z_[i], v, s, g_);
    vz_[i] = flight_vertical_velocity(v, s, g_);
  }
  t0_[i] = t;
}

double EventDrivenBackend::plate_event(int i, Kind& kind, double band_entry) const {
  kind = Kind::none;
  if (!scene_.plate) return kInf;
  if (resting_[i]) {
    double t = drive_.next_departure(now_);
    if (t < kInf) kind = Kind::leave;
    return t;
  }
  double horizon = next_change_ < changes_.size() ? changes_[next_change_] : kInf;
  const FlightPlateGap gap{drive_, z_[i], vz_[i], t0_[i], g_, R_};
  double t = std::isnan(band_entry) ? next_plate_impact(gap, now_, plate_clear_until_[i], horizon, max_accel_)
                                    : next_plate_impact_from(gap, band_entry, horizon, max_accel_);
  if (t < kInf) kind = Kind::plate;
  return t;
}

void EventDrivenBackend::nearest_image_shift(double dx, double dy, double& sx, double& sy) const {
  const double half = 0.5 * box_;  // positions stay within a cell of [0, L): one image shift at most
  sx = dx > half ? -box_ : (dx < -half ? box_ : 0.0), sy = dy > half ? -box_ : (dy < -half ? box_ : 0.0);
}

bool EventDrivenBackend::mixed_pair_window(int i, const Here& here, int j, double& s_in,
                                           double& s_out) const {
  // Horizontal motion only: j's height (the plate's, if it rests) is not needed for the window.
  const double s = now_ - t0_[j];
  double dx = x_[j] + vx_[j] * s - here.x, dy = y_[j] + vy_[j] * s - here.y, sx, sy;
  nearest_image_shift(dx, dy, sx, sy);
  dx += sx, dy += sy;
  return horizontal_contact_window(dx, dy, vx_[j] - vx_[i], vy_[j] - vy_[i], 4 * R_ * R_, s_in, s_out);
}

double EventDrivenBackend::pair_event(int i, const Here& here, int j, double horizon) const {
  double xj, yj, zj, vzj, sx, sy;
  position_at(j, now_, xj, yj, zj, vzj);
  double dx = xj - here.x, dy = yj - here.y;
  nearest_image_shift(dx, dy, sx, sy);
  dx += sx, dy += sy;
  double dz = zj - here.z;
  double ux = vx_[j] - vx_[i], uy = vy_[j] - vy_[i], uz = vzj - here.vz;
  const double contact2 = 4 * R_ * R_;
  if (resting_[i] == resting_[j]) {
    // Both free (gravity cancels) or both on the plate (same vertical motion): relative motion is linear.
    double s = linear_contact_time(dx * dx + dy * dy + dz * dz, dx * ux + dy * uy + dz * uz,
                                   ux * ux + uy * uy + uz * uz, contact2);
    return now_ + s;
  }
  // One on the plate, one in flight: the vertical gap is a parabola against a cosine; search safely, and only
  // while they are horizontally within reach.
  double s_in, s_out;
  if (!horizontal_contact_window(dx, dy, ux, uy, contact2, s_in, s_out)) return kInf;
  double end = std::min({horizon, now_ + 0.25 * drive_.period(), now_ + s_out});
  if (end <= now_ + s_in) return kInf;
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
  double start = now_ + s_in;
  gap(start, f, df);
  if (f <= tol) {
    if (df < 0) return start;
    start += (df + 1e-300) / M;
    gap(start, f, df);
  }
  RootSearch r = first_root_from(gap, start, f, df, end, M, tol);
  return r.found ? r.time : kInf;
}

template <class Cells, class BeforeMixed>
void EventDrivenBackend::search_pairs(int i, const Here& here, const Cells& cells, int count, double& best,
                                      Pending& event, BeforeMixed&& before_mixed) {
  // A mixed pair needs the search horizon only while it could still touch beyond it.
  bool mixed = false, beyond_horizon = false;
  const double cap = now_ + 0.25 * drive_.period();
  cells_.for_each_in(cells, count, [&](int j) {
    if (j == i) return;
    if (resting_[i] != resting_[j]) {
      double s_in, s_out;
      if (mixed_pair_window(i, here, j, s_in, s_out)) mixed = true, beyond_horizon |= now_ + s_out > cap;
      return;
    }
    double t = pair_event(i, here, j, best);
    if (t < best) best = t, event = {Kind::pair, 0, j, collisions_[j]};
  });
  before_mixed();
  if (!mixed) return;
  if (beyond_horizon && best > cap) best = cap, event = {Kind::search_horizon, 0, -1, 0};
  cells_.for_each_in(cells, count, [&](int j) {
    if (j == i || resting_[i] == resting_[j]) return;
    double t = pair_event(i, here, j, best);
    if (t < best) best = t, event = {Kind::pair, 0, j, collisions_[j]};
  });
}

void EventDrivenBackend::schedule(int i, const Here& here) {
  // Cell crossings: the cell index is authoritative, positions are kept in that cell's frame.
  double best = physical_time_[i];
  Pending event = physical_[i];
  const int n = grid_.cells_per_side();
  if (n > 1) {
    const double cs = grid_.cell_size();
    const int cx = cells_.cell[i] % n, cy = cells_.cell[i] / n;
    auto consider = [&](double v, double pos, int c, std::int8_t plus, std::int8_t minus) {
      if (v > 0) {
        double t = now_ + std::max(0.0, ((c + 1) * cs - pos) / v);
        if (t < best) best = t, event = {Kind::cell, plus, -1, 0};
      } else if (v < 0) {
        double t = now_ + std::max(0.0, (c * cs - pos) / v);
        if (t < best) best = t, event = {Kind::cell, minus, -1, 0};
      }
    };
    consider(vx_[i], here.x, cx, 0, 1);
    consider(vy_[i], here.y, cy, 2, 3);
  }
  pending_[i] = event;
  calendar_.set(i, best);
}

void EventDrivenBackend::predict(int i) {
  Here here;
  position_at(i, now_, here.x, here.y, here.z, here.vz);
  // The plate event depends only on the sphere's own trajectory: a cell crossing or a stale partner does not
  // change it, so it is kept per trajectory (collisions_) and drive segment. A flight's impact is searched
  // only when it could come first: until then the cache holds the time the flight comes down to the plate's
  // largest height, a lower bound (Kind::plate_not_before).
  double band_entry_now = NAN;  // the bound when computed at now_ (the impact search then starts from it)
  if (plate_cache_count_[i] != collisions_[i] || plate_cache_epoch_[i] != next_change_ ||
      plate_cache_time_[i] < now_) {
    if (scene_.plate && !resting_[i]) {
      band_entry_now = plate_cache_time_[i] =
          plate_band_entry({drive_, z_[i], vz_[i], t0_[i], g_, R_}, now_, plate_clear_until_[i], max_accel_);
      plate_cache_kind_[i] = Kind::plate_not_before;
    } else {
      Kind kind;
      plate_cache_time_[i] = plate_event(i, kind);
      plate_cache_kind_[i] = kind;
    }
    plate_cache_count_[i] = collisions_[i];
    plate_cache_epoch_[i] = next_change_;
  }
  double best = kInf;
  Pending event;
  if (plate_cache_kind_[i] != Kind::plate_not_before && plate_cache_time_[i] < best)
    best = plate_cache_time_[i], event = {plate_cache_kind_[i], 0, -1, 0};
  int count;
  const auto& cells = grid_.neighbour_table(cells_.cell[i], count);
  // The impact is searched after the exact pairs (which need no horizon) and before the mixed pairs (whose
  // search stops at the best so far, which must then include the plate).
  search_pairs(i, here, cells, count, best, event, [&] {
    if (plate_cache_kind_[i] != Kind::plate_not_before || plate_cache_time_[i] >= best) return;
    Kind kind;
    plate_cache_time_[i] = plate_event(i, kind, band_entry_now);
    plate_cache_kind_[i] = kind;
    if (plate_cache_time_[i] < best) best = plate_cache_time_[i], event = {kind, 0, -1, 0};
  });
  physical_[i] = event, physical_time_[i] = best;
  schedule(i, here);
}

void EventDrivenBackend::predict_after_crossing(int i, int direction) {
  const Pending& kept = physical_[i];
  if (kept.kind == Kind::pair && collisions_[kept.partner] != kept.partner_count) return predict(i);
  Here here;
  position_at(i, now_, here.x, here.y, here.z, here.vz);
  // The row or column of three cells that the crossing brought into the block.
  const int n = grid_.cells_per_side(), cx = cells_.cell[i] % n, cy = cells_.cell[i] / n;
  std::array<int, 3> cells;
  for (int k = -1; k <= 1; ++k)
    cells[k + 1] = direction < 2 ? grid_.cell_at(cx + (direction == 0 ? 1 : -1), cy + k)
                                 : grid_.cell_at(cx + k, cy + (direction == 2 ? 1 : -1));
  double best = physical_time_[i];
  Pending event = kept;
  // A plate bound above the kept minimum stays above the new one.
  search_pairs(i, here, cells, 3, best, event, [] {});
  physical_[i] = event, physical_time_[i] = best;
  schedule(i, here);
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
  if (tc_elastic(now_, last_collision_[i], last_collision_[j], tc_))
    e = 1, beta = -1, ++counts_.remedy_tc_elastic;
  SphereVelocity a{{vx_[i], vy_[i], vz_[i]}, {wx_[i], wy_[i], wz_[i]}};
  SphereVelocity b{{vx_[j], vy_[j], vz_[j]}, {wx_[j], wy_[j], wz_[j]}};
  collide_pair(a, b, n, R_, e, beta, scene_.mu);
  // A sphere leaning on or supported by another cannot stay in contact in hard-sphere dynamics: gravity
  // and the plate would make the pair collide again at once, forever.
  if (double boost = min_rebound_boost(n.z(), (b.v - a.v).dot(n), rest_speed_, scene_.leaning_nz);
      boost > 0) {
    Eigen::Vector3d kick = 0.5 * boost * n;
    a.v -= kick, b.v += kick;
    ++counts_.remedy_min_rebound;
  }
  vx_[i] = a.v.x(), vy_[i] = a.v.y(), vz_[i] = a.v.z(), wx_[i] = a.w.x(), wy_[i] = a.w.y(), wz_[i] = a.w.z();
  vx_[j] = b.v.x(), vy_[j] = b.v.y(), vz_[j] = b.v.z(), wx_[j] = b.w.x(), wy_[j] = b.w.y(), wz_[j] = b.w.z();
  double clearance[2] = {-kInf, -kInf};  // plate_clear_until_ of i and j after the collision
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
  collide_plate(s, vp, R_, e_wall_, beta_wall_, scene_.mu);
  vx_[i] = s.v.x(), vy_[i] = s.v.y(), vz_[i] = s.v.z(), wx_[i] = s.w.x(), wy_[i] = s.w.y(), wz_[i] = s.w.z();
  if (rests_on_plate(
          z_[i] - R_ - zp, R_, vz_[i] - vp, [&] { return drive_.plate_acceleration(now_); }, g_,
          rest_speed_)) {
    resting_[i] = 1, vz_[i] = vp, z_[i] = zp + R_;
    ++counts_.remedy_rest_on_plate;
  }
  plate_clear_until_[i] = resting_[i] ? -kInf : plate_clearance(i, zp, vp);
  ++collisions_[i];
  ++counts_.plate_collisions;
  predict(i);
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
      ++counts_.drive_changes;
      predict_all();
      continue;
    }
    int i = calendar_.top();
    now_ = te;
    ++counts_.events;
    const Pending p = pending_[i];
    recent_[counts_.events % recent_.size()] = {now_, i, p.kind == Kind::pair ? p.partner : -1,
                                                static_cast<int>(p.kind)};
    switch (p.kind) {
      case Kind::pair:
        if (collisions_[p.partner] != p.partner_count) {
          ++counts_.stale_events;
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
      case Kind::search_horizon:
        ++counts_.rechecks;
        predict(i);
        break;
      case Kind::none:
        calendar_.set(i, kInf);
        break;
      case Kind::plate_not_before:  // a bound, never scheduled
        throw std::logic_error("EventDrivenBackend: a plate bound was scheduled as an event");
    }
    if ((counts_.events & 0xFFFF) == 0) check_rate();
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

namespace {
// position_at for everyone, without its branch. A function of its own because GCC honours __restrict on
// parameters, not on local pointers, and without it gives up the loop for its 38 aliasing checks.
void positions_now(int n, double t, double g, double R, double box, double plate_height,
                   double plate_velocity, const double* __restrict t0, const double* __restrict x0,
                   const double* __restrict y0, const double* __restrict z0, const double* __restrict vx,
                   const double* __restrict vy, const double* __restrict vz0,
                   const std::uint8_t* __restrict rest, double* __restrict x, double* __restrict y,
                   double* __restrict z, double* __restrict vx_now, double* __restrict vy_now,
                   double* __restrict vz) {
  for (int i = 0; i < n; ++i) {
    const double s = t - t0[i];
    const int rests = rest[i];
    const double zf = flight_height(z0[i], vz0[i], s, g), vzf = flight_vertical_velocity(vz0[i], s, g);
    x[i] = wrap_periodic(x0[i] + vx[i] * s, box), y[i] = wrap_periodic(y0[i] + vy[i] * s, box);
    z[i] = rests ? plate_height + R : zf;
    vx_now[i] = vx[i], vy_now[i] = vy[i], vz[i] = rests ? plate_velocity : vzf;
  }
}
}  // namespace

const State& EventDrivenBackend::state() {
  if (sync_time_ == now_) return sync_;
  double zp = 0, vp = 0;
  if (scene_.plate) plate_at(now_, zp, vp);
  positions_now(n_, now_, g_, R_, box_, zp, vp, t0_.data(), x_.data(), y_.data(), z_.data(), vx_.data(),
                vy_.data(), vz_.data(), resting_.data(), sync_.x.data(), sync_.y.data(), sync_.z.data(),
                sync_.vx.data(), sync_.vy.data(), sync_.vz.data());
  // Smooth spheres never change their spin (collision_rules.cpp), so their copy is made once.
  if (spins_change_ || !spins_synced_) {
    std::copy(wx_.begin(), wx_.end(), sync_.wx.data()), std::copy(wy_.begin(), wy_.end(), sync_.wy.data());
    std::copy(wz_.begin(), wz_.end(), sync_.wz.data());
    spins_synced_ = true;
  }
  sync_.time = now_;
  sync_time_ = now_;
  return sync_;
}

double EventDrivenBackend::resting_speed_square_integral(int i, double t, double& sine_t) const {
  if (!drive_.speed_square_integral_from_sines()) return drive_.plate_speed_square_integral(t0_[i], t);
  // Off the ramp: sin(2 omega t) once per call, sin(2 omega t0) once per rest. In the cluster phase most of
  // the layer rests, and these two sines at every slot end were an eighth of a run.
  if (std::isnan(sine_t)) sine_t = drive_.double_phase_sine(t);
  if (rest_sine_time_[i] != t0_[i])
    rest_sine_time_[i] = t0_[i], rest_sine_[i] = drive_.double_phase_sine(t0_[i]);
  return drive_.plate_speed_square_integral(t0_[i], t, rest_sine_[i], sine_t);
}

KineticIntegrals EventDrivenBackend::kinetic_integrals() const {
  // Each sphere's integral up to t0 plus its open segment to now, summed in sphere order. The terms are
  // formed a block at a time in a vectorised pass (flights; spheres on the plate patched after, their plate
  // integral needs a sine each), then summed in that same order, so the sum is the same as one scalar loop's.
  KineticIntegrals k;
  constexpr int kBlock = 64;
  double h2[kBlock], h4[kBlock], v2[kBlock], rest_time[kBlock], gas_v2[kBlock];
  const double t = now_, g = g_;
  double sine_t = NAN;  // sin(2 omega t), once a sphere rests
  for (int start = 0; start < n_; start += kBlock) {
    const int count = std::min(kBlock, n_ - start);
    const double *__restrict t0 = t0_.data() + start, *__restrict vx = vx_.data() + start,
                             *__restrict vy = vy_.data() + start, *__restrict vz = vz_.data() + start,
                             *__restrict ih = int_horizontal_.data() + start,
                             *__restrict i4 = int_fourth_.data() + start,
                             *__restrict iv = vz2_integral_.data() + start,
                             *__restrict ir = int_rest_time_.data() + start,
                             *__restrict ig = int_flight_vz2_.data() + start;
    const std::uint8_t* __restrict rest = resting_.data() + start;
    int resting = 0;
    for (int b = 0; b < count; ++b) {
      const double s = t - t0[b], a2 = vx[b] * vx[b], b2 = vy[b] * vy[b];
      const bool rests = rest[b];
      const double flight = flight_vz2_integral(vz[b], s, g);
      h2[b] = ih[b] + (a2 + b2) * s, h4[b] = i4[b] + (a2 * a2 + b2 * b2) * s;
      v2[b] = iv[b] + (rests ? 0.0 : flight);
      rest_time[b] = ir[b] + (rests ? s : 0.0);
      gas_v2[b] = ig[b] + (rests ? 0.0 : flight);
      resting += rests;
    }
    for (int b = 0; resting > 0 && b < count; ++b)
      if (rest[b]) v2[b] = iv[b] + resting_speed_square_integral(start + b, t, sine_t), --resting;
    for (int b = 0; b < count; ++b) {
      k.horizontal_square += h2[b], k.horizontal_fourth += h4[b], k.vertical_square += v2[b];
      k.with_plate_time += rest_time[b], k.gas_vertical_square += gas_v2[b];
    }
  }
  return k;
}

Counters EventDrivenBackend::counters() const {
  Counters c;
  for (const auto& [name, field] : EventCounts::fields) c[name] = double(counts_.*field);
  c["collisions"] =
      double(counts_.pair_collisions + counts_.plate_collisions);  // the physics among the events
  // Each remedy's share of the events it could touch: pair collisions (TC, minimum rebound, horizontal
  // parting) and plate impacts (rest on the plate).
  auto share = [](std::uint64_t used, std::uint64_t could) {
    return could ? double(used) / double(could) : 0.0;
  };
  c["remedy_tc_elastic_fraction"] = share(counts_.remedy_tc_elastic, counts_.pair_collisions);
  c["remedy_min_rebound_fraction"] = share(counts_.remedy_min_rebound, counts_.pair_collisions);
  c["remedy_horizontal_parting_fraction"] = share(counts_.remedy_horizontal_parting, counts_.pair_collisions);
  c["remedy_rest_on_plate_fraction"] = share(counts_.remedy_rest_on_plate, counts_.plate_collisions);
  c["initial_max_displacement_over_R"] = initial_max_displacement_ / R_;
  c["restitution_pair"] = e_;
  c["restitution_wall"] = e_wall_;
  c["tangential_restitution_pair"] = beta_;  // -1: smooth
  c["tangential_restitution_wall"] = beta_wall_;
  c["tc_model_s"] = tc_;
  c["rest_speed_m_s"] = rest_speed_;
  return c;
}

}  // namespace shaker
