// The viscoelastic Hertz law's collision (core/hertz_law) against its closed forms: the elastic contact
// duration and depth, the first-order loss, the v^{1/5} and v^{-1/5} scalings, and the matching's round trip.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/hertz_law.hpp"

using namespace shaker;

TEST_CASE("an elastic Hertz collision lasts and reaches what energy and quadrature say", "[hertz]") {
  // Energy: 1/2 = (2/5) x_max^{5/2}; duration 2 x_max int_0^1 dx / sqrt(1 - x^{5/2}), the integral a Beta
  // function: sqrt(pi) Gamma(7/5) / Gamma(9/10).
  const double x_max = std::pow(1.25, 0.4);
  const double duration = 2 * x_max * std::sqrt(std::numbers::pi) * std::tgamma(1.4) / std::tgamma(0.9);
  CHECK(kHertzElasticMaxOverlap == Approx(x_max).epsilon(1e-15));
  CHECK(kHertzElasticDuration == Approx(duration).epsilon(1e-15));
  for (bool clipped : {false, true}) {
    const HertzCollision c = scaled_hertz_collision(0, clipped);
    CHECK(c.restitution == Approx(1).epsilon(1e-10));
    CHECK(c.contact_duration == Approx(duration).epsilon(1e-10));
    CHECK(c.max_overlap == Approx(x_max).epsilon(1e-10));
  }
}

TEST_CASE("a weakly damped Hertz collision loses C1 a to first order and a^2 after", "[hertz]") {
  // 1 - e = C1 a + C2 a^2 + ...: (1 - e)/a - C1 falls linearly with a.
  const double C1 = 3 * std::pow(1.25, 0.6) * 0.4 * std::tgamma(0.6) * std::tgamma(1.5) / std::tgamma(2.1);
  CHECK(kHertzFirstOrderLoss == Approx(C1).epsilon(1e-15));
  for (bool clipped : {false, true}) {
    const double d1 = (1 - scaled_hertz_collision(1e-3, clipped).restitution) / 1e-3 - C1;
    const double d2 = (1 - scaled_hertz_collision(2e-3, clipped).restitution) / 2e-3 - C1;
    INFO("clipped " << clipped << ": " << d1 << " " << d2);
    CHECK(std::abs(d1) < 0.01 * C1);
    CHECK(d2 / d1 == Approx(2).epsilon(0.02));  // the next order is linear in a
  }
}

TEST_CASE("Hertz restitution and contact time scale as v^{1/5} and v^{-1/5} at small speeds", "[hertz]") {
  // K and A of about a millimetre bead: e(0.1 m/s) near 0.95 on the plate (a = 0.03 there).
  const HertzLaw law = hertz_law(1e9, 1.2e-5, true, ContactGeometry::wall);
  double previous_loss = 0, previous_duration = 0;
  for (double v : {1e-4, 1e-3, 1e-2, 1e-1}) {
    const HertzCollision c = law.at(v);
    // The scaled law at a = A / tau(v), tau = kappa^{-2/5} v^{-1/5}, by hand.
    const double tau = std::pow(1e9, -0.4) * std::pow(v, -0.2);
    CHECK(c.restitution == Approx(scaled_hertz_collision(1.2e-5 / tau, true).restitution).epsilon(1e-12));
    CHECK(c.contact_duration / tau ==
          Approx(scaled_hertz_collision(1.2e-5 / tau, true).contact_duration).epsilon(1e-12));
    if (previous_loss > 0) {
      INFO("v = " << v);
      // A decade of v: 10^{1/5} = 1.585 for the loss (to the first order) and 10^{-1/5} for the duration.
      const double loss_ratio = (1 - c.restitution) / previous_loss;
      CHECK(loss_ratio == Approx(std::pow(10, 0.2)).epsilon(v < 0.05 ? 0.01 : 0.05));
      CHECK(c.contact_duration / previous_duration == Approx(std::pow(10, -0.2)).epsilon(0.01));
    }
    previous_loss = 1 - c.restitution, previous_duration = c.contact_duration;
  }
  CHECK(law.at(0.1).restitution == Approx(0.95).margin(0.03));
}

TEST_CASE("Hertz constants matched to a restitution and a contact time give them back", "[hertz]") {
  for (auto geometry : {ContactGeometry::pair, ContactGeometry::wall})
    for (bool clipped : {false, true}) {
      const HertzConstants k = hertz_matching(0.95, 1e-3, 0.3, clipped, geometry);
      const HertzCollision c = hertz_law(k.stiffness, k.damping, clipped, geometry).at(0.3);
      CHECK(c.restitution == Approx(0.95).epsilon(1e-9));
      CHECK(c.contact_duration == Approx(1e-3).epsilon(1e-9));
      // Slower impacts are more elastic and last longer (their scaling: the test above).
      const HertzCollision slow = hertz_law(k.stiffness, k.damping, clipped, geometry).at(0.003);
      CHECK(slow.restitution > c.restitution);
      CHECK(slow.contact_duration > c.contact_duration);
    }
  CHECK_THROWS_AS(hertz_matching(1.2, 1e-3, 0.3, true, ContactGeometry::pair), InputError);
}
