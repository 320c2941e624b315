// The run driver end to end, through a ballistic stub backend whose answers are known exactly.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/run.hpp"
#include "core/run_fields.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;

namespace {
// Free flight under gravity, no collisions: the smallest Backend.
class BallisticBackend final : public Backend {
 public:
  // Sphere `victim` is given `kick` at time `when` (to trigger the watchdogs on purpose).
  int victim = -1;
  double when = 1e300;
  std::function<void(State&)> kick;
  BallisticBackend(const Scene& s, State initial) : g_(s.g), start_(initial), now_(std::move(initial)) {}
  std::string name() const override { return "ballistic"; }
  std::vector<double> stops;  // every time advance_to was asked for
  void advance_to(double t) override {
    stops.push_back(t);
    double dt = t - start_.time;
    now_.x = start_.x + start_.vx * dt;
    now_.y = start_.y + start_.vy * dt;
    now_.z = start_.z + start_.vz * dt - 0.5 * g_ * dt * dt;
    now_.vz = start_.vz - g_ * dt;
    now_.time = t;
    if (t >= when && kick) kick(now_);
    ++calls_;
  }
  double time() const override { return now_.time; }
  const State& state() override { return now_; }
  Counters counters() const override {
    return {{"steps", std::uint64_t(calls_)}, {"particle_steps", std::uint64_t(calls_) * start_.size()}};
  }
  KineticIntegrals kinetic_integrals() const override {
    // Closed forms of the free flight since the start.
    const double s = now_.time - start_.time;
    KineticIntegrals k;
    for (int i = 0; i < start_.size(); ++i) {
      const double a2 = start_.vx[i] * start_.vx[i], b2 = start_.vy[i] * start_.vy[i], v = start_.vz[i];
      k.horizontal_square += (a2 + b2) * s, k.horizontal_fourth += (a2 * a2 + b2 * b2) * s;
      k.vertical_square += v * v * s - v * g_ * s * s + g_ * g_ * s * s * s / 3;
    }
    k.gas_vertical_square = k.vertical_square;
    return k;
  }
  std::string work_unit() const override { return "steps"; }
  void save(ArchiveWriter&) const override {}
  void load(ArchiveReader&) override {}

 private:
  double g_;
  State start_, now_;
  long calls_ = 0;
};
}  // namespace

TEST_CASE("run driver: time averages over the window for ballistic motion", "[run]") {
  Scene s = default_scene(
      {"N=100", "equilibrate_cycles=2", "average_cycles=4", "samples_per_cycle=5", "plate=false"});
  State st = initial_state(s);
  BallisticBackend b(s, st);
  RunOptions options;
  options.quiet = true;
  RunSummary r = run_scene(b, s, options);
  CHECK(r.samples == 20);
  // T_H is constant; T_V = 2 <(vz0 - g t)^2> averaged over the window t in [2, 6] / nu: by Simpson's rule,
  // exact for the quadratic, computed here apart from the backend's closed form.
  double th = (st.vx.square() + st.vy.square()).mean();
  const double from = 2 / s.nu, to = 6 / s.nu;
  auto tv_at = [&](double t) { return 2 * (st.vz - s.g * t).square().mean(); };
  const double tv = (tv_at(from) + 4 * tv_at(0.5 * (from + to)) + tv_at(to)) / 6;
  CHECK(r.T_H.value == Approx(th).epsilon(1e-12));
  CHECK(r.T_H.error == Approx(0).margin(1e-15));
  CHECK(r.T_V.value == Approx(tv).epsilon(1e-12));
  CHECK(b.time() == Approx(6 / s.nu));
}

TEST_CASE("run driver: a run continued on the same backend averages over its own window only", "[run]") {
  // A ramp's later windows and a continued simulation call run_scene again on a backend that has run: the
  // time averages must start where the new run starts, not at the backend's t = 0 (they once did, which
  // made every ramp window after the first (t / window) times too hot, with errors as large as the values).
  Scene s = default_scene(
      {"N=100", "equilibrate_cycles=2", "average_cycles=4", "samples_per_cycle=5", "plate=false"});
  State st = initial_state(s);
  BallisticBackend b(s, st);
  RunOptions options;
  options.quiet = true;
  const RunSummary first = run_scene(b, s, options);
  const Scene later = with_keys(s, {"equilibrate_cycles=0"});
  const RunSummary r = run_scene(b, later, options);
  const double from = 6 / s.nu, to = 10 / s.nu;
  auto tv_at = [&](double t) { return 2 * (st.vz - s.g * t).square().mean(); };
  const double tv = (tv_at(from) + 4 * tv_at(0.5 * (from + to)) + tv_at(to)) / 6;
  CHECK(r.T_V.value == Approx(tv).epsilon(1e-10));
  CHECK(r.T_H.value == Approx((st.vx.square() + st.vy.square()).mean()).epsilon(1e-12));
  CHECK(r.T_H.error == Approx(0).margin(1e-15));
  CHECK(b.time() == Approx(10 / s.nu));
  // Its rate is its own work over its own wall time: the earlier run's steps are carried apart.
  CHECK(r.counters.at("particle_steps_before_run") == first.counters.at("particle_steps"));
  const auto rates = measured_rates(r.counters, r.wall_seconds);
  REQUIRE(rates.size() == 1);
  CHECK(rates[0].second * r.wall_seconds ==
        Approx(r.counters.at("particle_steps") - first.counters.at("particle_steps")));
  CHECK(first.counters.count("particle_steps_before_run") == 0);
}

