// The event calendar against a brute-force reference: after any sequence of updates, the earliest event is
// the minimum of (time, particle) over all particles, found by scanning them all.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "eventdriven/event_calendar.hpp"

using namespace shaker;

namespace {

// Index of the earliest (time, particle), or -1 when no time is finite.
int brute_force_top(const std::vector<double>& t) {
  int best = -1;
  for (int p = 0; p < static_cast<int>(t.size()); ++p)
    if (std::isfinite(t[p]) && (best < 0 || t[p] < t[best])) best = p;
  return best;
}

// Runs an event loop the way the backend does: pop the top, give it a later time; now and then move a
// random other particle (a partner's new prediction), sometimes to +inf, sometimes to exactly the time of
// another (ties), sometimes far ahead (a resting sphere's departure). Checks every pop against brute force.
void run_loop(int n, int events, std::uint32_t seed, double spread_change_at) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  EventCalendar calendar(n);
  std::vector<double> t(n, INFINITY);
  for (int p = 0; p < n; ++p) {
    t[p] = u(rng) < 0.05 ? INFINITY : u(rng);
    calendar.set(p, t[p]);
  }
  double now = 0, scale = 1.0 / n;
  for (int k = 0; k < events; ++k) {
    if (k == static_cast<int>(spread_change_at * events)) scale *= 1e-3;  // the event rate jumps
    const int expected = brute_force_top(t);
    if (expected < 0) break;
    REQUIRE(calendar.top_time() == t[expected]);
    REQUIRE(calendar.top() == expected);
    REQUIRE(t[expected] >= now);
    now = t[expected];
    const double r = u(rng);
    t[expected] = r < 0.02 ? now : (r < 0.04 ? now + 1e3 * scale * n : now + scale * n * u(rng));
    calendar.set(expected, t[expected]);
    if (u(rng) < 0.5) {
      const int other = static_cast<int>(u(rng) * n);
      const double s = u(rng);
      if (s < 0.05)
        t[other] = INFINITY;
      else if (s < 0.15)
        t[other] = t[static_cast<int>(u(rng) * n)];  // a tie (or infinity)
      else
        t[other] = now + scale * n * u(rng);
      if (t[other] < now) t[other] = now;
      calendar.set(other, t[other]);
    }
    if (k % 997 == 0) REQUIRE(calendar.consistent());
  }
  REQUIRE(calendar.consistent());
}

}  // namespace

TEST_CASE("calendar pops events in (time, particle) order like a brute-force scan", "[calendar]") {
  run_loop(3, 2000, 1, 2.0);      // below the size where buckets start: one heap
  run_loop(200, 40000, 2, 2.0);   // buckets
  run_loop(2000, 60000, 3, 0.5);  // buckets, then a rate 1000 times higher: the width adapts
}

TEST_CASE("calendar with every time equal, or none finite", "[calendar]") {
  EventCalendar calendar(500);
  REQUIRE(std::isinf(calendar.top_time()));
  for (int p = 499; p >= 0; --p) calendar.set(p, 1.5);
  for (int k = 0; k < 500; ++k) {
    REQUIRE(calendar.top() == k);  // ties in index order
    REQUIRE(calendar.top_time() == 1.5);
    calendar.set(k, INFINITY);
  }
  REQUIRE(std::isinf(calendar.top_time()));
  REQUIRE(calendar.consistent());
}

TEST_CASE("calendar after a gap of many revolutions", "[calendar]") {
  // Most events far beyond the ring: the calendar must jump, not walk, and keep the order.
  EventCalendar calendar(300);
  std::vector<double> t(300);
  for (int p = 0; p < 300; ++p) calendar.set(p, t[p] = 1e-3 * p);
  for (int k = 0; k < 200; ++k) {
    const int top = calendar.top();
    REQUIRE(top == brute_force_top(t));
    calendar.set(top, t[top] = (k % 2 ? 1e6 : 1.0) + t[top]);
  }
  REQUIRE(calendar.consistent());
}
