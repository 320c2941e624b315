#include "softsphere/soft_backend.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/cell_grid.hpp"
#include "core/error.hpp"
#include "core/spring_dashpot.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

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
      lever_base_(scene.lever_arm == LeverArm::radius ? scene.R : 0.0),
      lever_scale_(scene.lever_arm == LeverArm::radius ? 0.0 : 1.0),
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
  id_.resize(n_);
  for (int i = 0; i < n_; ++i) id_[i] = i;
  x_ref_.assign(n_, 0.0), y_ref_.assign(n_, 0.0), z_ref_.assign(n_, 0.0);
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
  const int threads = threads_;
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (int i = 0; i < n_; ++i) {
    x_[i] = wrap_periodic(x_[i], box_);
    y_[i] = wrap_periodic(y_[i], box_);
  }
  grid_.bin(x_.data(), y_.data(), n_);
  reorder_by_cell();
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (int i = 0; i < n_; ++i) x_ref_[i] = x_[i], y_ref_[i] = y_[i], z_ref_[i] = z_[i];
  const double rc2 = cutoff_ * cutoff_;
  auto add = [&](PairPiece& out, int i, int j, double sx, double sy) {
    if (i > j) std::swap(i, j), sx = -sx, sy = -sy;  // fixed orientation keeps the force sums reproducible
    out.i.push_back(i), out.j.push_back(j), out.sx.push_back(sx), out.sy.push_back(sy);
  };
  auto search = [&](PairPiece& out, int a_begin, int a_end, int b_begin, int b_end, double sx, double sy,
                    bool same) {
    for (int a = a_begin; a < a_end; ++a) {
      const double xa = x_[a] - sx, ya = y_[a] - sy, za = z_[a];
      for (int b = same ? a + 1 : b_begin; b < b_end; ++b) {
        double rx = x_[b] - xa, ry = y_[b] - ya, rz = z_[b] - za;
        if (rx * rx + ry * ry + rz * rz < rc2) add(out, a, b, sx, sy);
      }
    }
  };
  const int n = grid_.cells_per_side();
  pieces_.resize(threads);
  for (auto& piece : pieces_)
    piece.i.clear(), piece.j.clear(), piece.sx.clear(), piece.sy.clear(), piece.row_start.clear();
  row_pairs_.clear(), row_slots_.clear();
  if (n >= 3) {
    // Half stencil: the cell itself and its E, NE, N, NW neighbours visit every close pair once. The periodic
    // image shift is a property of the neighbouring cell, not of the pair. With threads, each takes a band
    // of cell rows and the bands are joined in row order: the list is the serial one.
    static constexpr int offsets[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
#ifdef _OPENMP
      const int t = threads > 1 ? omp_get_thread_num() : 0, bands = threads > 1 ? omp_get_num_threads() : 1;
#else
      const int t = 0, bands = 1;
#endif
      PairPiece& out = pieces_[t];
      for (int cy = n * t / bands; cy < n * (t + 1) / bands; ++cy) {
        out.row_start.push_back(static_cast<int>(out.i.size()));
        for (int cx = 0; cx < n; ++cx) {
          const int c = cy * n + cx, begin = grid_.start(c), end = grid_.start(c + 1);
          if (begin == end) continue;
          search(out, begin, end, begin, end, 0, 0, true);
          for (const auto& o : offsets) {
            int ox = cx + o[0], oy = cy + o[1];
            double sx = 0, sy = 0;
            if (ox == n) ox = 0, sx = box_;
            if (ox < 0) ox = n - 1, sx = -box_;
            if (oy == n) oy = 0, sy = box_;
            const int other = oy * n + ox;
            search(out, begin, end, grid_.start(other), grid_.start(other + 1), sx, sy, false);
          }
        }
      }
    }
    // Where each row of cells begins, in the list and in the slots: the bands of the threaded force loop.
    int offset = 0;
    for (const auto& piece : pieces_) {
      for (int start : piece.row_start) row_pairs_.push_back(offset + start);
      offset += static_cast<int>(piece.i.size());
    }
    row_pairs_.push_back(offset);
    for (int row = 0; row <= n; ++row) row_slots_.push_back(grid_.start(row * n));
  } else {
    // Two cells per side (the constructor refuses fewer): compare all pairs with the minimum image.
    for (int a = 0; a < n_; ++a)
      for (int b = a + 1; b < n_; ++b) {
        double rx = x_[b] - x_[a], ry = y_[b] - y_[a];
        double sx = -box_ * std::round(rx / box_), sy = -box_ * std::round(ry / box_);
        rx += sx, ry += sy;
        double rz = z_[b] - z_[a];
        if (rx * rx + ry * ry + rz * rz < rc2) add(pieces_[0], a, b, sx, sy);
      }
  }
  if (threads == 1) {
    std::swap(pair_i_, pieces_[0].i), std::swap(pair_j_, pieces_[0].j);
    std::swap(shift_x_, pieces_[0].sx), std::swap(shift_y_, pieces_[0].sy);
  } else {
    pair_i_.clear(), pair_j_.clear(), shift_x_.clear(), shift_y_.clear();
    for (const auto& piece : pieces_) {
      pair_i_.insert(pair_i_.end(), piece.i.begin(), piece.i.end());
      pair_j_.insert(pair_j_.end(), piece.j.begin(), piece.j.end());
      shift_x_.insert(shift_x_.end(), piece.sx.begin(), piece.sx.end());
      shift_y_.insert(shift_y_.end(), piece.sy.begin(), piece.sy.end());
    }
  }
  if (threads > 1) prepare_bands();
  ++rebuilds_;
}

