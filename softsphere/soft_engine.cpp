#include "softsphere/soft_engine.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "core/cell_grid.hpp"
#include "core/error.hpp"
#include "core/spring_dashpot.hpp"
#include "softsphere/soft_watchdog.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace shaker {

namespace {
// An overlap deeper than this fraction of R means the time step or the stiffness is wrong for
// the impact speeds.
constexpr double kMaxOverlapFraction = 0.5;
// Share of the skin kept for the contact-onset reach |rate| h/2; a pair approaching faster than that reach
// allows (2.6 m/s at the paper's step and skin) gets the pointwise force in its first cell.
constexpr double kReachShareOfSkin = 0.1;
}  // namespace

template <class Real>
SoftSphereEngine<Real>::SoftSphereEngine(const Scene& scene, const State& initial)
    : scene_(scene),
      drive_(scene),
      n_(initial.size()),
      box_(initial.box),
      R_(scene.R),
      g_(scene.g),
      law_(ContactParameters::of(scene)),
      max_overlap_(kMaxOverlapFraction * scene.R),
      grid_(initial.box, 2 * scene.R + scene.skin * scene.R) {
  dt_ = fitted_time_step(scene);
  cutoff_ = 2 * R_ + scene.skin * R_;
  // A pair is evaluated from a distance 2R + reach (the cell share of contact onset); the list stays complete
  // for that reach while no sphere has moved (skin - reach cap) / 2.
  reach_cap_ = kReachShareOfSkin * scene.skin * R_;
  const double rebuild_move = 0.5 * (scene.skin * R_ - reach_cap_);
  half_skin2_ = rebuild_move * rebuild_move;
  if (box_ < 2 * cutoff_) {
    std::ostringstream msg;
    msg << "scene: box side L = " << box_ << " m is below twice the neighbour cutoff 2R + skin = " << cutoff_
        << " m; lower rho or N is too small for a periodic box";
    throw InputError(msg.str());
  }
  time_ = initial.time;
  auto load = [&](auto& dst, const Eigen::ArrayXd& src) { dst.assign(src.data(), src.data() + n_); };
  load(x_, initial.x), load(y_, initial.y), load(z_, initial.z);
  load(vx_, initial.vx), load(vy_, initial.vy), load(vz_, initial.vz);
  load(wx_, initial.wx), load(wy_, initial.wy), load(wz_, initial.wz);
  id_.resize(n_);
  for (int i = 0; i < n_; ++i) id_[i] = i;
  x_ref_.assign(n_, 0.0), y_ref_.assign(n_, 0.0), z_ref_.assign(n_, 0.0);
  block_sums_.assign((n_ + kSumBlock - 1) / kSumBlock, {});
  with_plate_test_ = WithPlateTest::of(scene);
  for (auto* a : {&ax_, &ay_, &az_, &alpha_x_, &alpha_y_, &alpha_z_})
    for (auto& buffer : *a) buffer.assign(n_, 0.0);
  sync_.resize(n_);
  sync_.box = box_;
  sync_.radius = R_;

  const bool rotation = law_.gamma_s > 0, plate = scene.plate, clip = scene.clip_normal_force;
  const bool spin = scene.tangential_velocity == TangentialVelocity::contact_point;
  // The Coulomb cap acts on the tangential force only: without rotation there is none to cap.
  const bool coulomb = rotation && std::isfinite(scene.mu);
  static constexpr auto table = kernel_table(std::make_index_sequence<32>());
  kernels_ = table[rotation * 16 + plate * 8 + clip * 4 + spin * 2 + coulomb];

  rebuild_neighbours();
  // a(0) from the synchronised initial velocities.
  (this->*kernels_.forces)(time_, 0.0);
  cur_ = 1 - cur_;
  check_watchdogs();
}

double SoftSphereEngineBase::fitted_time_step(const Scene& scene) {
  // Whole number of steps per sample interval, so samples fall exactly on the step grid.
  double interval = 1.0 / (scene.nu * scene.samples_per_cycle);
  return interval / std::ceil(interval / shaker::time_step(scene) * (1 - 1e-12));
}

template <class Real>
void SoftSphereEngine<Real>::rebuild_neighbours() {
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
  list_.build(x_.data(), y_.data(), z_.data(), n_, grid_, box_, cutoff_, threads);
  if (threads > 1) prepare_bands();
  ++rebuilds_;
}

