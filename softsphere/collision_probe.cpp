#include "softsphere/collision_probe.hpp"

#include <cmath>

#include "core/drive.hpp"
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

// Signed gap of the staged contact: distance minus 2R, or height above the plate minus R.
double contact_gap(const Collision& c, const Drive& drive, const State& q) {
  if (c.pair) {
    double dx = q.x[1] - q.x[0], dy = q.y[1] - q.y[0], dz = q.z[1] - q.z[0];
    return std::sqrt(dx * dx + dy * dy + dz * dz) - 2 * c.scene.R;
  }
  return q.z[0] - drive.plate_height(q.time) - c.scene.R;
}
}  // namespace

Collision stage_pair(const Scene& base, double vn, double vt, double dt, double onset_phase) {
  Collision c;
  c.scene = probe_scene(base, 2, false, dt);
  c.pair = true, c.normal_speed = vn, c.tangential_speed = vt;
  const Scene& s = c.scene;
  State& st = c.start = empty(s);
  const double h = SoftSphereBackend::fitted_time_step(s);
  // Contact begins onset_phase of a step after the first step boundary.
  double gap0 = vn * h * (1 + onset_phase), mid = 0.5 * st.box;
  st.x[0] = mid - s.R - 0.5 * gap0, st.x[1] = mid + s.R + 0.5 * gap0;
  st.y[0] = st.y[1] = mid, st.z[0] = st.z[1] = 10 * s.R;
  st.vx[0] = 0.5 * vn, st.vx[1] = -0.5 * vn, st.vy[0] = 0.5 * vt, st.vy[1] = -0.5 * vt;
  return c;
}

Collision stage_wall(const Scene& base, double vn, double vt, double dt, double onset_phase) {
  Collision c;
  c.scene = probe_scene(base, 1, true, dt);
  c.pair = false, c.normal_speed = vn, c.tangential_speed = vt;
  State& st = c.start = empty(c.scene);
  const double h = SoftSphereBackend::fitted_time_step(c.scene);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = c.scene.R + vn * h * (1 + onset_phase);
  st.vz[0] = -vn, st.vx[0] = vt;
  return c;
}

Collision stage_drop(const Scene& base, double vn, double vt, double dt, double onset_phase,
                     double plate_phase) {
  Collision c = stage_wall(base, vn, vt, dt, onset_phase);
  Scene& s = c.scene;
  s.g = base.g, s.Gamma = base.Gamma, s.nu = base.nu;
  State& st = c.start;
  const Drive drive(s);
  st.time = plate_phase / drive.omega();
  st.z[0] += drive.plate_height(st.time);
  st.wy[0] = 0.3 * vt / s.R, st.wx[0] = -0.2 * vt / s.R;  // spin feeds the slip
  return c;
}

void measure_collision(const Collision& c, const State& q, ProbeResult& r) {
  const Scene& s = c.scene;
  const bool spin = s.tangential_velocity == TangentialVelocity::contact_point;
  if (c.pair) {
    r.restitution = (q.vx[1] - q.vx[0]) / c.normal_speed;
    double slip = (q.vy[0] - q.vy[1]) + (spin ? s.R * (q.wz[0] + q.wz[1]) : 0.0);
    r.tangential_restitution = c.tangential_speed != 0 ? -slip / c.tangential_speed : 0.0;
  } else {
    r.restitution = q.vz[0] / c.normal_speed;
    double slip = q.vx[0] - (spin ? s.R * q.wy[0] : 0.0);
    r.tangential_restitution = c.tangential_speed != 0 ? -slip / c.tangential_speed : 0.0;
  }
}

ProbeResult probe(const Collision& c) {
  SoftSphereBackend b(c.scene, c.start);
  const Drive drive(c.scene);
  ProbeResult r;
  r.dt = b.time_step();
  const double h = r.dt, t0 = c.start.time;
  double prev = contact_gap(c, drive, b.state()), t_in = -1;
  for (long k = 1; k < 100'000'000; ++k) {
    b.advance_to(t0 + k * h);
    double g = contact_gap(c, drive, b.state());
    r.max_overlap = std::max(r.max_overlap, -g);
    if (t_in < 0 && g < 0) t_in = (k - 1) * h + h * prev / (prev - g);
    if (t_in >= 0 && g >= 0) {
      r.contact_duration = (k - 1) * h + h * (-prev) / (g - prev) - t_in;
      r.steps = k;
      // The step's force is the average over its cell, which still holds the end of the contact: read the
      // velocities one step later, in free flight.
      r.measured_at = t0 + (k + 1) * h;
      b.advance_to(r.measured_at);
      measure_collision(c, b.state(), r);
      return r;
    }
    prev = g;
  }
  throw IntegrityError("collision probe: the spheres never separated");
}

ProbeResult probe_pair(const Scene& s, double vn, double vt, double dt, double onset_phase) {
  return probe(stage_pair(s, vn, vt, dt, onset_phase));
}

ProbeResult probe_wall(const Scene& s, double vn, double vt, double dt, double onset_phase) {
  return probe(stage_wall(s, vn, vt, dt, onset_phase));
}

}  // namespace shaker