void SoftSphereBackend::reorder_by_cell() {
  // Spheres are stored in cell order (rows of cells, then the grid's order within a cell): neighbours sit
  // close in memory, so the pair loop and the per-sphere sums stay in cache for any N. id_ remembers who is
  // who; state() and every message use the original numbering.
  const std::vector<int>& order = grid_.order();
  std::vector<double*> arrays = {x_.data(),  y_.data(),  z_.data(),  vx_.data(), vy_.data(),
                                 vz_.data(), wx_.data(), wy_.data(), wz_.data()};
  for (auto* a : {&ax_, &ay_, &az_, &bx_, &by_, &bz_})
    for (auto& buffer : *a) arrays.push_back(buffer.data());
  const int count = static_cast<int>(arrays.size()), threads = threads_;
  reorder_scratch_.resize(static_cast<size_t>(threads) * n_);
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (int k = 0; k < count; ++k) {
#ifdef _OPENMP
    double* scratch = reorder_scratch_.data() + static_cast<size_t>(omp_get_thread_num()) * n_;
#else
    double* scratch = reorder_scratch_.data();
#endif
    double* a = arrays[k];
    for (int slot = 0; slot < n_; ++slot) scratch[slot] = a[order[slot]];
    std::copy(scratch, scratch + n_, a);
  }
  id_scratch_.resize(n_);
  for (int slot = 0; slot < n_; ++slot) id_scratch_[slot] = id_[order[slot]];
  std::swap(id_, id_scratch_);
}

void SoftSphereBackend::prepare_bands() {
  // Thread t owns the spheres of a band of cell rows and the list's pairs generated from that band. It also
  // needs the other bands' pairs that reach one of its spheres: those from before its own (ascending) and
  // after (the periodic wrap), so that every sphere sees its pairs in the list order.
  const int rows = static_cast<int>(row_pairs_.size()) - 1, threads = threads_;
  bands_.resize(threads);
  if (!banded()) return;  // all-pairs list: one band holds everything
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    Band& band = bands_[t];
    const int row_lo = rows * t / threads, row_hi = rows * (t + 1) / threads;
    band.slot_begin = row_slots_[row_lo], band.slot_end = row_slots_[row_hi];
    band.pair_begin = row_pairs_[row_lo], band.pair_end = row_pairs_[row_hi];
    band.before.clear(), band.after.clear();
    auto mine = [&](int slot) { return slot >= band.slot_begin && slot < band.slot_end; };
    const int pairs = static_cast<int>(pair_i_.size());
    for (int p = 0; p < band.pair_begin; ++p)
      if (mine(pair_i_[p]) || mine(pair_j_[p])) band.before.push_back(p);
    for (int p = band.pair_end; p < pairs; ++p)
      if (mine(pair_i_[p]) || mine(pair_j_[p])) band.after.push_back(p);
  }
}