template <class Real>
void SoftSphereEngine<Real>::reorder_by_cell() {
  // Spheres are stored in cell order (rows of cells, then the grid's order within a cell): neighbours sit
  // close in memory, so the pair loop and the per-sphere sums stay in cache for any N. id_ remembers who is
  // who; state() and every message use the original numbering.
  const std::vector<int>& order = grid_.order();
  std::vector<double*> positions = {x_.data(), y_.data(), z_.data()};
  std::vector<Real*> motion = {vx_.data(), vy_.data(), vz_.data(), wx_.data(), wy_.data(), wz_.data()};
  for (auto* a : {&ax_, &ay_, &az_, &alpha_x_, &alpha_y_, &alpha_z_})
    for (auto& buffer : *a) motion.push_back(buffer.data());
  const int count = static_cast<int>(positions.size() + motion.size()), threads = threads_;
  reorder_scratch_.resize(static_cast<size_t>(threads) * n_);
  if constexpr (!std::is_same_v<Real, double>) real_scratch_.resize(static_cast<size_t>(threads) * n_);
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (int k = 0; k < count; ++k) {
#ifdef _OPENMP
    const size_t part = static_cast<size_t>(omp_get_thread_num()) * n_;
#else
    const size_t part = 0;
#endif
    auto permute = [&](auto* a, auto* scratch) {
      for (int slot = 0; slot < n_; ++slot) scratch[slot] = a[order[slot]];
      std::copy(scratch, scratch + n_, a);
    };
    if (k < static_cast<int>(positions.size()))
      permute(positions[k], reorder_scratch_.data() + part);
    else if constexpr (std::is_same_v<Real, double>)
      permute(motion[k - positions.size()], reorder_scratch_.data() + part);
    else
      permute(motion[k - positions.size()], real_scratch_.data() + part);
  }
  id_scratch_.resize(n_);
  for (int slot = 0; slot < n_; ++slot) id_scratch_[slot] = id_[order[slot]];
  std::swap(id_, id_scratch_);
}

template <class Real>
void SoftSphereEngine<Real>::prepare_bands() {
  bands_.resize(threads_);
  if (banded()) assign_thread_bands(list_, threads_, bands_);
}

template <class Real>
void SoftSphereEngine<Real>::set_threads(int threads) {
  check_thread_count(threads);
#ifndef _OPENMP
  threads = 1;  // built without OpenMP: one thread, the same numbers
#endif
  threads_ = threads;
  if (threads_ > 1) prepare_bands();
}

namespace {
// Gravity plus the plate's contact on one sphere, counting contacts and contacts too deep (as double sums:
// the reductions GCC vectorises on this target; int reductions it does not). v*, w* are the
// (predicted) velocities at the time of the force.
template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip, bool kCoulomb>
struct GravityAndPlate {
  PlateContactLaw<kRotation, kClip, kSpinSlip, kCoulomb> plate;
  double g, zp, vzp, overlap_bound;

  // A, B: the storage of the accelerations and angular accelerations written.
  template <class A, class B>
  void operator()(double z, double vx, double vy, double vz, double wx, double wy, A& ax, A& ay, A& az, B& bx,
                  B& by, double& touching, double& too_deep) const {
    ax = 0, ay = 0, az = -g, bx = 0, by = 0;
    // ax .. by: the plate's cell-averaged force (contact_force.hpp) and gravity.
    if constexpr (kPlate) {
      const PlateContactForce f = plate(z - zp, vzp - vz, vx, vy, wx, wy);
      az += f.fz;
      touching += f.touching ? 1.0 : 0.0;
      too_deep += f.overlap > overlap_bound ? 1.0 : 0.0;
      if constexpr (kRotation) ax = f.fx, ay = f.fy, bx = f.bx, by = f.by;
    }
  }
};
}  // namespace