TEST_CASE("run driver: one state sample per slot at a phase spread uniformly over the slot", "[run]") {
  // Every slot [k/K, (k+1)/K) of a cycle is entered once for the state sample and left at its end:
  // the samples' positions within their slots are uniform on [0, 1) (mean 1/2, half in each half),
  // not a fixed phase.
  Scene s = default_scene(
      {"N=10", "equilibrate_cycles=2", "average_cycles=20", "samples_per_cycle=20", "plate=false"});
  BallisticBackend b(s, initial_state(s));
  RunOptions options;
  options.quiet = true;
  run_scene(b, s, options);
  const double slot = 1 / (s.nu * s.samples_per_cycle);
  double sum = 0, second_half = 0;
  int samples = 0;
  for (double t : b.stops) {
    const double u = t / slot - std::floor(t / slot + 1e-9);
    if (u < 1e-9) continue;  // a slot's end
    sum += u, second_half += u >= 0.5, ++samples;
  }
  REQUIRE(samples > 400);                            // 440 slots, a few samples may fall on a slot's start
  CHECK(sum / samples == Approx(0.5).margin(0.05));  // 0.014 is the standard error
  CHECK(second_half / samples == Approx(0.5).margin(0.08));
}

TEST_CASE("observables.csv: each cycle's T_H, T_V and kurtosis are time averages over that cycle", "[run]") {
  // Ballistic motion keeps every horizontal velocity: each cycle's T_H and kurtosis equal the window's; T_V
  // follows (vz0 - g t)^2, whose cycle average Simpson's rule gives exactly.
  auto dir = (std::filesystem::temp_directory_path() / "shaker_run_cycles").string();
  std::filesystem::remove_all(dir);
  Scene s = default_scene({"N=100", "equilibrate_cycles=1", "average_cycles=3", "plate=false"});
  State st = initial_state(s);
  BallisticBackend b(s, st);
  RunOptions options;
  options.quiet = true;
  options.out_dir = dir;
  RunSummary r = run_scene(b, s, options);
  std::ifstream csv(dir + "/observables.csv");
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  for (; std::getline(csv, line); ++rows) {
    double cycle, time, gamma, th, tv, kurtosis;
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &cycle, &time, &gamma, &th, &tv,
                        &kurtosis) == 6);
    CHECK(kurtosis == Approx(r.kurtosis.value).epsilon(1e-9));
    CHECK(th == Approx(r.T_H.value).epsilon(1e-9));
    const double a = cycle / s.nu, c = (cycle + 1) / s.nu;
    auto tv_at = [&](double t) { return 2 * (st.vz - s.g * t).square().mean(); };
    CHECK(tv == Approx((tv_at(a) + 4 * tv_at(0.5 * (a + c)) + tv_at(c)) / 6).epsilon(1e-9));
  }
  CHECK(rows == 4);
}

TEST_CASE("a run directory holds a complete summary.json, CSV and final state", "[run]") {
  auto dir = (std::filesystem::temp_directory_path() / "shaker_run_test").string();
  std::filesystem::remove_all(dir);
  Scene s = default_scene({"N=64", "equilibrate_cycles=1", "average_cycles=2"});
  SoftSphereBackend b(s, initial_state(s));
  RunOptions options;
  options.out_dir = dir;
  options.quiet = true;
  run_scene(b, s, options);
  std::ifstream in(dir + "/summary.json");
  nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key :
       {"backend", "Gamma", "T_H", "T_H_err", "T_V", "T_V_err", "kurtosis", "wall_seconds", "counters"})
    CHECK(j.contains(key));
  CHECK(j["backend"] == "soft");
  CHECK(j["Gamma"].get<double>() == Approx(2));
  // Counts are JSON integers, once, under "counters"; the measures and the law are numbers in blocks of their
  // own, whatever their names.
  CHECK(j["counters"]["steps"].get<double>() > 0);
  CHECK(j["counters"]["steps"].is_number_integer());
  CHECK(j["counters"]["neighbour_rebuilds"].is_number_integer());
  CHECK_FALSE(j.contains("steps"));
  CHECK(j["law"]["dt"].get<double>() == SoftSphereBackend::fitted_time_step(s));
  CHECK(j["diagnostics"]["deepest_overlap_over_R"].is_number_float());
  for (const auto& block : {"counters", "diagnostics", "law"}) {
    const nlohmann::json& named = j[block];
    for (const auto& item : named.items()) CHECK(j.count(item.key()) == 0);
  }
  CHECK(j["schema_version"] == 2);
  CHECK(j["build"].contains("version"));
  CHECK(j["resolved"]["e"].get<double>() == s.e);
  CHECK(std::filesystem::exists(dir + "/observables.csv"));
  CHECK(std::filesystem::exists(dir + "/final.xyz"));
  CHECK_FALSE(std::filesystem::exists(dir + "/summary.json.partial"));
  std::ifstream csv(dir + "/observables.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  CHECK(lines == 1 + 3);  // header + one row per cycle
}

