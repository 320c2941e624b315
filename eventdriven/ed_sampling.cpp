// The event-driven backend's samples (ed_backend.hpp): spheres brought to a time without changing their
// trajectories, the state at a sample, and the exact time integrals of the flights and rests.
#include <algorithm>
#include <cmath>

#include "eventdriven/ed_backend.hpp"
#include "eventdriven/trajectory.hpp"

namespace shaker {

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
    // The plate carries a resting sphere: the change of its energy is the plate's work.
    const double before = 0.5 * vz_[i] * vz_[i] + g_ * z_[i];
    plate_at(t, z_[i], vz_[i]);
    z_[i] += R_;
    energy_.plate_work += 0.5 * vz_[i] * vz_[i] + g_ * z_[i] - before;
  } else {
    double v = vz_[i];
    z_[i] = flight_height(z_[i], v, s, g_);
    vz_[i] = flight_vertical_velocity(v, s, g_);
  }
  t0_[i] = t;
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

}  // namespace shaker