template <class Real>
template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip, bool kCoulomb>
void SoftSphereEngine<Real>::forces(double t, double predictor) {
  // Full force evaluation at the present positions (used once, for a(0)); the time steps fuse the plate part
  // into the drift loop instead.
  const int nxt = 1 - cur_;
  const double zp = kPlate ? drive_.plate_height(t) : 0.0, vzp = kPlate ? drive_.plate_velocity(t) : 0.0;
  // a(0) opens no cell behind it: the pointwise law (half step 0).
  const GravityAndPlate<kRotation, kPlate, kClip, kSpinSlip, kCoulomb> external{
      {law_, 0.0}, g_, zp, vzp, max_overlap_};
  double touching = 0, too_deep = 0;
  Real unused_b = 0;
  for (int i = 0; i < n_; ++i) {
    external(z_[i], vx_[i] + predictor * ax_[cur_][i], vy_[i] + predictor * ay_[cur_][i],
             vz_[i] + predictor * az_[cur_][i], wx_[i] + predictor * alpha_x_[cur_][i],
             wy_[i] + predictor * alpha_y_[cur_][i], ax_[nxt][i], ay_[nxt][i], az_[nxt][i],
             kRotation ? alpha_x_[nxt][i] : unused_b, kRotation ? alpha_y_[nxt][i] : unused_b, touching,
             too_deep);
    if constexpr (kRotation) alpha_z_[nxt][i] = 0.0;
  }
  wall_contact_steps_ += static_cast<long long>(touching);
  if (too_deep > 0) note_wall_overlap(t, zp);
  pair_forces<kRotation, kClip, kSpinSlip, kCoulomb>(t, 0.0, 0.0, predictor);
}

template <class Real>
void SoftSphereEngine<Real>::note_wall_overlap(double t, double zp) {
  for (int i = 0; i < n_; ++i) {
    double overlap = R_ - (z_[i] - zp);
    if (overlap > deepest_overlap_)
      deepest_overlap_ = overlap, deepest_time_ = t, deepest_partner_ = -1, deepest_particle_ = id_[i];
  }
}

template <class Real>
double SoftSphereEngine<Real>::onset_reach(double fastest_speed2, double h) const {
  // Two spheres close at most twice the fastest speed; a hair over it absorbs the rounding of the bound.
  return std::min(reach_cap_, (1 + 1e-9) * std::sqrt(fastest_speed2) * h);
}

