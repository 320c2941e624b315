#include "core/observers.hpp"

#include <algorithm>
#include <cmath>

namespace shaker {

Estimate mean_and_standard_error(const std::vector<double>& values) {
  Estimate e;
  if (values.empty()) return e;
  const double n = static_cast<double>(values.size());
  double scatter = 0;
  for (double x : values) e.value += x / n;
  for (double x : values) scatter += (x - e.value) * (x - e.value);
  e.error = values.size() > 1 ? std::sqrt(scatter / (n - 1) / n) : 0.0;
  return e;
}

Estimate block_average(const std::vector<double>& series, int blocks) {
  Estimate e;
  const int n = static_cast<int>(series.size());
  if (n == 0) return e;
  double sum = 0;
  for (double v : series) sum += v;
  e.value = sum / n;
  blocks = std::min(blocks, n);
  if (blocks < 2) return e;
  const int len = n / blocks;
  std::vector<double> means(blocks, 0.0);
  for (int b = 0; b < blocks; ++b) {
    for (int i = b * len; i < (b + 1) * len; ++i) means[b] += series[i];
    means[b] /= len;
  }
  // Two passes: the one-pass formula loses all digits when the scatter is small against the mean.
  double mean = 0, var = 0;
  for (double m : means) mean += m;
  mean /= blocks;
  for (double m : means) var += (m - mean) * (m - mean);
  var /= blocks - 1;
  e.error = std::sqrt(var / blocks);
  return e;
}

Estimate ratio_average(const std::vector<double>& numerator, const std::vector<double>& denominator,
                       int blocks) {
  Estimate e;
  const int n = static_cast<int>(numerator.size());
  auto ratio = [&](int a, int b) {
    double top = 0, bottom = 0;
    for (int i = a; i < b; ++i) top += numerator[i], bottom += denominator[i];
    return bottom > 0 ? top / bottom : 0.0;
  };
  e.value = ratio(0, n);
  blocks = std::min(blocks, n);
  if (blocks < 2) return e;
  const int len = n / blocks;
  std::vector<double> per_block;
  for (int b = 0; b < blocks; ++b) per_block.push_back(ratio(b * len, (b + 1) * len));
  e.error = block_average(per_block, blocks).error;
  return e;
}

VelocityObserver::VelocityObserver(int expected_intervals, int histogram_bins) : bins_(histogram_bins) {
  for (auto* v : {&t_h_, &t_v_, &m2_, &m4_, &count_}) v->reserve(expected_intervals);
  vx_counts_.assign(bins_, 0);
  vz_counts_.assign(bins_, 0);
}

void VelocityObserver::set_ranges(const State& s, double plate_velocity) {
  // Ranges fixed at the first sample so that counts accumulate without storing velocities.
  // Plain loops, not Eigen's reductions: those sum in an order set by the build's vector width, and the
  // numbers would then depend on the machine.
  double sx = 0, sy = 0, vz_max = std::abs(plate_velocity);
  for (int i = 0; i < s.size(); ++i)
    sx += s.vx[i] * s.vx[i], sy += s.vy[i] * s.vy[i], vz_max = std::max(vz_max, std::abs(s.vz[i]));
  double vx2 = (sx + sy) / (2.0 * s.size());
  vx_range_ = 12 * std::sqrt(std::max(vx2, 1e-300));
  vz_range_ = 2 * std::max(vz_max, 1e-12);
}

void VelocityObserver::add_interval(const KineticIntegrals& d, double duration, int n) {
  const double sphere_seconds = n * duration;
  t_h_.push_back(d.horizontal_square / sphere_seconds);
  t_v_.push_back(2 * d.vertical_square / sphere_seconds);
  m2_.push_back(d.horizontal_square);
  m4_.push_back(d.horizontal_fourth);
  count_.push_back(sphere_seconds);
}

void VelocityObserver::sample(const State& s, double plate_velocity) {
  if (n_total_ == 0) set_ranges(s, plate_velocity);
  const int n = s.size();
  for (auto* counts : {&sample_vx_, &sample_vy_, &sample_vz_}) counts->assign(bins_, 0);
  double h2 = 0;
  const int bins = bins_;
  auto bin = [bins](double v, double range, int* counts) {
    int k = static_cast<int>(std::floor((v + range) / (2 * range) * bins));
    if (k >= 0 && k < bins) counts[k] += 1;
  };
  for (int i = 0; i < n; ++i) {
    h2 += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i];
    bin(s.vx[i], vx_range_, sample_vx_.data());
    bin(s.vy[i], vx_range_, sample_vy_.data());
    bin(s.vz[i], vz_range_, sample_vz_.data());
    z_max_ = std::max(z_max_, s.z[i]);
  }
  for (int k = 0; k < bins; ++k)
    vx_counts_[k] += sample_vx_[k] + sample_vy_[k], vz_counts_[k] += sample_vz_[k];
  vx2_sum_ += h2;
  n_total_ += 2.0 * n;
}

