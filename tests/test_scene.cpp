#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "apps/cli_options.hpp"
#include "apps/shipped_scenes.hpp"
#include "core/error.hpp"
#include "core/scene.hpp"
#include "core/scene_keys.hpp"
#include "core/scene_warnings.hpp"
#include "core/spring_dashpot.hpp"

using namespace shaker;

namespace {
std::string write_scene(const std::string& name, const std::string& text) {
  // One directory per process: ctest runs test cases in parallel.
  auto dir = std::filesystem::temp_directory_path() / ("shaker_test_scenes_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_scene(write_scene("bad.ini", text), overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("default scene carries the paper's parameters in SI units", "[scene]") {
  Scene s = default_scene();
  CHECK(s.R == 0.595e-3);
  CHECK(s.m == 1.0);
  CHECK(s.g == 9.8);
  CHECK(s.Y == 1e7);
  CHECK(s.gamma_n == 200);
  CHECK(s.gamma_s == 100);
  CHECK(s.nu == 70);
  CHECK(s.N == 2000);
  CHECK(s.rho == 0.463);
  // L from the filling fraction N pi R^2 / L^2
  CHECK(s.N * std::numbers::pi * s.R * s.R / (s.box_side() * s.box_side()) == Approx(0.463).epsilon(1e-14));
}

TEST_CASE("shipped paper scene parses to the default", "[scene]") {
  Scene s = load_scene(std::string(SHAKER_SOURCE_DIR) + "/scenes/paper.ini");
  Scene d = default_scene();
  // Every resolved field: the golden files hold the default scene's outputs only, on this equality.
  CHECK(s.R == d.R);
  CHECK(s.m == d.m);
  CHECK(s.g == d.g);
  CHECK(s.Y == d.Y);
  CHECK(s.gamma_n == d.gamma_n);
  CHECK(s.gamma_s == d.gamma_s);
  CHECK(s.restitution_target == d.restitution_target);
  CHECK(s.clip_normal_force == d.clip_normal_force);
  CHECK(s.tangential_velocity == d.tangential_velocity);
  CHECK(s.lever_arm == d.lever_arm);
  CHECK(s.mu == d.mu);
  CHECK(s.plate == d.plate);
  CHECK(s.nu == d.nu);
  CHECK(s.Gamma == d.Gamma);
  CHECK(s.protocol == d.protocol);
  CHECK(s.tau == d.tau);
  CHECK(s.ramp_hold_cycles == d.ramp_hold_cycles);
  CHECK(s.schedule.empty() == d.schedule.empty());
  CHECK(s.N == d.N);
  CHECK(s.rho == d.rho);
  CHECK(s.layout == d.layout);
  CHECK(s.initial_speed == d.initial_speed);
  CHECK(s.seed == d.seed);
  CHECK(s.dt == d.dt);
  CHECK(s.dt_fraction == d.dt_fraction);
  CHECK(s.skin == d.skin);
  CHECK(s.precision == d.precision);
  CHECK(s.equilibrate_cycles == d.equilibrate_cycles);
  CHECK(s.average_cycles == d.average_cycles);
  CHECK(s.samples_per_cycle == d.samples_per_cycle);
  CHECK(s.e == d.e);
  CHECK(s.e_wall == d.e_wall);
  CHECK(s.beta == d.beta);
  CHECK(s.beta_wall == d.beta_wall);
  CHECK(s.match == d.match);
  CHECK(s.tc_model == d.tc_model);
  CHECK(s.tc_model_contact == d.tc_model_contact);
  CHECK(s.rest_speed == d.rest_speed);
  CHECK(s.leaning_nz == d.leaning_nz);
  CHECK(s.parting_fraction == d.parting_fraction);
}

TEST_CASE("a shipped scene by its name is its file, byte for byte and key for key", "[scene]") {
  // The compiled-in copies are generated at configure time: a scene edited since would differ here.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(SHAKER_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".ini") continue;
    ++files;
    const std::string name = entry.path().stem().string();
    INFO(name);
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    const shaker::ShippedScene* found = nullptr;
    for (const auto& shipped : shaker::shipped_scenes())
      if (name == shipped.name) found = &shipped;
    REQUIRE(found);
    CHECK(found->text == text);
    CHECK(shaker::scene_from_argument(name, {"N=77"}).raw == shaker::load_scene(entry.path(), {"N=77"}).raw);
  }
  CHECK(files == static_cast<int>(shaker::shipped_scenes().size()));
  CHECK(files > 0);  // the directory was read
}

TEST_CASE("mu: none (the default) is no Coulomb cap, a number is the cap", "[scene]") {
  CHECK(std::isinf(default_scene().mu));
  CHECK(std::isinf(default_scene({"mu=none"}).mu));
  CHECK(default_scene({"mu=0.5"}).mu == 0.5);
  CHECK(default_scene({"mu=0"}).mu == 0.0);
}

TEST_CASE("Gamma and A describe the same drive", "[scene]") {
  Scene a = load_scene(write_scene("a.ini", "A = 1e-4\n"));
  double omega = 2 * std::numbers::pi * 70;
  CHECK(a.Gamma == Approx(1e-4 * omega * omega / 9.8).epsilon(1e-14));
  CHECK(a.amplitude() == Approx(1e-4).epsilon(1e-14));
  CHECK(error_of("A = 1e-4\nGamma = 2\n").find("either Gamma or A") != std::string::npos);
}

TEST_CASE("set overrides a file value and names itself in errors", "[scene]") {
  Scene s = load_scene(write_scene("o.ini", "N = 100\nrho = 0.3\n"), {"N=50", "Gamma = 1.5"});
  CHECK(s.N == 50);
  CHECK(s.Gamma == 1.5);
  CHECK(error_of("N = 100\n", {"N=-3"}).find("--set N") != std::string::npos);
  CHECK(error_of("N = 100\n", {"bogus=1"}).find("unknown key 'bogus'") != std::string::npos);
  CHECK(error_of("N = 100\n", {"N"}).find("KEY=VALUE") != std::string::npos);
  // Gamma with A is refused as in a file: the pair below had silently given Gamma = 1.974.
  CHECK(error_of("N = 100\n", {"Gamma=1.5", "A=1e-4"}).find("either Gamma or A") != std::string::npos);
  CHECK(load_scene(write_scene("g.ini", "Gamma = 2\n"), {"A=1e-4"}).amplitude() ==
        Approx(1e-4).epsilon(1e-14));
}

TEST_CASE("every validation error names file, line, key, value and range", "[scene]") {
  std::string e = error_of("# comment\nR = 1e-3\nwhat = 3\n");
  CHECK(e.find("bad.ini:3") != std::string::npos);
  CHECK(e.find("unknown key 'what'") != std::string::npos);

  e = error_of("N = 12x\n");
  CHECK(e.find("bad.ini:1: N = 12x") != std::string::npos);
  e = error_of("g = abc\n");
  CHECK(e.find("g = abc: not a number") != std::string::npos);
  CHECK(error_of("Y = nan\n").find("finite") != std::string::npos);
  CHECK(error_of("Y = inf\n").find("finite") != std::string::npos);
  CHECK(error_of("nu = 0\n").find("allowed range [0.01, 1e6]") != std::string::npos);
  for (const char* key : {"R", "m", "g", "Y"}) {
    INFO(key);
    CHECK(error_of(std::string(key) + " = 0\n").find("must be > 0") != std::string::npos);
    CHECK(error_of(std::string(key) + " = -1\n").find("must be > 0") != std::string::npos);
  }
  CHECK(error_of("N = 0\n").find("allowed range [1,") != std::string::npos);
  CHECK(error_of("gamma_n = -1\n").find(">= 0") != std::string::npos);
  CHECK(error_of("gamma_s = -0.5\n").find(">= 0") != std::string::npos);
  CHECK(error_of("rho = 0.95\n").find("[1e-4, 0.9069)") != std::string::npos);
  CHECK(error_of("rho = 0\n").find("[1e-4, 0.9069)") != std::string::npos);
  // A subnormal rho made a box of 10^160 m whose placement advice blamed the layout; a subnormal nu, a dt
  // range "[inf, ...]". Both are refused by their own range now.
  CHECK(error_of("rho = 1e-320\n").find("rho = 1e-320: allowed range [1e-4, 0.9069)") != std::string::npos);
  CHECK(error_of("nu = 1e-320\n").find("nu = 1e-320: allowed range [0.01, 1e6]") != std::string::npos);
  e = error_of("N = 1\nrho = 0.8\n");
  CHECK(e.find("smaller than one sphere") != std::string::npos);
  CHECK(error_of("N = 3\nN = 4\n").find("set twice") != std::string::npos);
  CHECK(error_of("[section]\n").find("sections") != std::string::npos);
  CHECK(error_of("just words\n").find("expected KEY = VALUE") != std::string::npos);
  CHECK(error_of("protocol = wobble\n").find("allowed values: constant | ramp | up_ramp | schedule") !=
        std::string::npos);
  CHECK(error_of("ramp_from_Gamma = 0.3\n").find("read only with protocol = up_ramp") != std::string::npos);
  CHECK(error_of("protocol = up_ramp\nGamma = 1\nramp_from_Gamma = 1\n").find("allowed range [0, Gamma)") !=
        std::string::npos);
  CHECK(error_of("protocol = schedule\n").find("needs a schedule") != std::string::npos);
  CHECK(error_of("protocol = schedule\nschedule = 2:10, 1\n").find("Gamma:cycles") != std::string::npos);
  CHECK(error_of("dt = 1e-3\n").find("stability limit") != std::string::npos);
  // The limit 2 / sqrt(14 Y) is 1.6903e-4 s for Y = 1e7: just below is accepted, just above refused.
  CHECK(error_of("dt = 1.68e-4\nsamples_per_cycle = 1\n").empty());
  CHECK(error_of("dt = 1.70e-4\nsamples_per_cycle = 1\n").find("stability limit") != std::string::npos);
  CHECK(error_of("gamma_n = 5000\n").find("overdamped") != std::string::npos);
  CHECK(error_of("restitution_target = 1.5\n").find("(0, 1]") != std::string::npos);
  CHECK(error_of("mu = -0.1\n").find("mu = -0.1: allowed values: none, or a number in [0, 1e6]") !=
        std::string::npos);
  CHECK(error_of("mu = always\n").find("not a number; allowed values: none") != std::string::npos);
  CHECK(error_of("mu = inf\n").find("finite") != std::string::npos);
  std::string binary("R = 1\0\0", 7);
  CHECK(error_of(binary).find("binary") != std::string::npos);
}

TEST_CASE("restitution_target chooses gamma_n for the requested pair restitution", "[scene][law]") {
  Scene s = load_scene(write_scene("t.ini", "restitution_target = 0.95\n"));
  CHECK(restitution(s, ContactGeometry::pair) == Approx(0.95).epsilon(1e-10));
  CHECK(s.gamma_n < 200);
}

TEST_CASE("a schedule sets the starting Gamma", "[scene]") {
  Scene s = load_scene(write_scene("s.ini", "protocol = schedule\nschedule = 3:10, 1.5:20\n"));
  REQUIRE(s.schedule.size() == 2);
  CHECK(s.Gamma == 3);
  CHECK(s.schedule[1].gamma == 1.5);
  CHECK(s.schedule[1].cycles == 20);
}

TEST_CASE("every shipped scene file parses", "[scene]") {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(SHAKER_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".ini") continue;
    INFO(entry.path().string());
    CHECK_NOTHROW(load_scene(entry.path().string()));
    ++count;
  }
  CHECK(count >= 5);
}