void SoftSphereBackend::set_threads(int threads) {
  if (threads < 1 || threads > 1024)
    throw InputError("--threads " + std::to_string(threads) + ": allowed range [1, 1024]");
#ifndef _OPENMP
  threads = 1;  // built without OpenMP: one thread, the same numbers
#endif
  threads_ = threads;
  pieces_.resize(threads_);
  if (threads_ > 1) prepare_bands();
}

namespace {
// Gravity plus the plate's spring-dashpot and viscous friction on one sphere, branch-free so that the
// particle loop vectorises. v*, w* are the (predicted) velocities at the time of the force.
template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip>
inline void plate_and_gravity(double z, double vx, double vy, double vz, double wx, double wy, double zp,
                              double vzp, double R, double Y, double gn, double gs, double g, double& ax,
                              double& ay, double& az, double& bx, double& by, double& touching_count,
                              double overlap_bound, double& too_deep, double lever_base, double lever_scale) {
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
      // Centre to the contact point on the plate (scale 1, base 0) or R (scale 0, base R): exact either way,
      // and branch-free so that the loop still vectorises.
      const double lever = lever_base + lever_scale * (z - zp);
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
        kRotation ? by_[nxt][i] : unused_b, touching, max_overlap_, too_deep, lever_base_, lever_scale_);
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
      deepest_overlap_ = overlap, deepest_time_ = t, deepest_partner_ = -1, deepest_particle_ = id_[i];
  }
}

// What one pair's force needs: positions, half-step velocities and the previous accelerations (for the
// predicted velocity v + c a), and the list.
struct PairInputs {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  const double *oax, *oay, *oaz, *obx, *oby, *obz;
  const int *pair_i, *pair_j;
  const double *shift_x, *shift_y;
  double R, Y, gn, gs, c;
  double lever_base, lever_scale;  // lever = base + scale d/2: (0, 1) to the contact point, (R, 0) radius
};

namespace {

// The contact force on i (on j it is the opposite) and the angular acceleration both spheres get; false when
// the pair does not touch. The serial and the threaded loops both call this, so their numbers are the same.
template <bool kRotation, bool kClip, bool kSpinSlip>
inline bool pair_contact(const PairInputs& in, int p, double& fx, double& fy, double& fz, double& tx,
                         double& ty, double& tz, double& overlap) {
  const int i = in.pair_i[p], j = in.pair_j[p];
  const double R = in.R, c = in.c;
  double rx = in.x[j] + in.shift_x[p] - in.x[i], ry = in.y[j] + in.shift_y[p] - in.y[i],
         rz = in.z[j] - in.z[i];
  double d2 = rx * rx + ry * ry + rz * rz;
  if (d2 >= 4 * R * R) return false;
  double d = std::sqrt(d2), inv = 1.0 / d;
  double nx = rx * inv, ny = ry * inv, nz = rz * inv;  // from i to j
  overlap = 2 * R - d;
  // Velocity of i relative to j, predicted at t.
  double ux = (in.vx[i] + c * in.oax[i]) - (in.vx[j] + c * in.oax[j]);
  double uy = (in.vy[i] + c * in.oay[i]) - (in.vy[j] + c * in.oay[j]);
  double uz = (in.vz[i] + c * in.oaz[i]) - (in.vz[j] + c * in.oaz[j]);
  double approach = ux * nx + uy * ny + uz * nz;
  double fn = in.Y * overlap + in.gn * approach;  // along -n on i
  if constexpr (kClip) fn = fn > 0 ? fn : 0.0;
  fx = -fn * nx, fy = -fn * ny, fz = -fn * nz;
  tx = ty = tz = 0;
  if constexpr (kRotation) {
    // Lever arm d/2 from each centre to the contact point (R minus half the overlap): with it the torques
    // conserve angular momentum exactly; with R (lever_arm = radius, LAMMPS' choice) they do not, by
    // overlap x F_t.
    const double lever = in.lever_base + in.lever_scale * (0.5 * d);
    double sx = ux, sy = uy, sz = uz;
    if constexpr (kSpinSlip) {
      // + lever (w_i + w_j) x n: the slip of the contact point
      double ox = in.wx[i] + c * in.obx[i] + in.wx[j] + c * in.obx[j];
      double oy = in.wy[i] + c * in.oby[i] + in.wy[j] + c * in.oby[j];
      double oz = in.wz[i] + c * in.obz[i] + in.wz[j] + c * in.obz[j];
      sx += lever * (oy * nz - oz * ny);
      sy += lever * (oz * nx - ox * nz);
      sz += lever * (ox * ny - oy * nx);
    }
    double sn = sx * nx + sy * ny + sz * nz;
    double ftx = -in.gs * (sx - sn * nx), fty = -in.gs * (sy - sn * ny), ftz = -in.gs * (sz - sn * nz);
    fx += ftx, fy += fty, fz += ftz;
    // Both spheres get the torque (lever n) x F_t(i) / I.
    const double gain = 2.5 / (R * R) * lever;
    tx = gain * (ny * ftz - nz * fty);
    ty = gain * (nz * ftx - nx * ftz);
    tz = gain * (nx * fty - ny * ftx);
  }
  return true;
}

}  // namespace

