#include "softsphere/collision_probe.hpp"

#include <cmath>

#include "core/error.hpp"
#include "softsphere/soft_backend.hpp"

namespace shaker {

namespace {
Scene probe_scene(const Scene& base, int n, bool plate, double dt) {
  Scene s = base;
  s.N = n;
  s.rho = 0.01;
  s.g = 0;
  s.plate = plate;
  s.Gamma = 0;
  s.nu = 10;
  s.samples_per_cycle = 1;
  s.dt = dt;
  return s;
}

State empty(const Scene& s) {
  State st;
  st.resize(s.N);
  st.box = s.box_side();
  st.radius = s.R;
  return st;
}

template <class Gap, class Measure>
ProbeResult run_probe(SoftSphereBackend& b, const Gap& gap, const Measure& measure) {
  ProbeResult r;
  r.dt = b.time_step();
  const double h = r.dt;
  double prev = gap(b.state()), t_in = -1;
  for (long k = 1; k < 100'000'000; ++k) {
    b.advance_to(k * h);
    const State& now = b.state();
    double g = gap(now);
    r.max_overlap = std::max(r.max_overlap, -g);
    if (t_in < 0 && g < 0) t_in = (k - 1) * h + h * prev / (prev - g);
    if (t_in >= 0 && g >= 0) {
      r.contact_duration = (k - 1) * h + h * (-prev) / (g - prev) - t_in;
      r.steps = k;
      measure(now, r);
      return r;
    }
    prev = g;
  }
  throw IntegrityError("collision probe: the spheres never separated");
}
}  // namespace

ProbeResult probe_pair(const Scene& base, double vn, double vt, double dt, double onset_phase) {
  Scene s = probe_scene(base, 2, false, dt);
  State st = empty(s);
  const double h = SoftSphereBackend::fitted_time_step(s);
  // Start so that contact begins onset_phase of a step after the first step boundary.
  double gap0 = vn * h * (1 + onset_phase), c = 0.5 * st.box;
  st.x[0] = c - s.R - 0.5 * gap0, st.x[1] = c + s.R + 0.5 * gap0;
  st.y[0] = st.y[1] = c, st.z[0] = st.z[1] = 10 * s.R;
  st.vx[0] = 0.5 * vn, st.vx[1] = -0.5 * vn, st.vy[0] = 0.5 * vt, st.vy[1] = -0.5 * vt;
  SoftSphereBackend b(s, st);
  auto gap = [&](const State& q) {
    double dx = q.x[1] - q.x[0], dy = q.y[1] - q.y[0], dz = q.z[1] - q.z[0];
    return std::sqrt(dx * dx + dy * dy + dz * dz) - 2 * s.R;
  };
  return run_probe(b, gap, [&](const State& q, ProbeResult& r) {
    r.restitution = (q.vx[1] - q.vx[0]) / vn;
    bool spin = s.tangential_velocity == TangentialVelocity::contact_point;
    double slip = (q.vy[0] - q.vy[1]) + (spin ? s.R * (q.wz[0] + q.wz[1]) : 0.0);
    r.tangential_restitution = vt != 0 ? -slip / vt : 0.0;
  });
}

ProbeResult probe_wall(const Scene& base, double vn, double vt, double dt, double onset_phase) {
  Scene s = probe_scene(base, 1, true, dt);
  State st = empty(s);
  const double h = SoftSphereBackend::fitted_time_step(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = s.R + vn * h * (1 + onset_phase);
  st.vz[0] = -vn, st.vx[0] = vt;
  SoftSphereBackend b(s, st);
  return run_probe(
      b, [&](const State& q) { return q.z[0] - s.R; },
      [&](const State& q, ProbeResult& r) {
        r.restitution = q.vz[0] / vn;
        bool spin = s.tangential_velocity == TangentialVelocity::contact_point;
        double slip = q.vx[0] - (spin ? s.R * q.wy[0] : 0.0);
        r.tangential_restitution = vt != 0 ? -slip / vt : 0.0;
      });
}

}  // namespace shaker