TEST_CASE("observables.csv's P_0 a cycle averages, over the averaged cycles, to the run's P_0", "[run]") {
  // A settled layer at Gamma = 0.6, where P_0 is large and varies from cycle to cycle; the per-cycle values
  // come from the same integrals as the run's, so their mean is its value.
  auto dir = (std::filesystem::temp_directory_path() / "shaker_run_p0_cycles").string();
  std::filesystem::remove_all(dir);
  Scene s = default_scene({"N=200", "Gamma=0.6", "equilibrate_cycles=20", "average_cycles=10"});
  SoftSphereBackend b(s, initial_state(s));
  RunOptions options;
  options.out_dir = dir;
  options.quiet = true;
  const RunSummary r = run_scene(b, s, options);
  std::ifstream csv(dir + "/observables.csv");
  std::string line;
  std::getline(csv, line);
  REQUIRE(line.find(",kurtosis,P0_with_plate,") != std::string::npos);
  double sum = 0, lowest = 1, highest = 0;
  int averaged = 0;
  while (std::getline(csv, line)) {
    double v[7];
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                        &v[6]) == 7);
    if (line.find("average") == std::string::npos) continue;
    sum += v[6], ++averaged, lowest = std::min(lowest, v[6]), highest = std::max(highest, v[6]);
  }
  REQUIRE(averaged == 10);
  CHECK(r.with_plate.value > 0.1);
  CHECK(sum / averaged == Approx(r.with_plate.value).epsilon(1e-9));
  CHECK(highest > lowest);  // a value a cycle, not the run's repeated
  std::filesystem::remove_all(dir);
}

TEST_CASE("same scene and seed give bit-identical results", "[run][soft]") {
  Scene s = default_scene({"N=200", "equilibrate_cycles=1", "average_cycles=2"});
  auto once = [&] {
    SoftSphereBackend b(s, initial_state(s));
    b.advance_to(3 / s.nu);
    return b.state();
  };
  State a = once(), c = once();
  CHECK(a == c);
}

TEST_CASE("the run driver's watchdogs stop a run that goes wrong, naming sphere and time",
          "[run][watchdog]") {
  Scene s = default_scene({"N=50", "equilibrate_cycles=1", "average_cycles=2", "Gamma=0"});
  auto attempt = [&](std::function<void(State&)> kick) {
    State st = initial_state(s);
    st.vz.setZero();
    st.z = st.z * 0 + 0.1;  // high above the still plate: 2 cycles of free fall stay above it
    BallisticBackend b(s, st);
    b.when = 1.5 / s.nu;
    b.kick = std::move(kick);
    RunOptions options;
    options.quiet = true;
    run_scene(b, s, options);
  };
  CHECK_NOTHROW(attempt(nullptr));
  CHECK_THROWS_WITH(attempt([](State& q) { q.vx[7] = NAN; }),
                    Catch::Contains("sphere 7") && Catch::Contains("non-finite"));
  CHECK_THROWS_WITH(attempt([](State& q) { q.vz[3] = 50.0; }),
                    Catch::Contains("sphere 3") && Catch::Contains("m/s"));
  CHECK_THROWS_WITH(attempt([](State& q) { q.z[9] = -0.01; }),
                    Catch::Contains("sphere 9") && Catch::Contains("below the plate"));
  CHECK_THROWS_AS(attempt([](State& q) { q.z[9] = -0.01; }), IntegrityError);
}

TEST_CASE("the immobility test on the measured soft gas at Gamma = 2 stays below its stated false rate",
          "[run][clusters]") {
  // docs/MODEL.md: a ballistic gas sphere of the layer's T_H stays within 0.25 R over 20 cycles with
  // probability 5e-5 at Gamma = 2. 400 spheres over 3 windows are 1200 trials: the share allowed here, 1 in
  // 1000, is 20 times that rate (the run is seeded, so the check does not flicker).
  Scene s = default_scene({"N=400", "Gamma=2", "equilibrate_cycles=40", "average_cycles=61"});
  SoftSphereBackend b(s, initial_state(s));
  RunOptions options;
  options.quiet = true;
  const RunSummary r = run_scene(b, s, options);
  REQUIRE(r.cluster_windows == 3);
  CHECK(r.T_H.value > 1e-3);  // a gas: m^2/s^2, the paper's 54 cm^2/s^2 at N = 2000
  CHECK(r.immobile.value <= 1e-3);
  CHECK(r.in_clusters.value == 0);
}
