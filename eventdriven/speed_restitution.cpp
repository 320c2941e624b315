#include "eventdriven/speed_restitution.hpp"

#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "core/hertz_law.hpp"

namespace shaker {

namespace {
constexpr double kLowest = 1e-4, kHighest = 10;
constexpr int kPerDecade = 32;
}  // namespace

struct SpeedRestitution::Table {
  std::vector<double> log_a, loss, duration;  // log a, (1 - e)/a, t_c/tau
  gsl_interp *loss_spline = nullptr, *duration_spline = nullptr;

  explicit Table(bool clipped) {
    const int n = 5 * kPerDecade + 1;
    for (int k = 0; k < n; ++k) {
      const double a = kLowest * std::pow(10.0, static_cast<double>(k) / kPerDecade);
      const HertzCollision c = scaled_hertz_collision(a, clipped);
      log_a.push_back(std::log(a)), loss.push_back((1 - c.restitution) / a),
          duration.push_back(c.contact_duration);
    }
    loss_spline = gsl_interp_alloc(gsl_interp_cspline, n);
    duration_spline = gsl_interp_alloc(gsl_interp_cspline, n);
    gsl_interp_init(loss_spline, log_a.data(), loss.data(), n);
    gsl_interp_init(duration_spline, log_a.data(), duration.data(), n);
  }
  ~Table() {
    gsl_interp_free(loss_spline);
    gsl_interp_free(duration_spline);
  }
  Table(const Table&) = delete;
  Table& operator=(const Table&) = delete;

  // (1 - e)/a and t_c/tau at a. gsl_interp_eval keeps no state: safe from every thread.
  void at(double a, double& loss_over_a, double& duration_over_tau) const {
    if (a < kLowest) {
      loss_over_a = kHertzFirstOrderLoss, duration_over_tau = kHertzElasticDuration;
      return;
    }
    const double x = std::min(std::log(a), log_a.back());
    loss_over_a = gsl_interp_eval(loss_spline, log_a.data(), loss.data(), x, nullptr);
    duration_over_tau = gsl_interp_eval(duration_spline, log_a.data(), duration.data(), x, nullptr);
  }
};

namespace {
std::shared_ptr<const SpeedRestitution::Table> shared_table(bool clipped) {
  static std::mutex mutex;
  static std::shared_ptr<const SpeedRestitution::Table> tables[2];
  std::lock_guard<std::mutex> lock(mutex);
  auto& t = tables[clipped];
  if (!t) t = std::make_shared<const SpeedRestitution::Table>(clipped);
  return t;
}
}  // namespace

SpeedRestitution::SpeedRestitution(const Scene& scene, ContactGeometry geometry)
    : table_(shared_table(scene.clip_normal_force)), scene_(scene), geometry_(geometry) {
  const HertzLaw law = hertz_law(scene, geometry);
  kappa_ = law.kappa, A_ = law.A;
}

double SpeedRestitution::normal(double v) const {
  if (!(v > 0)) return 1;
  const double a = A_ * std::pow(kappa_, 0.4) * std::pow(v, 0.2);
  double loss, duration;
  table_->at(a, loss, duration);
  return std::max(0.0, 1 - loss * a);
}

double SpeedRestitution::contact_duration(double v) const {
  const double speed = std::max(v, 1e-12);  // a touch at rest lasts as long as the slowest tabulated one
  const double tau = std::pow(kappa_, -0.4) * std::pow(speed, -0.2);
  double loss, duration;
  table_->at(A_ * tau > 0 ? A_ / tau : 0, loss, duration);
  return duration * tau;
}

void SpeedRestitution::at(double v, double& e, double& beta) const {
  const double speed = std::max(v, 1e-12), tau = std::pow(kappa_, -0.4) * std::pow(speed, -0.2), a = A_ / tau;
  double loss, duration;
  table_->at(a, loss, duration);
  e = v > 0 ? std::max(0.0, 1 - loss * a) : 1.0;
  beta = scene_.gamma_s > 0 ? slip_restitution(scene_, geometry_, duration * tau) : -1;
}

double SpeedRestitution::tangential(double v) const {
  return scene_.gamma_s > 0 ? slip_restitution(scene_, geometry_, contact_duration(v)) : -1;
}

}  // namespace shaker
