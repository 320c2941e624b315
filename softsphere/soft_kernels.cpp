// The soft engine's integration kernels (soft_engine.hpp): one time step, fused into one pass over the
// spheres for the drift, gravity and the plate, then the pair loop; each an instance of the scene's law and
// physics (contact_law.hpp's SoftModel), chosen once by kernels_for.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "softsphere/soft_engine.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace shaker {

template <class Real>
template <std::size_t... law>
auto SoftSphereEngine<Real>::kernels_of(const Scene& scene, std::index_sequence<law...>) -> Kernels {
  static constexpr std::array<std::array<Kernels, 32>, sizeof...(law)> table = {
      law_kernels<ContactLaws::Law<law>>(std::make_index_sequence<32>())...};
  const std::size_t k = ContactLaws::index_for(scene);
  const bool tangential[] = {ContactLaws::Law<law>::Parameters::of(scene).tangential()...};
  const bool rotation = tangential[k], plate = scene.plate, clip = scene.clip_normal_force;
  const bool spin = scene.tangential_velocity == TangentialVelocity::contact_point;
  // The Coulomb cap acts on the tangential force only: without rotation there is none to cap.
  const bool coulomb = rotation && std::isfinite(scene.mu);
  return table[k][rotation * 16 + plate * 8 + clip * 4 + spin * 2 + coulomb];
}

template <class Real>
auto SoftSphereEngine<Real>::kernels_for(const Scene& scene) -> Kernels {
  return kernels_of(scene, std::make_index_sequence<ContactLaws::size>());
}

namespace {
// Gravity plus the plate's contact on one sphere, counting contacts and contacts too deep (as double sums:
// the reductions GCC vectorises on this target; int reductions it does not). v*, w* are the
// (predicted) velocities at the time of the force.
template <class Model>
struct GravityAndPlate {
  typename Model::Plate plate;
  double g, zp, vzp, overlap_bound;

  // A, B: the storage of the accelerations and angular accelerations written.
  template <class A, class B>
  void operator()(double z, double vx, double vy, double vz, double wx, double wy, A& ax, A& ay, A& az, B& bx,
                  B& by, double& touching, double& too_deep) const {
    ax = 0, ay = 0, az = -g, bx = 0, by = 0;
    // ax .. by: the plate's cell-averaged force (the law, contact_law.hpp) and gravity.
    if constexpr (Model::plate) {
      const PlateContactForce f = plate(z - zp, vzp - vz, vx, vy, wx, wy);
      az += f.fz;
      touching += f.touching ? 1.0 : 0.0;
      too_deep += f.overlap > overlap_bound ? 1.0 : 0.0;
      if constexpr (Model::rotation) ax = f.fx, ay = f.fy, bx = f.bx, by = f.by;
    }
  }
};
}  // namespace

template <class Real>
template <class Model>
void SoftSphereEngine<Real>::forces(double t, double predictor) {
  // Full force evaluation at the present positions (used once, for a(0)); the time steps fuse the plate part
  // into the drift loop instead.
  const int nxt = 1 - cur_;
  const double zp = Model::plate ? drive_.plate_height(t) : 0.0,
               vzp = Model::plate ? drive_.plate_velocity(t) : 0.0;
  // a(0) opens no cell behind it: the pointwise law (half step 0).
  const GravityAndPlate<Model> external{{parameters<Model>(), 0.0}, g_, zp, vzp, max_overlap_};
  double touching = 0, too_deep = 0;
  Real unused_b = 0;
  for (int i = 0; i < n_; ++i) {
    external(z_[i], vx_[i] + predictor * ax_[cur_][i], vy_[i] + predictor * ay_[cur_][i],
             vz_[i] + predictor * az_[cur_][i], wx_[i] + predictor * alpha_x_[cur_][i],
             wy_[i] + predictor * alpha_y_[cur_][i], ax_[nxt][i], ay_[nxt][i], az_[nxt][i],
             Model::rotation ? alpha_x_[nxt][i] : unused_b, Model::rotation ? alpha_y_[nxt][i] : unused_b,
             touching, too_deep);
    if constexpr (Model::rotation) alpha_z_[nxt][i] = 0.0;
  }
  wall_contact_steps_ += static_cast<long long>(touching);
  if (too_deep > 0) note_wall_overlap(t, zp);
  pair_forces<Model>(t, 0.0, 0.0, predictor);
}