TEST_CASE("scenes that are surely mistakes are warned about with their numbers", "[scene]") {
  CHECK(scene_warnings(default_scene()).empty());
  CHECK(scene_warnings(default_scene({"protocol=ramp", "tau=1000"})).empty());  // the paper's ramp
  const auto metres = scene_warnings(default_scene({"R=0.595"}));
  REQUIRE(metres.size() == 1);
  CHECK_THAT(metres[0], Catch::Contains("R = 0.595 m: spheres 1.19 m across") &&
                            Catch::Contains("R is in metres (the paper's: R = 0.595e-3)"));
  // tau = 1 s reaches Gamma = 0 before the 100 equilibration cycles end (1.43 s at 70 Hz).
  const auto ramp = scene_warnings(default_scene({"protocol=ramp", "tau=1"}));
  REQUIRE(ramp.size() == 1);
  CHECK_THAT(ramp[0], Catch::Contains("reaches Gamma = 0 at t = 1 s") &&
                          Catch::Contains("before the averaging starts at t = 1.42857 s"));
  // A hold long enough keeps the ramp going past the start of the averaging.
  CHECK(scene_warnings(default_scene({"protocol=ramp", "tau=1", "ramp_hold_cycles=100"})).empty());
  // The box's side L = sqrt(N pi R^2 / rho): 40 spheres at rho = 0.5 give L/2R = sqrt(40 pi / 0.5) / 2
  // = 7.92665.
  const auto small = scene_warnings(default_scene({"N=40", "rho=0.5"}));
  REQUIRE(small.size() == 1);
  CHECK_THAT(small[0], Catch::Contains("7.92665") && Catch::Contains("diameters across (N = 40, rho = 0.5)"));
  CHECK(scene_warnings(default_scene({"N=64", "rho=0.463"})).empty());  // 10.4 diameters: the tiny scene
  CHECK(scene_warnings(default_scene({"N=1", "rho=0.001"})).empty());   // one ball has no neighbours
}