template <class Real>
template <bool kRotation, bool kClip, bool kSpinSlip, bool kCoulomb>
void SoftSphereEngine<Real>::band_forces(const ThreadBand& band,
                                         const PairContactLaw<kRotation, kClip, kSpinSlip, kCoulomb>& law,
                                         double predictor, long long& contacts, double& deepest,
                                         int& deepest_pair) {
  // Adds the contacts of the band's pairs to its own spheres (buffer 1 - cur_, velocities predicted as
  // v + predictor a_old), visiting them in ascending list order: the other bands' pairs reaching in from
  // before, its own, those from after. With threads each band is one thread's; on one thread the band is
  // everything. Few pairs touch per step, so a plain scalar loop.
  const int nxt = 1 - cur_;
  const double *x = x_.data(), *y = y_.data(), *z = z_.data();
  const Real *vx = vx_.data(), *vy = vy_.data(), *vz = vz_.data();
  const Real *wx = wx_.data(), *wy = wy_.data(), *wz = wz_.data();
  const Real *oax = ax_[cur_].data(), *oay = ay_[cur_].data(), *oaz = az_[cur_].data();
  const Real *obx = alpha_x_[cur_].data(), *oby = alpha_y_[cur_].data(), *obz = alpha_z_[cur_].data();
  const int *pair_i = list_.pair_i.data(), *pair_j = list_.pair_j.data();
  const std::uint8_t* image = list_.image.data();
  const double *image_x = list_.image_x.data(), *image_y = list_.image_y.data();
  Real* __restrict ax = ax_[nxt].data();
  Real* __restrict ay = ay_[nxt].data();
  Real* __restrict az = az_[nxt].data();
  Real* __restrict bx = alpha_x_[nxt].data();
  Real* __restrict by = alpha_y_[nxt].data();
  Real* __restrict bz = alpha_z_[nxt].data();
  const int lo = band.slot_begin, hi = band.slot_end;
  auto visit = [&](int p, bool own) __attribute__((always_inline)) {
    const int i = pair_i[p], j = pair_j[p];
    const int c = image[p];
    double rx = x[j] + image_x[c] - x[i], ry = y[j] + image_y[c] - y[i], rz = z[j] - z[i];
    double d2 = rx * rx + ry * ry + rz * rz;
    if (!law.may_touch(d2)) return;
    // Velocity of i relative to j and the spin sum, predicted at t.
    double ux = (vx[i] + predictor * oax[i]) - (vx[j] + predictor * oax[j]);
    double uy = (vy[i] + predictor * oay[i]) - (vy[j] + predictor * oay[j]);
    double uz = (vz[i] + predictor * oaz[i]) - (vz[j] + predictor * oaz[j]);
    double ox = 0, oy = 0, oz = 0;
    if constexpr (kRotation && kSpinSlip) {
      ox = wx[i] + predictor * obx[i] + wx[j] + predictor * obx[j];
      oy = wy[i] + predictor * oby[i] + wy[j] + predictor * oby[j];
      oz = wz[i] + predictor * obz[i] + wz[j] + predictor * obz[j];
    }
    const PairContactForce f = law(rx, ry, rz, d2, ux, uy, uz, ox, oy, oz);
    // Selects, not branches: whether a pair within reach touches in the cell is a coin toss for the branch
    // predictor. A pair within reach but not in the cell adds nothing (not even +0 to a -0).
    const bool acts = !(f.overlap <= 0 && f.fx == 0 && f.fy == 0 && f.fz == 0);
    const bool counted = own && f.overlap > 0;
    contacts += counted;
    const bool deeper = counted && f.overlap > deepest;  // the first of the deepest, as in order
    deepest = deeper ? f.overlap : deepest, deepest_pair = deeper ? p : deepest_pair;
    // a - f and a + (-f) are the same IEEE operation, so j's side adds the negated force.
    auto add = [acts](Real * a, int k, double value) __attribute__((always_inline)) {
      a[k] = acts ? static_cast<Real>(a[k] + value) : a[k];
    };
    // Only the band's own spheres are written (another thread owns the rest): a branch,
    // but a predictable one.
    if (i >= lo && i < hi) {
      if constexpr (kRotation) add(bx, i, f.tx), add(by, i, f.ty), add(bz, i, f.tz);
      add(ax, i, f.fx), add(ay, i, f.fy), add(az, i, f.fz);
    }
    if (j >= lo && j < hi) {
      if constexpr (kRotation) add(bx, j, f.tx), add(by, j, f.ty), add(bz, j, f.tz);
      add(ax, j, -f.fx), add(ay, j, -f.fy), add(az, j, -f.fz);
    }
  };
  for (int p : band.before) visit(p, false);
  for (int p = band.pair_begin; p < band.pair_end; ++p) visit(p, true);
  for (int p : band.after) visit(p, false);
}

template <class Real>
template <bool kRotation, bool kClip, bool kSpinSlip, bool kCoulomb>
void SoftSphereEngine<Real>::pair_forces(double t, double half_step, double reach, double predictor) {
  // Each thread adds forces to its own band of spheres only, so every sphere gets the serial additions in
  // the serial order; a pair that straddles two bands is evaluated by both (a few per cent of the list) and
  // counted by the band that generated it.
  long long contacts = 0;
  double deepest = deepest_overlap_;
  int deepest_pair = -1;
  const int threads = threads_;
  const auto law = PairContactLaw<kRotation, kClip, kSpinSlip, kCoulomb>::in_cell(law_, half_step, reach);
  if (!banded()) {
    whole_list_.slot_end = n_, whole_list_.pair_end = list_.size();
    band_forces<kRotation, kClip, kSpinSlip, kCoulomb>(whole_list_, law, predictor, contacts, deepest,
                                                       deepest_pair);
  } else {
#pragma omp parallel num_threads(threads) reduction(+ : contacts)
    {
#ifdef _OPENMP
      const ThreadBand& band = bands_[omp_get_thread_num()];
#else
      const ThreadBand& band = bands_[0];
#endif
      double my_deepest = deepest_overlap_;
      int my_pair = -1;
      band_forces<kRotation, kClip, kSpinSlip, kCoulomb>(band, law, predictor, contacts, my_deepest, my_pair);
#pragma omp critical(shaker_deepest)
      if (my_pair >= 0 &&
          (my_deepest > deepest || (my_deepest == deepest && (deepest_pair < 0 || my_pair < deepest_pair))))
        deepest = my_deepest, deepest_pair = my_pair;
    }
  }
  pair_contact_steps_ += contacts;
  if (deepest_pair >= 0)
    deepest_overlap_ = deepest, deepest_particle_ = id_[list_.pair_i[deepest_pair]],
    deepest_partner_ = id_[list_.pair_j[deepest_pair]], deepest_time_ = t;
}

