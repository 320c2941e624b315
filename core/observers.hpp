#pragma once
// Observables computed identically for every backend. T_H = <vx^2 + vy^2>, T_V = 2 <vz^2> and the
// kurtosis of the horizontal velocity components are time averages, from the backend's exact integrals
// over each sample interval (core/time_averages.hpp); histograms of vx / v_rms and of vz, and the
// highest sphere, come from state samples at dithered phases. Errors come from block averaging: the
// interval series is cut into `blocks` equal consecutive blocks and the error is the standard deviation
// of the block means over sqrt(blocks) (blocks of >= 1 cycle are long against the velocity correlation
// time of a few collisions; docs/MODEL.md).
#include <vector>

#include "core/archive.hpp"
#include "core/state.hpp"
#include "core/time_averages.hpp"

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
  explicit VelocityObserver(int expected_intervals = 0, int histogram_bins = 121);
  // The integrals of n spheres over one sample interval of `duration` seconds.
  void add_interval(const KineticIntegrals& interval, double duration, int n);
  // A state for the histograms and the highest sphere.
  void sample(const State& state, double plate_velocity);
  int samples() const { return static_cast<int>(t_h_.size()); }  // intervals

  Estimate horizontal_temperature(int blocks = 10) const;
  Estimate vertical_temperature(int blocks = 10) const;
  Estimate kurtosis(int blocks = 10) const;
  double max_height() const { return z_max_; }
  Histogram vx_histogram() const;  // vx / v_rms, v_rms = <vx^2>^(1/2) over the whole window
  Histogram vz_histogram() const;  // m/s
  const std::vector<double>& series_horizontal() const { return t_h_; }
  const std::vector<double>& series_vertical() const { return t_v_; }
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  void set_ranges(const State& s, double plate_velocity);
  std::vector<double> t_h_, t_v_, m2_, m4_, count_;  // per interval; count_ in sphere-seconds
  int bins_;
  double vx_range_ = 0, vz_range_ = 0;  // histograms span (-range, range)
  std::vector<double> vx_counts_, vz_counts_;
  // One sample's counts, v_x, v_y and v_z apart: increments of one bin in a row would wait on each other's
  // store. Whole numbers, so adding them to the double counts is exact.
  std::vector<int> sample_vx_, sample_vy_, sample_vz_;
  double vx2_sum_ = 0, n_total_ = 0, z_max_ = -1e300;
};

// Value sum(numerator) / sum(denominator) of two interval series; error from the ratios of `blocks` blocks.
Estimate ratio_average(const std::vector<double>& numerator, const std::vector<double>& denominator,
                       int blocks);

// Mean and block-averaging error of a series.
Estimate block_average(const std::vector<double>& series, int blocks);
// Mean of independent values (seeds) and its standard error, sqrt(scatter / (n - 1) / n); 0 for one value.
Estimate mean_and_standard_error(const std::vector<double>& values);

}  // namespace shaker
