#pragma once
// Plate kinematics z_p(t) = A(t) cos(omega t), for any protocol's envelope A(t) (core/drive_protocols.cpp).
#include <cmath>
#include <vector>

#include "core/drive_envelope.hpp"
#include "core/scene.hpp"

namespace shaker {

class Drive {
 public:
  explicit Drive(const Scene& scene);

  double omega() const { return omega_; }
  double period() const { return 2 * 3.14159265358979323846 / omega_; }
  double amplitude(double t) const { return envelope_.amplitude(t); }            // A(t), m
  double amplitude_rate(double t) const { return envelope_.amplitude_rate(t); }  // dA/dt, m/s
  double gamma(double t) const;                                                  // A(t) omega^2 / g
  double plate_height(double t) const;                                           // m
  double plate_velocity(double t) const;                                         // m/s
  double plate_acceleration(double t) const;  // m/s^2 (the impulse at a schedule step is not included)
  // Height and velocity together (one sincos): the event-driven root searches call this in their inner loop.
  void plate_motion(double t, double& height, double& velocity) const;
  // Largest plate height over all time, m.
  double max_amplitude() const;
  // Upper bound of |plate acceleration| over all time (for root bracketing).
  double max_plate_acceleration() const;
  // Times where A(t) or its slope changes (schedule steps, ramp start and end), ascending.
  const std::vector<double>& change_times() const { return envelope_.change_times(); }
  // A sphere resting on the plate leaves it when the plate accelerates downward faster than g: for
  // A cos(omega t) the phases where cos(omega t) > 1/Gamma (where A changes, where the acceleration says so).
  // The earliest such time from t on (t itself when inside the window); +inf when there is none, or none
  // before a change time (where the backend asks again).
  double next_departure(double t) const;
  // The release test itself: Gamma(t) > 1 and the plate falling faster than g, to a part in 1e9. The
  // event-driven backend lets a resting sphere leave where it holds; next_departure's edges on the ramp are
  // found with half that slack, so that they pass it.
  bool releases_resting_sphere(double t) const {
    return gamma(t) > 1 && plate_acceleration(t) <= -g_ * (1 - kReleaseSlack);
  }
  // The time from the middle of that window to its end (until the acceleration returns to -g), s.
  double departure_half_window(double t) const;
  // Inside that window, the time it ends (the acceleration back at -g); t itself outside it.
  double departure_window_end(double t) const;
  // Integral of the plate velocity squared over [a, b], m^2/s (a resting sphere's share of the vz^2
  // integral): closed form, piece by piece where A(t) is linear.
  double plate_speed_square_integral(double a, double b) const;
  // Where A is piecewise constant the integral needs only sin(2 omega t) at both ends, which callers
  // integrating many resting spheres to one time can share (the end) and keep (each rest's start): the same
  // number as above.
  bool speed_square_integral_from_sines() const { return !envelope_.has_slopes(); }
  double double_phase_sine(double t) const { return std::sin(2 * omega_ * t); }
  double plate_speed_square_integral(double a, double b, double sine_a, double sine_b) const {
    if (b <= a) return 0.0;
    const double A = amplitude(0.5 * (a + b)), w = omega_;
    return A * A * w * w * (0.5 * (b - a) - (sine_b - sine_a) / (4 * w));
  }
  // End of the whole protocol (a schedule's steps, an up-ramp's rise), 0 when it has none.
  double protocol_end() const { return envelope_.end(); }

 private:
  static constexpr double kReleaseSlack = 1e-9;
  bool falls_faster_than_gravity(double t) const;
  double window_edge_by_bisection(double outside, double inside) const;
  double next_departure_where_amplitude_changes(double t) const;
  double omega_, g_;
  DriveEnvelope envelope_;
};

}  // namespace shaker