template <class Real>
template <class Model>
void SoftSphereEngine<Real>::band_forces(const ThreadBand& band, const typename Model::Pair& law,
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
    if constexpr (Model::rotation && Model::spin_slip) {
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
      if constexpr (Model::rotation) add(bx, i, f.tx), add(by, i, f.ty), add(bz, i, f.tz);
      add(ax, i, f.fx), add(ay, i, f.fy), add(az, i, f.fz);
    }
    if (j >= lo && j < hi) {
      if constexpr (Model::rotation) add(bx, j, f.tx), add(by, j, f.ty), add(bz, j, f.tz);
      add(ax, j, -f.fx), add(ay, j, -f.fy), add(az, j, -f.fz);
    }
  };
  for (int p : band.before) visit(p, false);
  for (int p = band.pair_begin; p < band.pair_end; ++p) visit(p, true);
  for (int p : band.after) visit(p, false);
}

template <class Real>
template <class Model>
void SoftSphereEngine<Real>::pair_forces(double t, double half_step, double reach, double predictor) {
  // Each thread adds forces to its own band of spheres only, so every sphere gets the serial additions in
  // the serial order; a pair that straddles two bands is evaluated by both (a few per cent of the list) and
  // counted by the band that generated it.
  long long contacts = 0;
  double deepest = deepest_overlap_;
  int deepest_pair = -1;
  const int threads = threads_;
  const auto law = Model::Pair::in_cell(parameters<Model>(), half_step, reach);
  if (!banded()) {
    whole_list_.slot_end = n_, whole_list_.pair_end = list_.size();
    band_forces<Model>(whole_list_, law, predictor, contacts, deepest, deepest_pair);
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
      band_forces<Model>(band, law, predictor, contacts, my_deepest, my_pair);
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
template <class Model>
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
  const GravityAndPlate<Model> external{{parameters<Model>(), 0.5 * h}, g_, zp, vzp, max_overlap_};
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
    const bool on_plate = Model::plate && with_plate(zi - zp - R, vzi - vzp);
    plate_count += on_plate ? 1.0 : 0.0;
    double dx = xi - xr[i], dy = yi - yr[i], dz = zi - zr[i];
    double d2 = dx * dx + dy * dy + dz * dz;
    moved += d2 > half_skin2 ? 1.0 : 0.0;
    if constexpr (Model::rotation) wx[i] += kick * obx[i], wy[i] += kick * oby[i], wz[i] += kick * obz[i];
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
    external(z[i], pvx, pvy, pvz, Model::rotation ? wx[i] + predictor * obx[i] : 0.0,
             Model::rotation ? wy[i] + predictor * oby[i] : 0.0, ax[i], ay[i], az[i], bxi, byi, touch, deep);
    if constexpr (Model::rotation) bx[i] = bxi, by[i] = byi, bz[i] = 0.0;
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
template <class Model>
void SoftSphereEngine<Real>::step(double h) {
  // One fused pass: kick, drift, displacement since the list build, gravity and the plate at t + h.
  const double kick = pending_kick_ + 0.5 * h, predictor = 0.5 * h;
  const double t = time_ + h;
  const double zp = Model::plate ? drive_.plate_height(t) : 0.0,
               vzp = Model::plate ? drive_.plate_velocity(t) : 0.0;
  const int nxt = 1 - cur_;
  // Counts as double sums: exact for whole numbers, so a threaded sum equals the serial one.
  double moved_far = 0, too_deep = 0, touching = 0, fastest2 = 0;
  const int n = n_, threads = threads_;
  if (threads == 1) {
    drift_range<Model>(0, n, h, kick, predictor, zp, vzp, moved_far, too_deep, touching, fastest2);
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
      drift_range<Model>(begin, end, h, kick, predictor, zp, vzp, moved_far, too_deep, touching, fastest2);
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
  pair_forces<Model>(t, 0.5 * h, onset_reach(fastest2, h), predictor);
  cur_ = nxt;
  pending_kick_ = predictor;
  ++steps_;
}

template auto SoftSphereEngine<double>::kernels_for(const Scene&) -> Kernels;
template auto SoftSphereEngine<float>::kernels_for(const Scene&) -> Kernels;

}  // namespace shaker