PairInputs SoftSphereBackend::pair_inputs(double c) const {
  return {x_.data(),
          y_.data(),
          z_.data(),
          vx_.data(),
          vy_.data(),
          vz_.data(),
          wx_.data(),
          wy_.data(),
          wz_.data(),
          ax_[cur_].data(),
          ay_[cur_].data(),
          az_[cur_].data(),
          bx_[cur_].data(),
          by_[cur_].data(),
          bz_[cur_].data(),
          pair_i_.data(),
          pair_j_.data(),
          shift_x_.data(),
          shift_y_.data(),
          R_,
          Y_,
          gamma_n_,
          gamma_s_,
          c,
          lever_base_,
          lever_scale_};
}

template <bool kRotation, bool kClip, bool kSpinSlip>
void SoftSphereBackend::band_forces(const Band& band, double c, long long& contacts, double& deepest,
                                    int& deepest_pair) {
  // Adds the contacts of the band's pairs to its own spheres (buffer 1 - cur_, velocities predicted as
  // v + c a_old), visiting them in ascending list order: the other bands' pairs reaching in from before, its
  // own, those from after. With threads each band is one thread's; on one thread the band is everything.
  // Few pairs touch per step, so a plain scalar loop.
  const int nxt = 1 - cur_;
  const PairInputs in = pair_inputs(c);
  double* __restrict ax = ax_[nxt].data();
  double* __restrict ay = ay_[nxt].data();
  double* __restrict az = az_[nxt].data();
  double* __restrict bx = bx_[nxt].data();
  double* __restrict by = by_[nxt].data();
  double* __restrict bz = bz_[nxt].data();
  const int lo = band.slot_begin, hi = band.slot_end;
  auto visit = [&](int p, bool own) {
    double fx, fy, fz, tx, ty, tz, overlap;
    if (!pair_contact<kRotation, kClip, kSpinSlip>(in, p, fx, fy, fz, tx, ty, tz, overlap)) return;
    const int i = in.pair_i[p], j = in.pair_j[p];
    if (own) {
      ++contacts;
      if (overlap > deepest) deepest = overlap, deepest_pair = p;  // the first of the deepest, as in order
    }
    if (i >= lo && i < hi) {
      if constexpr (kRotation) bx[i] += tx, by[i] += ty, bz[i] += tz;
      ax[i] += fx, ay[i] += fy, az[i] += fz;
    }
    if (j >= lo && j < hi) {
      if constexpr (kRotation) bx[j] += tx, by[j] += ty, bz[j] += tz;
      ax[j] -= fx, ay[j] -= fy, az[j] -= fz;
    }
  };
  for (int p : band.before) visit(p, false);
  for (int p = band.pair_begin; p < band.pair_end; ++p) visit(p, true);
  for (int p : band.after) visit(p, false);
}