template <class Real>
template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip, bool kCoulomb>
void SoftSphereEngine<Real>::drift_range(int begin, int end, double h, double kick, double predictor,
                                         double zp, double vzp, double& moved_far, double& too_deep,
                                         double& touching, double& fastest2) {
  // Kick, drift, displacement since the list build, gravity and the plate, for spheres [begin, end).
  const int nxt = 1 - cur_;
  const Real* __restrict oax = ax_[cur_].data();
  const Real* __restrict oay = ay_[cur_].data();
  const Real* __restrict oaz = az_[cur_].data();
  const Real* __restrict obx = alpha_x_[cur_].data();
  const Real* __restrict oby = alpha_y_[cur_].data();
  const Real* __restrict obz = alpha_z_[cur_].data();
  Real* __restrict ax = ax_[nxt].data();
  Real* __restrict ay = ay_[nxt].data();
  Real* __restrict az = az_[nxt].data();
  Real* __restrict bx = alpha_x_[nxt].data();
  Real* __restrict by = alpha_y_[nxt].data();
  Real* __restrict bz = alpha_z_[nxt].data();
  double* __restrict x = x_.data();
  double* __restrict y = y_.data();
  double* __restrict z = z_.data();
  Real* __restrict vx = vx_.data();
  Real* __restrict vy = vy_.data();
  Real* __restrict vz = vz_.data();
  Real* __restrict wx = wx_.data();
  Real* __restrict wy = wy_.data();
  Real* __restrict wz = wz_.data();
  const WithPlateTest with_plate = with_plate_test_;
  const double R = R_;
  const double* __restrict xr = x_ref_.data();
  const double* __restrict yr = y_ref_.data();
  const double* __restrict zr = z_ref_.data();
  const GravityAndPlate<kRotation, kPlate, kClip, kSpinSlip, kCoulomb> external{
      {law_, 0.5 * h}, g_, zp, vzp, max_overlap_};
  const double half_skin2 = half_skin2_;
  // Two passes over each short run of spheres (in L1 between them), so that neither loop holds more
  // streams and constants than there are registers. Motion: kick, drift, displacement since the list build,
  // and the sphere's terms of the time integrals (h^2, v^2, h^4, gas v^2); counts are exact in any order.
  struct Terms {
    double h2, v2, h4, gas;
  };
  auto motion = [&](int i, double& moved, double& plate_count) __attribute__((always_inline)) {
    double vxi = vx[i] + kick * oax[i], vyi = vy[i] + kick * oay[i], vzi = vz[i] + kick * oaz[i];
    double xi = x[i] + h * vxi, yi = y[i] + h * vyi, zi = z[i] + h * vzi;
    vx[i] = vxi, vy[i] = vyi, vz[i] = vzi, x[i] = xi, y[i] = yi, z[i] = zi;
    // The time integrals, midpoint rule over the step; "with the plate" judged at the step's end.
    const double a2 = vxi * vxi, b2 = vyi * vyi, c2 = vzi * vzi;
    const bool on_plate = kPlate && with_plate(zi - zp - R, vzi - vzp);
    plate_count += on_plate ? 1.0 : 0.0;
    double dx = xi - xr[i], dy = yi - yr[i], dz = zi - zr[i];
    double d2 = dx * dx + dy * dy + dz * dz;
    moved += d2 > half_skin2 ? 1.0 : 0.0;
    if constexpr (kRotation) wx[i] += kick * obx[i], wy[i] += kick * oby[i], wz[i] += kick * obz[i];
    return Terms{a2 + b2, c2, a2 * a2 + b2 * b2, on_plate ? 0.0 : c2};
  };
  // Gravity and the plate at the step's end, with velocities predicted there.
  auto external_force = [&](int i, double& deep, double& touch, double& fastest)
      __attribute__((always_inline)) {
    const double pvx = vx[i] + predictor * oax[i], pvy = vy[i] + predictor * oay[i],
                 pvz = vz[i] + predictor * oaz[i];
    const double speed2 = pvx * pvx + pvy * pvy + pvz * pvz;
    fastest = fastest > speed2 ? fastest : speed2;
    double bxi, byi;
    external(z[i], pvx, pvy, pvz, kRotation ? wx[i] + predictor * obx[i] : 0.0,
             kRotation ? wy[i] + predictor * oby[i] : 0.0, ax[i], ay[i], az[i], bxi, byi, touch, deep);
    if constexpr (kRotation) bx[i] = bxi, by[i] = byi, bz[i] = 0.0;
  };
  constexpr int kRun = 64;  // spheres per pair of passes: a multiple of 4 dividing kSumBlock
  static_assert(kSumBlock % kRun == 0 && kRun % 4 == 0);
  for (int block = begin; block < end; block += kSumBlock) {
    const int block_end = std::min(end, block + kSumBlock);
    // Each integral is summed in four interleaved lanes (sphere i into lane (i - block) mod 4), the lanes
    // then pairwise, then the block's last few spheres in order: a fixed association whatever the vector
    // width of the build, because the lanes are separate sums, never one reassociated reduction.
    double moved = 0, deep = 0, touch = 0, fastest = 0, plate_count = 0;
    double lane_h2[4] = {0, 0, 0, 0}, lane_v2[4] = {0, 0, 0, 0}, lane_h4[4] = {0, 0, 0, 0},
           lane_gas[4] = {0, 0, 0, 0};
    Terms tail[3];
    int tail_count = 0;
    for (int run = block; run < block_end; run += kRun) {
      const int run_end = std::min(block_end, run + kRun);
      int i = run;
      for (; i + 4 <= run_end; i += 4) {
#pragma omp simd reduction(+ : moved, plate_count)
        for (int l = 0; l < 4; ++l) {
          const Terms t = motion(i + l, moved, plate_count);
          lane_h2[l] += t.h2, lane_v2[l] += t.v2, lane_h4[l] += t.h4, lane_gas[l] += t.gas;
        }
      }
      for (; i < run_end; ++i) tail[tail_count++] = motion(i, moved, plate_count);  // the block's last run
#pragma omp simd reduction(+ : deep, touch) reduction(max : fastest)
      for (int k = run; k < run_end; ++k) external_force(k, deep, touch, fastest);
    }
    auto lanes = [](const double* lane) { return (lane[0] + lane[1]) + (lane[2] + lane[3]); };
    double h2 = lanes(lane_h2), v2 = lanes(lane_v2), h4 = lanes(lane_h4), gas = lanes(lane_gas);
    for (int k = 0; k < tail_count; ++k)
      h2 += tail[k].h2, v2 += tail[k].v2, h4 += tail[k].h4, gas += tail[k].gas;
    moved_far += moved, too_deep += deep, touching += touch;
    fastest2 = std::max(fastest2, fastest);
    block_sums_[block / kSumBlock] = {h * h2, h * v2, h * h4, h * plate_count, h * gas};
  }
}

