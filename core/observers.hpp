#pragma once
// Observables sampled identically for every backend: T_H = <vx^2 + vy^2>, T_V = 2 <vz^2>, the kurtosis of the
// horizontal velocity components, histograms of vx / v_rms and of vz. Errors come from block averaging: the
// sample series is cut into `blocks` equal consecutive blocks and the error is the standard deviation of the
// block means over sqrt(blocks) (blocks of >= 1 cycle are long against the velocity correlation time of a few
// collisions; docs/MODEL.md says so).
#include <vector>

#include "core/archive.hpp"
#include "core/state.hpp"

namespace shaker {

struct Estimate {
  double value = 0, error = 0;
};

struct Histogram {
  std::vector<double> centres;  // bin centres (for vx: in units of v_rms)
  std::vector<double> density;  // normalised to unit area
};

class VelocityObserver {
 public:
  explicit VelocityObserver(int expected_samples = 0, int histogram_bins = 121);
  void sample(const State& state, double plate_velocity);
  int samples() const { return static_cast<int>(t_h_.size()); }

  Estimate horizontal_temperature(int blocks = 10) const;
  Estimate vertical_temperature(int blocks = 10) const;
  Estimate kurtosis(int blocks = 10) const;
  double max_height() const { return z_max_; }
  Histogram vx_histogram() const;  // vx / v_rms, v_rms = <vx^2>^(1/2) over the whole window
  Histogram vz_histogram() const;  // m/s
  const std::vector<double>& series_horizontal() const { return t_h_; }
  const std::vector<double>& series_vertical() const { return t_v_; }
  // Moments of one sample: sums over particles of vx^2+vy^2 etc. for the kurtosis of that sample alone.
  double sample_kurtosis(int k) const { return 2 * count_[k] * m4_[k] / (m2_[k] * m2_[k]); }
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  void set_ranges(const State& s, double plate_velocity);
  std::vector<double> t_h_, t_v_, m2_, m4_, count_;
  int bins_;
  double vx_range_ = 0, vz_range_ = 0;  // histograms span (-range, range)
  std::vector<double> vx_counts_, vz_counts_;
  double vx2_sum_ = 0, n_total_ = 0, z_max_ = -1e300;
};

// Mean and block-averaging error of a series.
Estimate block_average(const std::vector<double>& series, int blocks);
// Mean of independent values (seeds) and its standard error, sqrt(scatter / (n - 1) / n); 0 for one value.
Estimate mean_and_standard_error(const std::vector<double>& values);

}  // namespace shaker
