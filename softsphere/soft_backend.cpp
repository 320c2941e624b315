#include "softsphere/soft_backend.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/cell_grid.hpp"
#include "core/error.hpp"
#include "core/spring_dashpot.hpp"

namespace shaker {

namespace {
// An overlap deeper than this fraction of R means the time step or the stiffness is wrong for the impact
// speeds.
constexpr double kMaxOverlapFraction = 0.5;
}  // namespace

SoftSphereBackend::SoftSphereBackend(const Scene& scene, const State& initial)
    : scene_(scene),
      drive_(scene),
      n_(initial.size()),
      box_(initial.box),
      R_(scene.R),
      g_(scene.g),
      Y_(scene.Y),
      gamma_n_(scene.gamma_n),
      gamma_s_(scene.gamma_s),
      max_overlap_(kMaxOverlapFraction * scene.R),
      grid_(initial.box, 2 * scene.R + scene.skin * scene.R) {
  dt_ = fitted_time_step(scene);
  cutoff_ = 2 * R_ + scene.skin * R_;
  half_skin2_ = 0.25 * scene.skin * R_ * scene.skin * R_;
  if (box_ < 2 * cutoff_) {
    std::ostringstream msg;
    msg << "scene: box side L = " << box_ << " m is below twice the neighbour cutoff 2R + skin = " << cutoff_
        << " m; lower rho or N is too small for a periodic box";
    throw InputError(msg.str());
  }
  time_ = initial.time;
  auto load = [&](std::vector<double>& dst, const Eigen::ArrayXd& src) {
    dst.assign(src.data(), src.data() + n_);
  };
  load(x_, initial.x), load(y_, initial.y), load(z_, initial.z);
  load(vx_, initial.vx), load(vy_, initial.vy), load(vz_, initial.vz);
  load(wx_, initial.wx), load(wy_, initial.wy), load(wz_, initial.wz);
  sorted_x_.assign(n_, 0.0), sorted_y_.assign(n_, 0.0), sorted_z_.assign(n_, 0.0);
  for (auto* a : {&ax_, &ay_, &az_, &bx_, &by_, &bz_})
    for (auto& buffer : *a) buffer.assign(n_, 0.0);
  sync_.resize(n_);
  sync_.box = box_;
  sync_.radius = R_;

  const bool rotation = gamma_s_ > 0, plate = scene.plate, clip = scene.clip_normal_force;
  const bool spin = scene.tangential_velocity == TangentialVelocity::contact_point;
  using Self = SoftSphereBackend;
  // 16 instances, one chosen here; the force evaluation with them is selected the same way.
  static constexpr StepFn table[16] = {
      &Self::step<false, false, false, false>, &Self::step<false, false, false, true>,
      &Self::step<false, false, true, false>,  &Self::step<false, false, true, true>,
      &Self::step<false, true, false, false>,  &Self::step<false, true, false, true>,
      &Self::step<false, true, true, false>,   &Self::step<false, true, true, true>,
      &Self::step<true, false, false, false>,  &Self::step<true, false, false, true>,
      &Self::step<true, false, true, false>,   &Self::step<true, false, true, true>,
      &Self::step<true, true, false, false>,   &Self::step<true, true, false, true>,
      &Self::step<true, true, true, false>,    &Self::step<true, true, true, true>};
  step_fn_ = table[rotation * 8 + plate * 4 + clip * 2 + spin];

  rebuild_neighbours();
  // a(0) from the synchronised initial velocities.
  using ForceFn = void (Self::*)(double, double);
  static constexpr ForceFn force_table[16] = {
      &Self::forces<false, false, false, false>, &Self::forces<false, false, false, true>,
      &Self::forces<false, false, true, false>,  &Self::forces<false, false, true, true>,
      &Self::forces<false, true, false, false>,  &Self::forces<false, true, false, true>,
      &Self::forces<false, true, true, false>,   &Self::forces<false, true, true, true>,
      &Self::forces<true, false, false, false>,  &Self::forces<true, false, false, true>,
      &Self::forces<true, false, true, false>,   &Self::forces<true, false, true, true>,
      &Self::forces<true, true, false, false>,   &Self::forces<true, true, false, true>,
      &Self::forces<true, true, true, false>,    &Self::forces<true, true, true, true>};
  (this->*force_table[rotation * 8 + plate * 4 + clip * 2 + spin])(time_, 0.0);
  cur_ = 1 - cur_;
  check_watchdogs();
}

double SoftSphereBackend::fitted_time_step(const Scene& scene) {
  // Whole number of steps per sample interval, so samples fall exactly on the step grid.
  double interval = 1.0 / (scene.nu * scene.samples_per_cycle);
  return interval / std::ceil(interval / shaker::time_step(scene) * (1 - 1e-12));
}

void SoftSphereBackend::rebuild_neighbours() {
  for (int i = 0; i < n_; ++i) {
    x_[i] = wrap_periodic(x_[i], box_);
    y_[i] = wrap_periodic(y_[i], box_);
  }
  x_ref_ = x_, y_ref_ = y_, z_ref_ = z_;
  grid_.bin(x_.data(), y_.data(), n_);
  pair_i_.clear(), pair_j_.clear(), shift_x_.clear(), shift_y_.clear();
  const double rc2 = cutoff_ * cutoff_;
  const std::vector<int>& order = grid_.order();
  // Positions gathered in cell order, so that the searches below run over contiguous memory.
  for (int k = 0; k < n_; ++k) {
    int i = order[k];
    sorted_x_[k] = x_[i], sorted_y_[k] = y_[i], sorted_z_[k] = z_[i];
  }
  auto add = [&](int a, int b, double sx, double sy) {
    int i = order[a], j = order[b];
    if (i > j) std::swap(i, j), sx = -sx, sy = -sy;  // fixed orientation keeps the force sums reproducible
    pair_i_.push_back(i), pair_j_.push_back(j), shift_x_.push_back(sx), shift_y_.push_back(sy);
  };
  auto search = [&](int a_begin, int a_end, int b_begin, int b_end, double sx, double sy, bool same) {
    for (int a = a_begin; a < a_end; ++a) {
      const double xa = sorted_x_[a] - sx, ya = sorted_y_[a] - sy, za = sorted_z_[a];
      for (int b = same ? a + 1 : b_begin; b < b_end; ++b) {
        double rx = sorted_x_[b] - xa, ry = sorted_y_[b] - ya, rz = sorted_z_[b] - za;
        if (rx * rx + ry * ry + rz * rz < rc2) add(a, b, sx, sy);
      }
    }
  };
  const int n = grid_.cells_per_side();
  if (n >= 3) {
    // Half stencil: the cell itself and its E, NE, N, NW neighbours visit every close pair once. The periodic
    // image shift is a property of the neighbouring cell, not of the pair.
    static constexpr int offsets[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
    for (int cy = 0; cy < n; ++cy)
      for (int cx = 0; cx < n; ++cx) {
        const int c = cy * n + cx, begin = grid_.start(c), end = grid_.start(c + 1);
        if (begin == end) continue;
        search(begin, end, begin, end, 0, 0, true);
        for (const auto& o : offsets) {
          int ox = cx + o[0], oy = cy + o[1];
          double sx = 0, sy = 0;
          if (ox == n) ox = 0, sx = box_;
          if (ox < 0) ox = n - 1, sx = -box_;
          if (oy == n) oy = 0, sy = box_;
          const int other = oy * n + ox;
          search(begin, end, grid_.start(other), grid_.start(other + 1), sx, sy, false);
        }
      }
  } else {
    // Two cells per side (the constructor refuses fewer): compare all pairs with the minimum image.
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        double rx = sorted_x_[b] - sorted_x_[a], ry = sorted_y_[b] - sorted_y_[a];
        double sx = -box_ * std::round(rx / box_), sy = -box_ * std::round(ry / box_);
        rx += sx, ry += sy;
        double rz = sorted_z_[b] - sorted_z_[a];
        if (rx * rx + ry * ry + rz * rz < rc2) add(a, b, sx, sy);
      }
  }
  ++rebuilds_;
}

namespace {
// Gravity plus the plate's spring-dashpot and viscous friction on one sphere, branch-free so that the
// particle loop vectorises. v*, w* are the (predicted) velocities at the time of the force.
template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip>
inline void plate_and_gravity(double z, double vx, double vy, double vz, double wx, double wy, double zp,
                              double vzp, double R, double Y, double gn, double gs, double g, double& ax,
                              double& ay, double& az, double& bx, double& by, double& touching_count,
                              double overlap_bound, double& too_deep) {
  ax = 0, ay = 0, az = -g, bx = 0, by = 0;
  if constexpr (kPlate) {
    double overlap = R - (z - zp);
    bool touching = overlap > 0;
    double f = Y * overlap + gn * (vzp - vz);
    if constexpr (kClip) f = f > 0 ? f : 0.0;
    az += touching ? f : 0.0;
    // Counts as double sums: the reductions GCC vectorises on this target (int and max reductions it does
    // not).
    touching_count += touching ? 1.0 : 0.0;
    too_deep += overlap > overlap_bound ? 1.0 : 0.0;
    if constexpr (kRotation) {
      const double lever = z - zp;  // centre to the contact point on the plate
      double ux = vx, uy = vy;
      if constexpr (kSpinSlip) ux -= lever * wy, uy += lever * wx;
      double ftx = touching ? -gs * ux : 0.0, fty = touching ? -gs * uy : 0.0;
      ax = ftx, ay = fty;
      const double gain = 2.5 * lever / (R * R);  // m lever / I for the torque (-lever z) x F_t
      bx = gain * fty, by = -gain * ftx;
    }
  }
}
}  // namespace

template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip>
void SoftSphereBackend::forces(double t, double c) {
  // Full force evaluation at the present positions (used once, for a(0)); the time steps fuse the plate part
  // into the drift loop instead.
  const int nxt = 1 - cur_;
  const double zp = kPlate ? drive_.plate_height(t) : 0.0, vzp = kPlate ? drive_.plate_velocity(t) : 0.0;
  double touching = 0, too_deep = 0, unused_b = 0;
  for (int i = 0; i < n_; ++i) {
    plate_and_gravity<kRotation, kPlate, kClip, kSpinSlip>(
        z_[i], vx_[i] + c * ax_[cur_][i], vy_[i] + c * ay_[cur_][i], vz_[i] + c * az_[cur_][i],
        wx_[i] + c * bx_[cur_][i], wy_[i] + c * by_[cur_][i], zp, vzp, R_, Y_, gamma_n_, gamma_s_, g_,
        ax_[nxt][i], ay_[nxt][i], az_[nxt][i], kRotation ? bx_[nxt][i] : unused_b,
        kRotation ? by_[nxt][i] : unused_b, touching, max_overlap_, too_deep);
    if constexpr (kRotation) bz_[nxt][i] = 0.0;
  }
  wall_contact_steps_ += static_cast<long long>(touching);
  if (too_deep > 0) note_wall_overlap(t, zp);
  pair_forces<kRotation, kClip, kSpinSlip>(t, c);
}

void SoftSphereBackend::note_wall_overlap(double t, double zp) {
  for (int i = 0; i < n_; ++i) {
    double overlap = R_ - (z_[i] - zp);
    if (overlap > deepest_overlap_)
      deepest_overlap_ = overlap, deepest_time_ = t, deepest_partner_ = -1, deepest_particle_ = i;
  }
}

template <bool kRotation, bool kClip, bool kSpinSlip>
void SoftSphereBackend::pair_forces(double t, double c) {
  // Adds pair contacts from the Verlet list to buffer 1 - cur_, with velocities predicted as v + c a_old.
  // Few pairs touch per step, so a plain scalar loop.
  const int nxt = 1 - cur_;
  const double* __restrict oax = ax_[cur_].data();
  const double* __restrict oay = ay_[cur_].data();
  const double* __restrict oaz = az_[cur_].data();
  const double* __restrict obx = bx_[cur_].data();
  const double* __restrict oby = by_[cur_].data();
  const double* __restrict obz = bz_[cur_].data();
  double* __restrict ax = ax_[nxt].data();
  double* __restrict ay = ay_[nxt].data();
  double* __restrict az = az_[nxt].data();
  double* __restrict bx = bx_[nxt].data();
  double* __restrict by = by_[nxt].data();
  double* __restrict bz = bz_[nxt].data();
  const double* __restrict x = x_.data();
  const double* __restrict y = y_.data();
  const double* __restrict z = z_.data();
  const double* __restrict vx = vx_.data();
  const double* __restrict vy = vy_.data();
  const double* __restrict vz = vz_.data();
  const double* __restrict wx = wx_.data();
  const double* __restrict wy = wy_.data();
  const double* __restrict wz = wz_.data();
  const double R = R_, Y = Y_, gn = gamma_n_, gs = gamma_s_;
  const double spin_per_torque = 2.5 / (R * R);  // m / I
  const int pairs = static_cast<int>(pair_i_.size());
  const double contact2 = 4 * R * R;
  for (int p = 0; p < pairs; ++p) {
    const int i = pair_i_[p], j = pair_j_[p];
    double rx = x[j] + shift_x_[p] - x[i], ry = y[j] + shift_y_[p] - y[i], rz = z[j] - z[i];
    double d2 = rx * rx + ry * ry + rz * rz;
    if (d2 >= contact2) continue;
    ++pair_contact_steps_;
    double d = std::sqrt(d2), inv = 1.0 / d;
    double nx = rx * inv, ny = ry * inv, nz = rz * inv;  // from i to j
    double overlap = 2 * R - d;
    if (overlap > deepest_overlap_)
      deepest_overlap_ = overlap, deepest_particle_ = i, deepest_partner_ = j, deepest_time_ = t;
    // Velocity of i relative to j, predicted at t.
    double ux = (vx[i] + c * oax[i]) - (vx[j] + c * oax[j]);
    double uy = (vy[i] + c * oay[i]) - (vy[j] + c * oay[j]);
    double uz = (vz[i] + c * oaz[i]) - (vz[j] + c * oaz[j]);
    double approach = ux * nx + uy * ny + uz * nz;
    double fn = Y * overlap + gn * approach;  // along -n on i
    if constexpr (kClip) fn = fn > 0 ? fn : 0.0;
    double fx = -fn * nx, fy = -fn * ny, fz = -fn * nz;
    if constexpr (kRotation) {
      // Lever arm d/2 from each centre to the contact point (R minus half the overlap): with it the torques
      // conserve angular momentum exactly; with R they would not, by overlap x F_t.
      const double lever = 0.5 * d;
      double sx = ux, sy = uy, sz = uz;
      if constexpr (kSpinSlip) {
        // + lever (w_i + w_j) x n: the slip of the contact point
        double ox = wx[i] + c * obx[i] + wx[j] + c * obx[j];
        double oy = wy[i] + c * oby[i] + wy[j] + c * oby[j];
        double oz = wz[i] + c * obz[i] + wz[j] + c * obz[j];
        sx += lever * (oy * nz - oz * ny);
        sy += lever * (oz * nx - ox * nz);
        sz += lever * (ox * ny - oy * nx);
      }
      double sn = sx * nx + sy * ny + sz * nz;
      double ftx = -gs * (sx - sn * nx), fty = -gs * (sy - sn * ny), ftz = -gs * (sz - sn * nz);
      fx += ftx, fy += fty, fz += ftz;
      // Both spheres get the torque (lever n) x F_t(i) / I.
      const double gain = spin_per_torque * lever;
      double tx = gain * (ny * ftz - nz * fty);
      double ty = gain * (nz * ftx - nx * ftz);
      double tz = gain * (nx * fty - ny * ftx);
      bx[i] += tx, by[i] += ty, bz[i] += tz;
      bx[j] += tx, by[j] += ty, bz[j] += tz;
    }
    ax[i] += fx, ay[i] += fy, az[i] += fz;
    ax[j] -= fx, ay[j] -= fy, az[j] -= fz;
  }
}

template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip>
void SoftSphereBackend::step(double h) {
  // One fused pass: kick, drift, displacement since the list build, gravity and the plate at t + h.
  const double kick = pending_kick_ + 0.5 * h, c = 0.5 * h;
  const double t = time_ + h;
  const double zp = kPlate ? drive_.plate_height(t) : 0.0, vzp = kPlate ? drive_.plate_velocity(t) : 0.0;
  const int nxt = 1 - cur_;
  const double* __restrict oax = ax_[cur_].data();
  const double* __restrict oay = ay_[cur_].data();
  const double* __restrict oaz = az_[cur_].data();
  const double* __restrict obx = bx_[cur_].data();
  const double* __restrict oby = by_[cur_].data();
  const double* __restrict obz = bz_[cur_].data();
  double* __restrict ax = ax_[nxt].data();
  double* __restrict ay = ay_[nxt].data();
  double* __restrict az = az_[nxt].data();
  double* __restrict bx = bx_[nxt].data();
  double* __restrict by = by_[nxt].data();
  double* __restrict bz = bz_[nxt].data();
  double* __restrict x = x_.data();
  double* __restrict y = y_.data();
  double* __restrict z = z_.data();
  double* __restrict vx = vx_.data();
  double* __restrict vy = vy_.data();
  double* __restrict vz = vz_.data();
  double* __restrict wx = wx_.data();
  double* __restrict wy = wy_.data();
  double* __restrict wz = wz_.data();
  const double* __restrict xr = x_ref_.data();
  const double* __restrict yr = y_ref_.data();
  const double* __restrict zr = z_ref_.data();
  const double R = R_, Y = Y_, gn = gamma_n_, gs = gamma_s_, g = g_;
  const double half_skin2 = half_skin2_, overlap_bound = max_overlap_;
  double moved_far = 0, too_deep = 0, touching = 0;
  const int n = n_;
#pragma omp simd reduction(+ : moved_far, too_deep, touching)
  for (int i = 0; i < n; ++i) {
    double vxi = vx[i] + kick * oax[i], vyi = vy[i] + kick * oay[i], vzi = vz[i] + kick * oaz[i];
    double xi = x[i] + h * vxi, yi = y[i] + h * vyi, zi = z[i] + h * vzi;
    vx[i] = vxi, vy[i] = vyi, vz[i] = vzi, x[i] = xi, y[i] = yi, z[i] = zi;
    double dx = xi - xr[i], dy = yi - yr[i], dz = zi - zr[i];
    double d2 = dx * dx + dy * dy + dz * dz;
    moved_far += d2 > half_skin2 ? 1.0 : 0.0;
    double wxi = 0, wyi = 0;
    if constexpr (kRotation) {
      wxi = wx[i] + kick * obx[i], wyi = wy[i] + kick * oby[i];
      wx[i] = wxi, wy[i] = wyi, wz[i] += kick * obz[i];
    }
    double bxi, byi;
    plate_and_gravity<kRotation, kPlate, kClip, kSpinSlip>(
        zi, vxi + c * oax[i], vyi + c * oay[i], vzi + c * oaz[i], wxi + c * (kRotation ? obx[i] : 0.0),
        wyi + c * (kRotation ? oby[i] : 0.0), zp, vzp, R, Y, gn, gs, g, ax[i], ay[i], az[i], bxi, byi,
        touching, overlap_bound, too_deep);
    if constexpr (kRotation) bx[i] = bxi, by[i] = byi, bz[i] = 0.0;
  }
  time_ = t;
  wall_contact_steps_ += static_cast<long long>(touching);
  if (too_deep > 0) note_wall_overlap(t, zp);
  if (moved_far > 0) rebuild_neighbours();
  pair_forces<kRotation, kClip, kSpinSlip>(t, c);
  cur_ = nxt;
  pending_kick_ = c;
  ++steps_;
}

void SoftSphereBackend::advance_to(double t) {
  if (t < time_ - 1e-12 * std::max(1.0, std::abs(t)))
    throw std::logic_error("SoftSphereBackend::advance_to: time runs backwards");
  double span = t - time_;
  long long whole = static_cast<long long>(std::floor(span / dt_ + 1e-6));
  for (long long k = 0; k < whole; ++k) {
    (this->*step_fn_)(dt_);
    if ((k & 1023) == 1023) check_watchdogs();
  }
  double rest = t - time_;
  if (rest > 1e-9 * dt_) (this->*step_fn_)(rest);
  time_ = t;  // removes the rounding of the summed steps
  check_watchdogs();
}

void SoftSphereBackend::check_watchdogs() {
  if (deepest_overlap_ > max_overlap_) {
    std::ostringstream msg;
    msg << "soft-sphere watchdog: overlap " << deepest_overlap_ / R_ << " R of sphere " << deepest_particle_;
    if (deepest_partner_ >= 0)
      msg << " with sphere " << deepest_partner_;
    else
      msg << " with the plate";
    msg << " at t = " << deepest_time_ << " s exceeds " << kMaxOverlapFraction
        << " R: the impact is too fast for Y (raise Y) or the time step too long (lower dt)";
    throw IntegrityError(msg.str());
  }
  for (int i = 0; i < n_; ++i)
    if (!std::isfinite(x_[i] + y_[i] + z_[i] + vx_[i] + vy_[i] + vz_[i] + wx_[i] + wy_[i] + wz_[i])) {
      std::ostringstream msg;
      msg << "soft-sphere watchdog: sphere " << i << " has a non-finite position or velocity at t = " << time_
          << " s; the time step is unstable for this scene (lower dt)";
      throw IntegrityError(msg.str());
    }
}

const State& SoftSphereBackend::state() {
  if (sync_time_ == time_) return sync_;
  const double c = pending_kick_;
  const auto& ax = ax_[cur_];
  const auto& ay = ay_[cur_];
  const auto& az = az_[cur_];
  for (int i = 0; i < n_; ++i) {
    sync_.x[i] = wrap_periodic(x_[i], box_);
    sync_.y[i] = wrap_periodic(y_[i], box_);
    sync_.z[i] = z_[i];
    sync_.vx[i] = vx_[i] + c * ax[i];
    sync_.vy[i] = vy_[i] + c * ay[i];
    sync_.vz[i] = vz_[i] + c * az[i];
    sync_.wx[i] = wx_[i] + c * bx_[cur_][i];
    sync_.wy[i] = wy_[i] + c * by_[cur_][i];
    sync_.wz[i] = wz_[i] + c * bz_[cur_][i];
  }
  sync_.time = time_;
  sync_time_ = time_;
  return sync_;
}

Counters SoftSphereBackend::counters() const {
  return {{"steps", double(steps_)},
          {"particle_steps", double(steps_) * n_},
          {"neighbour_rebuilds", double(rebuilds_)},
          {"pair_contact_steps", double(pair_contact_steps_)},
          {"wall_contact_steps", double(wall_contact_steps_)},
          {"deepest_overlap_over_R", deepest_overlap_ / R_},
          {"dt", dt_}};
}

}  // namespace shaker