template <class Real>
template <bool kRotation, bool kPlate, bool kClip, bool kSpinSlip, bool kCoulomb>
void SoftSphereEngine<Real>::step(double h) {
  // One fused pass: kick, drift, displacement since the list build, gravity and the plate at t + h.
  const double kick = pending_kick_ + 0.5 * h, predictor = 0.5 * h;
  const double t = time_ + h;
  const double zp = kPlate ? drive_.plate_height(t) : 0.0, vzp = kPlate ? drive_.plate_velocity(t) : 0.0;
  const int nxt = 1 - cur_;
  // Counts as double sums: exact for whole numbers, so a threaded sum equals the serial one.
  double moved_far = 0, too_deep = 0, touching = 0, fastest2 = 0;
  const int n = n_, threads = threads_;
  if (threads == 1) {
    drift_range<kRotation, kPlate, kClip, kSpinSlip, kCoulomb>(0, n, h, kick, predictor, zp, vzp, moved_far,
                                                               too_deep, touching, fastest2);
  } else {
#pragma omp parallel num_threads(threads) reduction(+ : moved_far, too_deep, touching) reduction(max : fastest2)
    {
#ifdef _OPENMP
      const int part = omp_get_thread_num(), parts = omp_get_num_threads();
#else
      const int part = 0, parts = 1;
#endif
      // Whole sum blocks (which are whole cache lines, so no two threads write one line).
      auto cut = [&](int p) {
        return static_cast<int>(static_cast<long long>(n) * p / parts / kSumBlock * kSumBlock);
      };
      const int begin = cut(part), end = part + 1 == parts ? n : cut(part + 1);
      drift_range<kRotation, kPlate, kClip, kSpinSlip, kCoulomb>(begin, end, h, kick, predictor, zp, vzp,
                                                                 moved_far, too_deep, touching, fastest2);
    }
  }
  for (const auto& b : block_sums_) {
    integrals_.horizontal_square += b[0], integrals_.vertical_square += b[1];
    integrals_.horizontal_fourth += b[2], integrals_.with_plate_time += b[3];
    integrals_.gas_vertical_square += b[4];
  }
  time_ = t;
  wall_contact_steps_ += static_cast<long long>(touching);
  if (too_deep > 0) note_wall_overlap(t, zp);
  if (moved_far > 0) rebuild_neighbours();
  pair_forces<kRotation, kClip, kSpinSlip, kCoulomb>(t, 0.5 * h, onset_reach(fastest2, h), predictor);
  cur_ = nxt;
  pending_kick_ = predictor;
  ++steps_;
}