TEST_CASE("readable numbers: the shortest form that parses back, the exponent as people write it",
          "[scene]") {
  CHECK(readable_value(1e6) == "1e6");
  CHECK(readable_value(1e-6) == "1e-6");
  CHECK(readable_value(2.5e-10) == "2.5e-10");
  CHECK(readable_value(-3e16) == "-3e16");
  CHECK(readable_value(0.000595) == "0.000595");
  CHECK(readable_value(10000) == "10000");
  CHECK(std::stod(readable_value(0.1 + 0.2)) == 0.1 + 0.2);
}

TEST_CASE("every key's refusal above its range quotes the range shaker keys shows", "[scene]") {
  std::set<std::string> checked;
  for (const SceneKey& key : scene_key_table()) {
    // The numeric ranges "[lo, hi]" and "(lo, hi]"; the others (choices, open ends, whole numbers) have their
    // own cases above.
    const std::string& allowed = key.allowed;
    const auto comma = allowed.find(", ");
    if (allowed.empty() || (allowed[0] != '[' && allowed[0] != '(') || allowed.back() != ']' ||
        comma == std::string::npos)
      continue;
    const double hi = std::stod(allowed.substr(comma + 2, allowed.size() - comma - 3));
    INFO(key.name << " allowed " << allowed);
    const std::string above = readable_value(hi == 0 ? 1 : (hi > 0 ? 10 * hi : 0.5 * hi));
    const std::string message = error_of("", {key.name + "=" + above});
    CHECK(message.find(key.name + " = " + above) != std::string::npos);
    CHECK(message.find("allowed range " + allowed) != std::string::npos);
    checked.insert(key.name);
  }
  // Every key with a numeric range was reached (a table entry that lost its range would drop out here).
  for (const char* name : {"R",
                           "m",
                           "g",
                           "Y",
                           "gamma_n",
                           "gamma_s",
                           "stiffness_scale",
                           "restitution_target",
                           "nu",
                           "Gamma",
                           "tau",
                           "ramp_hold_cycles",
                           "initial_speed",
                           "dt_fraction",
                           "skin",
                           "immobile_displacement",
                           "with_plate_gap",
                           "with_plate_speed",
                           "e",
                           "e_wall",
                           "beta",
                           "beta_wall",
                           "leaning_nz",
                           "parting_fraction"})
    CHECK(checked.count(name) == 1);
}
