#include "softsphere/energy_audit.hpp"

#include <cmath>
#include <utility>

#include "core/cell_grid.hpp"
#include "core/error.hpp"
#include "softsphere/linear_spring_dashpot.hpp"

namespace shaker {

namespace {

constexpr double kInertia = 0.4;  // I / (m R^2), solid sphere

// One step's energy and contact powers for a law given as template flags (the scene's instance).
template <bool kClip, bool kSpinSlip, bool kCoulomb>
void evaluate(const Scene& scene, const State& s, double zp, double vp, double& energy,
              std::vector<double>& overlap, std::vector<double>& work, std::vector<double>& loss) {
  const SpringDashpotParameters p = SpringDashpotParameters::of(scene);
  const auto pair = PairContactLaw<true, kClip, kSpinSlip, kCoulomb>::pointwise(p);
  const PlateContactLaw<true, kClip, kSpinSlip, kCoulomb> plate{p, 0.0};
  const int n = s.size();
  const double m = scene.m, R = scene.R, qR2 = kInertia * R * R;
  energy = 0;
  for (int i = 0; i < n; ++i)
    energy +=
        m * (0.5 * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]) +
             0.5 * qR2 * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]) + scene.g * s.z[i]);
  int k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++k) {
      const double rx = minimum_image(s.x[j] - s.x[i], s.box), ry = minimum_image(s.y[j] - s.y[i], s.box);
      const double rz = s.z[j] - s.z[i], d2 = rx * rx + ry * ry + rz * rz, d = std::sqrt(d2);
      overlap[k] = 2 * R - d, work[k] = 0, loss[k] = 0;
      if (overlap[k] <= 0) continue;
      const double ux = s.vx[i] - s.vx[j], uy = s.vy[i] - s.vy[j], uz = s.vz[i] - s.vz[j];
      const double ox = s.wx[i] + s.wx[j], oy = s.wy[i] + s.wy[j], oz = s.wz[i] + s.wz[j];
      const PairContactForce f = pair(rx, ry, rz, d2, ux, uy, uz, ox, oy, oz);
      const double to_spheres =
          m * (f.fx * ux + f.fy * uy + f.fz * uz + qR2 * (f.tx * ox + f.ty * oy + f.tz * oz));
      const double approach = (ux * rx + uy * ry + uz * rz) / d;
      energy += 0.5 * m * p.Y * overlap[k] * overlap[k];
      loss[k] = -to_spheres - m * p.Y * overlap[k] * approach;
    }
  for (int i = 0; i < n; ++i, ++k) {
    overlap[k] = -INFINITY, work[k] = 0, loss[k] = 0;
    if (!scene.plate) continue;
    const double height = s.z[i] - zp, closing = vp - s.vz[i];
    const PlateContactForce f = plate(height, closing, s.vx[i], s.vy[i], s.wx[i], s.wy[i]);
    overlap[k] = f.overlap;
    if (!f.touching) continue;
    const double to_sphere =
        m * (f.fx * s.vx[i] + f.fy * s.vy[i] + f.fz * s.vz[i] + qR2 * (f.bx * s.wx[i] + f.by * s.wy[i]));
    energy += 0.5 * m * p.Y * f.overlap * f.overlap;
    work[k] = m * f.fz * vp;
    loss[k] = work[k] - to_sphere - m * p.Y * f.overlap * closing;
  }
}

}  // namespace

SoftEnergyAudit::SoftEnergyAudit(const Scene& scene, Backend& backend)
    : scene_(scene), backend_(backend), drive_(scene), step_(backend.stop_grid()) {
  if (backend.name() != "soft" || !(step_ > 0))
    throw InputError("energy audit: a soft-sphere backend is needed (it audits the time-stepped integrator)");
  const long pairs = static_cast<long>(scene.N) * (scene.N - 1) / 2;
  for (Contacts* c : {&last_, &now_})
    for (auto* v : {&c->overlap, &c->work, &c->loss}) v->assign(pairs + scene.N, 0.0);
  measure(last_, account_.initial);
  account_.energy = account_.initial;
}

void SoftEnergyAudit::measure(Contacts& c, double& energy) {
  const State& s = backend_.state();
  double zp = 0, vp = 0;
  if (scene_.plate) drive_.plate_motion(s.time, zp, vp);
  const bool clip = scene_.clip_normal_force,
             spin = scene_.tangential_velocity == TangentialVelocity::contact_point,
             coulomb = std::isfinite(scene_.mu);
  // The scene's law instance, as the engine picks it (softsphere/contact_laws.hpp).
  auto run = [&]<bool A, bool B, bool C>() {
    evaluate<A, B, C>(scene_, s, zp, vp, energy, c.overlap, c.work, c.loss);
  };
  if (clip)
    spin ? (coulomb ? run.template operator()<true, true, true>()
                    : run.template operator()<true, true, false>())
         : (coulomb ? run.template operator()<true, false, true>()
                    : run.template operator()<true, false, false>());
  else
    spin ? (coulomb ? run.template operator()<false, true, true>()
                    : run.template operator()<false, true, false>())
         : (coulomb ? run.template operator()<false, false, true>()
                    : run.template operator()<false, false, false>());
}

void SoftEnergyAudit::advance_to(double t) {
  while (backend_.time() + 0.5 * step_ < t) {
    backend_.advance_to(backend_.time() + step_);
    double energy = 0;
    measure(now_, energy);
    const Contacts& now = now_;
    for (size_t k = 0; k < now.overlap.size(); ++k) {
      const double a = last_.overlap[k], b = now.overlap[k];
      // In contact for the fraction of the step the overlap, taken linear across it, is positive.
      double share = 0, sum_work = 0, sum_loss = 0;
      if (a > 0 && b > 0)
        share = 0.5, sum_work = last_.work[k] + now.work[k], sum_loss = last_.loss[k] + now.loss[k];
      else if (b > 0 && std::isfinite(a))
        share = b / (b - a), sum_work = now.work[k], sum_loss = now.loss[k];
      else if (a > 0 && std::isfinite(b))
        share = a / (a - b), sum_work = last_.work[k], sum_loss = last_.loss[k];
      account_.plate_work += share * step_ * sum_work;
      account_.dissipated += share * step_ * sum_loss;
    }
    account_.energy = energy;
    std::swap(last_, now_);  // the two steps' buffers trade places: no allocation a step
  }
}

}  // namespace shaker