template <class Real>
void SoftSphereEngine<Real>::advance_to(double t) {
  if (t < time_ - 1e-12 * std::max(1.0, std::abs(t)))
    throw std::logic_error("SoftSphereBackend::advance_to: time runs backwards");
  double span = t - time_;
  long long whole = static_cast<long long>(std::floor(span / dt_ + 1e-6));
  for (long long k = 0; k < whole; ++k) {
    (this->*kernels_.step)(dt_);
    if ((k & 1023) == 1023) check_watchdogs();
  }
  double rest = t - time_;
  if (rest > 1e-9 * dt_) (this->*kernels_.step)(rest);
  time_ = t;  // removes the rounding of the summed steps
  check_watchdogs();
}

template <class Real>
void SoftSphereEngine<Real>::check_watchdogs() {
  if (deepest_overlap_ > max_overlap_)
    throw IntegrityError(overlap_watchdog_message(deepest_overlap_ / R_, deepest_particle_, deepest_partner_,
                                                  deepest_time_, kMaxOverlapFraction, drive_));
  for (int i = 0; i < n_; ++i)
    if (!std::isfinite(x_[i] + y_[i] + z_[i] + vx_[i] + vy_[i] + vz_[i] + wx_[i] + wy_[i] + wz_[i])) {
      std::ostringstream msg;
      msg << "soft-sphere watchdog: sphere " << id_[i]
          << " has a non-finite position or velocity at t = " << time_
          << " s; the time step is unstable for this scene (lower dt)";
      throw IntegrityError(msg.str());
    }
}

template <class Real>
const State& SoftSphereEngine<Real>::state() {
  if (sync_time_ == time_) return sync_;
  const double predictor = pending_kick_;
  const auto& ax = ax_[cur_];
  const auto& ay = ay_[cur_];
  const auto& az = az_[cur_];
  for (int k = 0; k < n_; ++k) {  // back to the original numbering
    const int i = id_[k];
    sync_.x[i] = wrap_periodic(x_[k], box_);
    sync_.y[i] = wrap_periodic(y_[k], box_);
    sync_.z[i] = z_[k];
    sync_.vx[i] = vx_[k] + predictor * ax[k];
    sync_.vy[i] = vy_[k] + predictor * ay[k];
    sync_.vz[i] = vz_[k] + predictor * az[k];
    sync_.wx[i] = wx_[k] + predictor * alpha_x_[cur_][k];
    sync_.wy[i] = wy_[k] + predictor * alpha_y_[cur_][k];
    sync_.wz[i] = wz_[k] + predictor * alpha_z_[cur_][k];
  }
  sync_.time = time_;
  sync_time_ = time_;
  return sync_;
}

template <class Real>
Counters SoftSphereEngine<Real>::counters() const {
  return {{"steps", double(steps_)},
          {"particle_steps", double(steps_) * n_},
          {"neighbour_rebuilds", double(rebuilds_)},
          {"pair_contact_steps", double(pair_contact_steps_)},
          {"wall_contact_steps", double(wall_contact_steps_)},
          {"deepest_overlap_over_R", deepest_overlap_ / R_},
          {"dt", dt_}};
}

template class SoftSphereEngine<double>;
template class SoftSphereEngine<float>;

}  // namespace shaker
