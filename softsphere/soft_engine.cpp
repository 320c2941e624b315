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
      law_parameters_(ContactLaws::parameters(scene)),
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

  kernels_ = kernels_for(scene);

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
  return {{"steps", std::uint64_t(steps_)},
          {"particle_steps", std::uint64_t(steps_) * std::uint64_t(n_)},
          {"neighbour_rebuilds", std::uint64_t(rebuilds_)},
          {"pair_contact_steps", std::uint64_t(pair_contact_steps_)},
          {"wall_contact_steps", std::uint64_t(wall_contact_steps_)}};
}
template <class Real>
Measures SoftSphereEngine<Real>::diagnostics() const {
  return {{"deepest_overlap_over_R", deepest_overlap_ / R_}};
}
template <class Real>
Measures SoftSphereEngine<Real>::law_parameters() const {
  if (scene_.law == ContactLawKind::hertz)
    return {{"dt", dt_}, {"hertz_K", scene_.hertz_K}, {"hertz_A_s", scene_.hertz_A}};
  return {{"dt", dt_}};
}

template class SoftSphereEngine<double>;
template class SoftSphereEngine<float>;

}  // namespace shaker
