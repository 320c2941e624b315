#pragma once
// The amplitude A(t) of the plate's motion z_p = A(t) cos(omega t), for every protocol: piecewise linear,
// each piece A = scale (level + (t - start) / time_scale), never below 0, where time_scale is infinite on a
// flat piece and negative on a falling one. A protocol only lays out its pieces (core/drive_protocols.cpp);
// the drive and the backends ask the envelope, never which protocol is running.
#include <algorithm>
#include <cmath>
#include <vector>

namespace shaker {

struct EnvelopePiece {
  double start = 0;              // s; the piece holds until the next one starts
  double scale = 0;              // m
  double level = 1;              // A / scale at `start`
  double time_scale = INFINITY;  // s: A changes by `scale` in this time; infinite: flat
  double slope_end = INFINITY;   // s: A changes on (start, slope_end) only; past it, A stays clamped at 0
  bool sloped() const { return std::isfinite(time_scale); }
  bool rises() const { return sloped() && time_scale > 0; }
};

class DriveEnvelope {
 public:
  // Pieces in ascending start; the first holds for all earlier times too. `end` is when the protocol is
  // over (0 when it never is), for callers that run a protocol to its end.
  DriveEnvelope(std::vector<EnvelopePiece> pieces, double end = 0);

  double amplitude(double t) const {  // m
    const EnvelopePiece& p = pieces_.size() == 1 ? pieces_[0] : piece_at(t);
    if (!p.sloped()) return p.scale * p.level;
    return p.scale * std::max(0.0, p.level + (t - p.start) / p.time_scale);
  }
  // dA/dt, m/s; 0 at the knots, where the one-sided slopes differ: a caller integrating across a knot
  // splits there (change_times).
  double amplitude_rate(double t) const {
    if (!has_slopes_) return 0.0;
    const EnvelopePiece& p = piece_at(t);
    if (!p.sloped() || !(t > p.start && t < p.slope_end)) return 0.0;
    return p.scale / p.time_scale;
  }
  bool has_slopes() const { return has_slopes_; }
  // Whether A rises continuously somewhere after t (a step up is a change time instead).
  bool rises_after(double t) const;
  // The first time from t on where A > a by a continuous rise (t itself when A(t) > a already); +inf when A
  // never rises past a that way.
  double first_rise_above(double a, double t) const;
  double max_amplitude() const { return max_amplitude_; }  // m
  double max_rate() const { return max_rate_; }            // m/s, of |dA/dt|
  // Where A or its slope changes (each piece's start after the first, each slope's end), ascending.
  const std::vector<double>& change_times() const { return changes_; }
  double end() const { return end_; }

 private:
  const EnvelopePiece& piece_at(double t) const {
    auto it = std::upper_bound(starts_.begin(), starts_.end(), t);
    return pieces_[it == starts_.begin() ? 0 : (it - starts_.begin()) - 1];
  }
  std::vector<EnvelopePiece> pieces_;
  std::vector<double> starts_, changes_;
  bool has_slopes_ = false;
  double max_amplitude_ = 0, max_rate_ = 0, end_ = 0;
};

}  // namespace shaker
