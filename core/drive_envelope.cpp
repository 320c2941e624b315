#include "core/drive_envelope.hpp"

#include <stdexcept>

namespace shaker {

DriveEnvelope::DriveEnvelope(std::vector<EnvelopePiece> pieces, double end)
    : pieces_(std::move(pieces)), end_(end) {
  if (pieces_.empty()) throw std::logic_error("DriveEnvelope: no pieces");
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    const EnvelopePiece& p = pieces_[k];
    if (k > 0 && p.start < pieces_[k - 1].start) throw std::logic_error("DriveEnvelope: pieces out of order");
    starts_.push_back(p.start);
    if (k > 0) changes_.push_back(p.start);
    const double next = k + 1 < pieces_.size() ? pieces_[k + 1].start : INFINITY;
    if (p.sloped() && std::isfinite(p.slope_end) && p.slope_end != next) changes_.push_back(p.slope_end);
    max_amplitude_ = std::max(max_amplitude_, p.scale * p.level);
    if (!p.sloped()) continue;
    has_slopes_ = true;
    max_rate_ = std::max(max_rate_, std::abs(p.scale / p.time_scale));
    const double until = std::min(next, p.slope_end);
    if (p.rises())
      max_amplitude_ = std::max(max_amplitude_, p.scale * (p.level + (until - p.start) / p.time_scale));
  }
  std::sort(changes_.begin(), changes_.end());
}

bool DriveEnvelope::rises_after(double t) const {
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    const double next = k + 1 < pieces_.size() ? pieces_[k + 1].start : INFINITY;
    if (pieces_[k].rises() && std::min(next, pieces_[k].slope_end) > t) return true;
  }
  return false;
}

double DriveEnvelope::first_rise_above(double a, double t) const {
  if (amplitude(t) > a) return t;
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    const EnvelopePiece& p = pieces_[k];
    const double next = k + 1 < pieces_.size() ? pieces_[k + 1].start : INFINITY;
    const double until = std::min(next, p.slope_end);
    if (!p.rises() || until <= t) continue;
    // A = a at `cross` to rounding: the first of a few growing steps past it where A > a.
    const double cross = std::max({t, p.start, p.start + p.time_scale * (a / p.scale - p.level)});
    if (cross >= until) continue;
    double step = 1e-15 * std::max(std::abs(cross), 1e-9);
    for (double s = cross; s < until; s += step, step *= 2)
      if (amplitude(s) > a) return s;
  }
  return INFINITY;
}

}  // namespace shaker