namespace shaker {

void SoftSphereBackend::save(ArchiveWriter& a) const {
  a.put("soft.n", n_);
  a.put("soft.time", time_);
  a.put("soft.pending_kick", pending_kick_);
  a.put("soft.steps", steps_);
  for (auto [tag, v] : {std::pair{"soft.x", &x_},
                        {"soft.y", &y_},
                        {"soft.z", &z_},
                        {"soft.vx", &vx_},
                        {"soft.vy", &vy_},
                        {"soft.vz", &vz_},
                        {"soft.wx", &wx_},
                        {"soft.wy", &wy_},
                        {"soft.wz", &wz_},
                        {"soft.ax", &ax_[cur_]},
                        {"soft.ay", &ay_[cur_]},
                        {"soft.az", &az_[cur_]},
                        {"soft.bx", &bx_[cur_]},
                        {"soft.by", &by_[cur_]},
                        {"soft.bz", &bz_[cur_]},
                        {"soft.x_ref", &x_ref_},
                        {"soft.y_ref", &y_ref_},
                        {"soft.z_ref", &z_ref_},
                        {"soft.shift_x", &shift_x_},
                        {"soft.shift_y", &shift_y_}})
    a.put(tag, *v);
  a.put("soft.pair_i", pair_i_);
  a.put("soft.pair_j", pair_j_);
  a.put("soft.counters", std::vector<long long>{rebuilds_, pair_contact_steps_, wall_contact_steps_});
  a.put("soft.deepest", std::vector<double>{deepest_overlap_, deepest_time_});
  a.put("soft.deepest_ids", std::vector<int>{deepest_particle_, deepest_partner_});
}

void SoftSphereBackend::load(ArchiveReader& a) {
  int n = 0;
  a.get("soft.n", n);
  if (n != n_) a.fail("sphere count differs from the scene's");
  a.get("soft.time", time_);
  a.get("soft.pending_kick", pending_kick_);
  a.get("soft.steps", steps_);
  cur_ = 0;
  for (auto [tag, v] : {std::pair{"soft.x", &x_},
                        {"soft.y", &y_},
                        {"soft.z", &z_},
                        {"soft.vx", &vx_},
                        {"soft.vy", &vy_},
                        {"soft.vz", &vz_},
                        {"soft.wx", &wx_},
                        {"soft.wy", &wy_},
                        {"soft.wz", &wz_},
                        {"soft.ax", &ax_[0]},
                        {"soft.ay", &ay_[0]},
                        {"soft.az", &az_[0]},
                        {"soft.bx", &bx_[0]},
                        {"soft.by", &by_[0]},
                        {"soft.bz", &bz_[0]},
                        {"soft.x_ref", &x_ref_},
                        {"soft.y_ref", &y_ref_},
                        {"soft.z_ref", &z_ref_},
                        {"soft.shift_x", &shift_x_},
                        {"soft.shift_y", &shift_y_}}) {
    a.get(tag, *v);
    if (v != &shift_x_ && v != &shift_y_ && static_cast<int>(v->size()) != n_)
      a.fail(std::string(tag) + " has the wrong length");
  }
  a.get("soft.pair_i", pair_i_);
  a.get("soft.pair_j", pair_j_);
  if (pair_i_.size() != pair_j_.size() || pair_i_.size() != shift_x_.size() ||
      shift_x_.size() != shift_y_.size())
    a.fail("neighbour list fields disagree in length");
  for (size_t k = 0; k < pair_i_.size(); ++k)
    if (pair_i_[k] < 0 || pair_i_[k] >= n_ || pair_j_[k] < 0 || pair_j_[k] >= n_)
      a.fail("neighbour index out of range");
  std::vector<long long> c;
  a.get("soft.counters", c);
  std::vector<double> d;
  a.get("soft.deepest", d);
  std::vector<int> ids;
  a.get("soft.deepest_ids", ids);
  if (c.size() != 3 || d.size() != 2 || ids.size() != 2) a.fail("counter fields have the wrong length");
  rebuilds_ = c[0], pair_contact_steps_ = c[1], wall_contact_steps_ = c[2];
  deepest_overlap_ = d[0], deepest_time_ = d[1], deepest_particle_ = ids[0], deepest_partner_ = ids[1];
  for (auto* buffer : {&ax_[1], &ay_[1], &az_[1], &bx_[1], &by_[1], &bz_[1]}) buffer->assign(n_, 0.0);
  sync_time_ = -1;
}

}  // namespace shaker