template <bool kRotation, bool kClip, bool kSpinSlip>
void SoftSphereBackend::pair_forces(double t, double c) {
  // Each thread adds forces to its own band of spheres only, so every sphere gets the serial additions in
  // the serial order; a pair that straddles two bands is evaluated by both (a few per cent of the list) and
  // counted by the band that generated it.
  long long contacts = 0;
  double deepest = deepest_overlap_;
  int deepest_pair = -1;
  const int threads = threads_;
  if (!banded()) {
    whole_.slot_end = n_, whole_.pair_end = static_cast<int>(pair_i_.size());
    band_forces<kRotation, kClip, kSpinSlip>(whole_, c, contacts, deepest, deepest_pair);
  } else {
#pragma omp parallel num_threads(threads) reduction(+ : contacts)
    {
#ifdef _OPENMP
      const Band& band = bands_[omp_get_thread_num()];
#else
      const Band& band = bands_[0];
#endif
      double my_deepest = deepest_overlap_;
      int my_pair = -1;
      band_forces<kRotation, kClip, kSpinSlip>(band, c, contacts, my_deepest, my_pair);
#pragma omp critical(shaker_deepest)
      if (my_pair >= 0 &&
          (my_deepest > deepest || (my_deepest == deepest && (deepest_pair < 0 || my_pair < deepest_pair))))
        deepest = my_deepest, deepest_pair = my_pair;
    }
  }
  pair_contact_steps_ += contacts;
  if (deepest_pair >= 0)
    deepest_overlap_ = deepest, deepest_particle_ = id_[pair_i_[deepest_pair]],
    deepest_partner_ = id_[pair_j_[deepest_pair]], deepest_time_ = t;
}

template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip>
void SoftSphereBackend::drift_range(int begin, int end, double h, double kick, double c, double zp,
                                    double vzp, double& moved_far, double& too_deep, double& touching) {
  // Kick, drift, displacement since the list build, gravity and the plate, for spheres [begin, end).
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
  const double lever_base = lever_base_, lever_scale = lever_scale_;
  double moved = 0, deep = 0, touch = 0;
#pragma omp simd reduction(+ : moved, deep, touch)
  for (int i = begin; i < end; ++i) {
    double vxi = vx[i] + kick * oax[i], vyi = vy[i] + kick * oay[i], vzi = vz[i] + kick * oaz[i];
    double xi = x[i] + h * vxi, yi = y[i] + h * vyi, zi = z[i] + h * vzi;
    vx[i] = vxi, vy[i] = vyi, vz[i] = vzi, x[i] = xi, y[i] = yi, z[i] = zi;
    double dx = xi - xr[i], dy = yi - yr[i], dz = zi - zr[i];
    double d2 = dx * dx + dy * dy + dz * dz;
    moved += d2 > half_skin2 ? 1.0 : 0.0;
    double wxi = 0, wyi = 0;
    if constexpr (kRotation) {
      wxi = wx[i] + kick * obx[i], wyi = wy[i] + kick * oby[i];
      wx[i] = wxi, wy[i] = wyi, wz[i] += kick * obz[i];
    }
    double bxi, byi;
    plate_and_gravity<kRotation, kPlate, kClip, kSpinSlip>(
        zi, vxi + c * oax[i], vyi + c * oay[i], vzi + c * oaz[i], wxi + c * (kRotation ? obx[i] : 0.0),
        wyi + c * (kRotation ? oby[i] : 0.0), zp, vzp, R, Y, gn, gs, g, ax[i], ay[i], az[i], bxi, byi, touch,
        overlap_bound, deep, lever_base, lever_scale);
    if constexpr (kRotation) bx[i] = bxi, by[i] = byi, bz[i] = 0.0;
  }
  moved_far += moved, too_deep += deep, touching += touch;
}