Estimate VelocityObserver::horizontal_temperature(int blocks) const {
  return block_average(t_h_, blocks);
}
Estimate VelocityObserver::vertical_temperature(int blocks) const {
  return block_average(t_v_, blocks);
}

Estimate VelocityObserver::kurtosis(int blocks) const {
  // kappa = <v^4>/<v^2>^2 over all horizontal components of the window; error from per-block kurtosis.
  Estimate e;
  const int n = samples();
  if (n == 0) return e;
  auto window = [&](int a, int b) {
    double s2 = 0, s4 = 0, c = 0;
    for (int i = a; i < b; ++i) s2 += m2_[i], s4 += m4_[i], c += 2 * count_[i];
    return s2 > 0 ? (s4 / c) / ((s2 / c) * (s2 / c)) : 0.0;
  };
  e.value = window(0, n);
  blocks = std::min(blocks, n);
  if (blocks < 2) return e;
  int len = n / blocks;
  std::vector<double> per_block;
  for (int b = 0; b < blocks; ++b) per_block.push_back(window(b * len, (b + 1) * len));
  e.error = block_average(per_block, blocks).error;
  return e;
}

Histogram VelocityObserver::vx_histogram() const {
  Histogram h;
  double v_rms = std::sqrt(vx2_sum_ / std::max(n_total_, 1.0));
  double width = 2 * vx_range_ / bins_, total = 0;
  for (double c : vx_counts_) total += c;
  for (int k = 0; k < bins_; ++k) {
    h.centres.push_back((-vx_range_ + (k + 0.5) * width) / v_rms);
    h.density.push_back(total > 0 ? vx_counts_[k] / (total * width / v_rms) : 0.0);
  }
  return h;
}

Histogram VelocityObserver::vz_histogram() const {
  Histogram h;
  double width = 2 * vz_range_ / bins_, total = 0;
  for (double c : vz_counts_) total += c;
  for (int k = 0; k < bins_; ++k) {
    h.centres.push_back(-vz_range_ + (k + 0.5) * width);
    h.density.push_back(total > 0 ? vz_counts_[k] / (total * width) : 0.0);
  }
  return h;
}

}  // namespace shaker

namespace shaker {

void VelocityObserver::save(ArchiveWriter& a) const {
  a.put("obs.t_h", t_h_), a.put("obs.t_v", t_v_), a.put("obs.m2", m2_), a.put("obs.m4", m4_);
  a.put("obs.count", count_), a.put("obs.vx_counts", vx_counts_), a.put("obs.vz_counts", vz_counts_);
  a.put("obs.scalars", std::vector<double>{vx_range_, vz_range_, vx2_sum_, n_total_, z_max_});
}

void VelocityObserver::load(ArchiveReader& a) {
  a.get("obs.t_h", t_h_), a.get("obs.t_v", t_v_), a.get("obs.m2", m2_), a.get("obs.m4", m4_);
  a.get("obs.count", count_), a.get("obs.vx_counts", vx_counts_), a.get("obs.vz_counts", vz_counts_);
  std::vector<double> v;
  a.get("obs.scalars", v);
  if (v.size() != 5 || vx_counts_.size() != size_t(bins_) || vz_counts_.size() != size_t(bins_) ||
      t_v_.size() != t_h_.size() || m2_.size() != t_h_.size() || m4_.size() != t_h_.size() ||
      count_.size() != t_h_.size())
    a.fail("observer fields disagree");
  vx_range_ = v[0], vz_range_ = v[1], vx2_sum_ = v[2], n_total_ = v[3], z_max_ = v[4];
}

}  // namespace shaker
