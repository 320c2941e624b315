#include "core/drive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/drive_protocols.hpp"

namespace shaker {

namespace {
DriveEnvelope lay_out(const Scene& s) {
  const DriveProtocolEntry* protocol = find_drive_protocol(s.protocol);
  if (!protocol) throw std::logic_error("Drive: unknown protocol '" + s.protocol + "'");
  return protocol->lay_out(s);
}
}  // namespace

Drive::Drive(const Scene& s) : omega_(s.omega()), g_(s.g), envelope_(lay_out(s)) {}

double Drive::gamma(double t) const {
  return amplitude(t) * omega_ * omega_ / g_;
}

double Drive::plate_height(double t) const {
  return amplitude(t) * std::cos(omega_ * t);
}

double Drive::plate_velocity(double t) const {
  double phase = omega_ * t;
  return amplitude_rate(t) * std::cos(phase) - amplitude(t) * omega_ * std::sin(phase);
}

double Drive::plate_acceleration(double t) const {
  double phase = omega_ * t;
  return -2 * amplitude_rate(t) * omega_ * std::sin(phase) - amplitude(t) * omega_ * omega_ * std::cos(phase);
}

void Drive::plate_motion(double t, double& height, double& velocity) const {
  double A = amplitude(t), rate = amplitude_rate(t), phase = omega_ * t;
  double c = std::cos(phase), s = std::sin(phase);  // GCC fuses these into one sincos
  height = A * c;
  velocity = rate * c - A * omega_ * s;
}

double Drive::max_amplitude() const {
  return envelope_.max_amplitude();
}

double Drive::max_plate_acceleration() const {
  return envelope_.max_amplitude() * omega_ * omega_ + 2 * envelope_.max_rate() * omega_;
}

bool Drive::falls_faster_than_gravity(double t) const {
  return plate_acceleration(t) <= -g_ * (1 - kReleaseSlack / 2);  // stricter than the release test
}

double Drive::window_edge_by_bisection(double outside, double inside) const {
  // One edge of the window between the two times; returns the side inside it, within 1e-12 s.
  for (int k = 0; k < 200 && std::abs(inside - outside) > 1e-12; ++k) {
    const double mid = 0.5 * (outside + inside);
    if (mid == outside || mid == inside) break;
    (falls_faster_than_gravity(mid) ? inside : outside) = mid;
  }
  return inside;
}

double Drive::next_departure(double t) const {
  constexpr double kTwoPi = 2 * 3.14159265358979323846;
  if (envelope_.has_slopes()) return next_departure_where_amplitude_changes(t);
  double gamma = this->gamma(t);
  if (gamma <= 1) return INFINITY;
  double w = omega_, phi_c = std::acos(1 / gamma);
  double phase = std::fmod(w * t, kTwoPi);
  if (phase > kTwoPi - phi_c || phase < phi_c) return t;
  return t + (kTwoPi - phi_c - phase) / w;
}

double Drive::next_departure_where_amplitude_changes(double t) const {
  // The acceleration has a part -2 (dA/dt) omega sin(omega t): the window shifts by about 2 (dA/dt) /
  // (omega A) rad and changes width with A, so the constant-amplitude edges are estimates only. A sphere
  // resting between the estimated and the true window's end was released by neither and asked again at once,
  // forever. The window's start is found from the acceleration itself.
  constexpr double kTwoPi = 2 * 3.14159265358979323846;
  const double w = omega_;
  if (!(gamma(t) > 1)) {
    // Only a continuous rise can lift Gamma past 1 before the next change time: go to where it does.
    t = envelope_.first_rise_above(g_ / (w * w), t);
    if (!std::isfinite(t)) return INFINITY;
  }
  if (falls_faster_than_gravity(t)) return t;
  for (;;) {
    const double shift = std::atan2(2 * amplitude_rate(t) / w, amplitude(t));
    const double middle = (std::ceil((w * t - shift) / kTwoPi) * kTwoPi + shift) / w;
    if (falls_faster_than_gravity(middle)) {
      double outside = t, inside = middle;
      const double estimate = middle - std::acos(1 / gamma(t)) / w, margin = 1e-3 * period();
      if (estimate - margin > outside && !falls_faster_than_gravity(estimate - margin))
        outside = estimate - margin;
      if (estimate + margin < inside && falls_faster_than_gravity(estimate + margin))
        inside = estimate + margin;
      return window_edge_by_bisection(outside, inside);
    }
    // Past the peak without a window: none later either, unless A still rises (then the next cycle's).
    if (!envelope_.rises_after(middle)) return INFINITY;
    t = std::max(middle, t) + 0.5 * period();
  }
}

double Drive::departure_window_end(double t) const {
  constexpr double kPi = 3.14159265358979323846;
  const double gamma = this->gamma(t);
  if (gamma <= 1) return t;
  if (envelope_.has_slopes()) {  // as in next_departure: from the acceleration itself
    if (!falls_faster_than_gravity(t)) return t;
    // Half a period on is past the end: a window is shorter than that. The edge's outer side is returned.
    const double inside = window_edge_by_bisection(t + 0.5 * period(), t);
    return inside + 1e-12;
  }
  const double phi_c = std::acos(1 / gamma), phase = std::remainder(omega_ * t, 2 * kPi);  // in [-pi, pi]
  return std::abs(phase) < phi_c ? t + (phi_c - phase) / omega_ : t;
}

double Drive::departure_half_window(double t) const {
  return std::acos(1 / gamma(t)) / omega_;
}

namespace {
// Integral of v^2 over [a, a + h] for z = A(t) cos(omega t) with A linear there, A = P + rate (t - a):
// v = rate cos(u) - A omega sin(u), u = omega t. In double angles, v^2 = rate^2 (1 + cos 2u) / 2
// - rate omega A sin 2u + omega^2 A^2 (1 - cos 2u) / 2, each term a polynomial in t times a sine or cosine,
// integrated by parts. Measured from a, the polynomial terms stay small and nothing cancels catastrophically.
double linear_amplitude_speed_square(double a, double h, double P, double rate, double w) {
  const double k = 2 * w;
  auto bracket = [&](double s) {  // the antiderivative's oscillating part at a + s
    const double p = P + rate * s, sn = std::sin(k * (a + s)), cs = std::cos(k * (a + s));
    const double cos_part = 0.5 * rate * rate * sn / k;
    const double sin_part = -rate * w * (-p * cs / k + rate * sn / (k * k));
    const double square_cos =
        -0.5 * w * w * (p * p * sn / k + 2 * p * rate * cs / (k * k) - 2 * rate * rate * sn / (k * k * k));
    return cos_part + sin_part + square_cos;
  };
  const double polynomial =
      0.5 * rate * rate * h + 0.5 * w * w * (P * P * h + P * rate * h * h + rate * rate * h * h * h / 3);
  return polynomial + bracket(h) - bracket(0);
}
}  // namespace

double Drive::plate_speed_square_integral(double a, double b) const {
  if (b <= a) return 0.0;
  if (!envelope_.has_slopes())
    return plate_speed_square_integral(a, b, double_phase_sine(a), double_phase_sine(b));
  // Closed form on each piece where A is linear, between the change times (A = 0 contributes nothing).
  // Simpson's rule over the whole interval cost a sphere resting for C cycles 128 C sines per sample.
  double sum = 0, from = a;
  auto add_piece_to = [&](double edge) {
    const double to = std::min(b, edge);
    if (to > from)
      sum += linear_amplitude_speed_square(from, to - from, amplitude(from),
                                           amplitude_rate(0.5 * (from + to)), omega_);
    from = std::max(from, to);
  };
  for (double edge : envelope_.change_times()) add_piece_to(edge);
  add_piece_to(b);
  return sum;
}

}  // namespace shaker
