#include "softsphere/collision_reference.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>

#include "core/drive.hpp"
#include "core/spring_dashpot.hpp"

namespace shaker {

namespace {
using Vec3 = Eigen::Vector3d;
constexpr int kPerSphere = 9;  // position, velocity, spin

struct Problem {
  const Collision* c;
  Drive drive;
  bool in_contact = false;
};

Vec3 part(const double* y, int sphere, int what) {
  return Vec3(y + kPerSphere * sphere + 3 * what);
}

// Signed gap of the staged contact at time t.
double gap(const Problem& p, double t, const double* y) {
  const Scene& s = p.c->scene;
  if (p.c->pair) return (part(y, 1, 0) - part(y, 0, 0)).norm() - 2 * s.R;
  return y[2] - p.drive.plate_height(t) - s.R;
}

int rhs(double t, const double* y, double* dydt, void* params) {
  const Problem& p = *static_cast<const Problem*>(params);
  const Scene& s = p.c->scene;
  const int n = p.c->pair ? 2 : 1;
  std::array<Vec3, 2> accel{Vec3(0, 0, -s.g), Vec3(0, 0, -s.g)}, spin_rate{Vec3::Zero(), Vec3::Zero()};
  const bool spin = s.tangential_velocity == TangentialVelocity::contact_point;
  const double inertia = 0.4 * s.R * s.R;  // I / m of a solid sphere
  if (p.in_contact) {
    // The force continues smoothly past the gap's zero: bisection looks for that zero.
    if (p.c->pair) {
      const Vec3 r = part(y, 1, 0) - part(y, 0, 0), u = part(y, 0, 1) - part(y, 1, 1);
      const double d = r.norm();
      const Vec3 normal = r / d;  // from 0 to 1
      const double lever = s.lever_arm == LeverArm::radius ? s.R : 0.5 * d;
      double fn = s.Y * (2 * s.R - d) + s.gamma_n * u.dot(normal);
      if (s.clip_normal_force) fn = std::max(fn, 0.0);
      Vec3 slip = u;
      if (spin) slip += lever * (part(y, 0, 2) + part(y, 1, 2)).cross(normal);
      const Vec3 tangential = -s.gamma_s * (slip - slip.dot(normal) * normal);
      const Vec3 on_0 = -fn * normal + tangential;
      const Vec3 torque = (lever * normal).cross(tangential) / inertia;  // the same on both
      accel[0] += on_0, accel[1] -= on_0;
      spin_rate[0] += torque, spin_rate[1] += torque;
    } else {
      double zp, vp;
      p.drive.plate_motion(t, zp, vp);
      const Vec3 v = part(y, 0, 1), w = part(y, 0, 2);
      const double height = y[2] - zp;
      const double lever = s.lever_arm == LeverArm::radius ? s.R : height;
      double fn = s.Y * (s.R - height) + s.gamma_n * (vp - v.z());
      if (s.clip_normal_force) fn = std::max(fn, 0.0);
      const Vec3 down(0, 0, -1);
      Vec3 slip = v - Vec3(0, 0, vp);
      if (spin) slip += w.cross(lever * down);
      const Vec3 tangential = -s.gamma_s * Vec3(slip.x(), slip.y(), 0);
      accel[0] += Vec3(0, 0, fn) + tangential;
      spin_rate[0] += (lever * down).cross(tangential) / inertia;
    }
  }
  for (int i = 0; i < n; ++i) {
    const double* q = y + kPerSphere * i;
    double* dq = dydt + kPerSphere * i;
    for (int k = 0; k < 3; ++k) dq[k] = q[3 + k], dq[3 + k] = accel[i][k], dq[6 + k] = spin_rate[i][k];
  }
  return GSL_SUCCESS;
}

class Integrator {
 public:
  Integrator(Problem& p, int dimension) : sys_{rhs, nullptr, static_cast<size_t>(dimension), &p} {
    driver_ = gsl_odeiv2_driver_alloc_y_new(&sys_, gsl_odeiv2_step_rk8pd, 1e-9, 1e-16, 1e-12);
  }
  ~Integrator() { gsl_odeiv2_driver_free(driver_); }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;
  // y from t0 to t1 in the current phase.
  void run(double t0, double t1, double* y) {
    if (t1 <= t0) return;
    gsl_odeiv2_driver_reset(driver_);
    gsl_odeiv2_driver_reset_hstart(driver_, std::min(1e-7, t1 - t0));
    double t = t0;
    if (gsl_odeiv2_driver_apply(driver_, &t, t1, y) != GSL_SUCCESS)
      throw std::runtime_error("collision reference: the GSL integration failed");
  }

 private:
  gsl_odeiv2_system sys_;
  gsl_odeiv2_driver* driver_;
};
}  // namespace

ProbeResult reference_collision(const Collision& c, double measured_at) {
  Problem p{&c, Drive(c.scene)};
  const int n = c.pair ? 2 : 1, dimension = kPerSphere * n;
  std::array<double, 2 * kPerSphere> y{};
  for (int i = 0; i < n; ++i) {
    const double q[kPerSphere] = {c.start.x[i],  c.start.y[i],  c.start.z[i],  c.start.vx[i], c.start.vy[i],
                                  c.start.vz[i], c.start.wx[i], c.start.wy[i], c.start.wz[i]};
    std::copy(q, q + kPerSphere, y.begin() + kPerSphere * i);
  }
  Integrator integrator(p, dimension);
  const double chunk =
      contact_duration(c.scene, c.pair ? ContactGeometry::pair : ContactGeometry::wall) / 400;
  ProbeResult r;
  double t = c.start.time, t_in = -1;
  // Advance until the gap changes sign in the current phase, then bisect for the crossing and switch.
  auto next_crossing = [&](bool from_apart) {
    for (int k = 0; k < 10'000'000; ++k) {
      auto before = y;
      integrator.run(t, t + chunk, y.data());
      const double g = gap(p, t + chunk, y.data());
      if (!from_apart) r.max_overlap = std::max(r.max_overlap, -g);
      if (from_apart ? g < 0 : g >= 0) {
        double lo = t, hi = t + chunk;
        for (int b = 0; b < 60 && hi - lo > 1e-15 * hi; ++b) {
          const double mid = 0.5 * (lo + hi);
          auto trial = before;
          integrator.run(t, mid, trial.data());
          const double gm = gap(p, mid, trial.data());
          ((from_apart ? gm < 0 : gm >= 0) ? hi : lo) = mid;
        }
        integrator.run(t, hi, before.data());
        y = before, t = hi;
        return;
      }
      t += chunk;
    }
    throw std::runtime_error("collision reference: the contact never began or ended");
  };
  next_crossing(true);
  t_in = t;
  p.in_contact = true;
  next_crossing(false);
  r.contact_duration = t - t_in;
  p.in_contact = false;
  if (measured_at < t)
    throw std::invalid_argument("collision reference: measured_at lies inside the contact");
  integrator.run(t, measured_at, y.data());
  State q = c.start;
  for (int i = 0; i < n; ++i) {
    const double* s = y.data() + kPerSphere * i;
    q.x[i] = s[0], q.y[i] = s[1], q.z[i] = s[2], q.vx[i] = s[3], q.vy[i] = s[4], q.vz[i] = s[5];
    q.wx[i] = s[6], q.wy[i] = s[7], q.wz[i] = s[8];
  }
  q.time = measured_at;
  r.measured_at = measured_at;
  measure_collision(c, q, r);
  return r;
}

}  // namespace shaker