template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip>
void SoftSphereBackend::step(double h) {
  // One fused pass: kick, drift, displacement since the list build, gravity and the plate at t + h.
  const double kick = pending_kick_ + 0.5 * h, c = 0.5 * h;
  const double t = time_ + h;
  const double zp = kPlate ? drive_.plate_height(t) : 0.0, vzp = kPlate ? drive_.plate_velocity(t) : 0.0;
  const int nxt = 1 - cur_;
  // Counts as double sums: exact for whole numbers, so a threaded sum equals the serial one.
  double moved_far = 0, too_deep = 0, touching = 0;
  const int n = n_, threads = threads_;
  if (threads == 1) {
    drift_range<kRotation, kPlate, kClip, kSpinSlip>(0, n, h, kick, c, zp, vzp, moved_far, too_deep,
                                                     touching);
  } else {
#pragma omp parallel num_threads(threads) reduction(+ : moved_far, too_deep, touching)
    {
#ifdef _OPENMP
      const int part = omp_get_thread_num(), parts = omp_get_num_threads();
#else
      const int part = 0, parts = 1;
#endif
      // Blocks of whole cache lines, so no two threads write one line.
      const int begin = static_cast<int>((static_cast<long long>(n) * part / parts) & ~7LL);
      const int end =
          part + 1 == parts ? n : static_cast<int>((static_cast<long long>(n) * (part + 1) / parts) & ~7LL);
      drift_range<kRotation, kPlate, kClip, kSpinSlip>(begin, end, h, kick, c, zp, vzp, moved_far, too_deep,
                                                       touching);
    }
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
      msg << "soft-sphere watchdog: sphere " << id_[i]
          << " has a non-finite position or velocity at t = " << time_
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
  for (int k = 0; k < n_; ++k) {  // back to the original numbering
    const int i = id_[k];
    sync_.x[i] = wrap_periodic(x_[k], box_);
    sync_.y[i] = wrap_periodic(y_[k], box_);
    sync_.z[i] = z_[k];
    sync_.vx[i] = vx_[k] + c * ax[k];
    sync_.vy[i] = vy_[k] + c * ay[k];
    sync_.vz[i] = vz_[k] + c * az[k];
    sync_.wx[i] = wx_[k] + c * bx_[cur_][k];
    sync_.wy[i] = wy_[k] + c * by_[cur_][k];
    sync_.wz[i] = wz_[k] + c * bz_[cur_][k];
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
  for (auto [tag, v] : archived_arrays(*this, cur_)) a.put(tag, *v);
  a.put("soft.id", id_);
  a.put("soft.row_pairs", row_pairs_);
  a.put("soft.row_slots", row_slots_);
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
  for (auto [tag, v] : archived_arrays(*this, 0)) {
    a.get(tag, *v);
    if (v != &shift_x_ && v != &shift_y_ && static_cast<int>(v->size()) != n_)
      a.fail(std::string(tag) + " has the wrong length");
  }
  a.get("soft.id", id_);
  if (static_cast<int>(id_.size()) != n_) a.fail("soft.id has the wrong length");
  {
    std::vector<char> seen(n_, 0);
    for (int i : id_) {
      if (i < 0 || i >= n_ || seen[i]) a.fail("soft.id is not a permutation");
      seen[i] = 1;
    }
  }
  a.get("soft.row_pairs", row_pairs_);
  a.get("soft.row_slots", row_slots_);
  a.get("soft.pair_i", pair_i_);
  a.get("soft.pair_j", pair_j_);
  if (pair_i_.size() != pair_j_.size() || pair_i_.size() != shift_x_.size() ||
      shift_x_.size() != shift_y_.size())
    a.fail("neighbour list fields disagree in length");
  for (size_t k = 0; k < pair_i_.size(); ++k)
    if (pair_i_[k] < 0 || pair_i_[k] >= n_ || pair_j_[k] < 0 || pair_j_[k] >= n_)
      a.fail("neighbour index out of range");
  if (row_pairs_.size() != row_slots_.size()) a.fail("row fields disagree in length");
  for (size_t r = 0; r < row_pairs_.size(); ++r)
    if (row_pairs_[r] < (r ? row_pairs_[r - 1] : 0) || row_pairs_[r] > static_cast<int>(pair_i_.size()) ||
        row_slots_[r] < (r ? row_slots_[r - 1] : 0) || row_slots_[r] > n_)
      a.fail("row fields out of order or range");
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
  if (threads_ > 1) prepare_bands();
  sync_time_ = -1;
}

}  // namespace shaker
