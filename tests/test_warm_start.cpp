// Every state either backend writes starts either backend of the same scene: warm soft states carry contact
// overlaps (accepted up to the soft watchdog's 0.5 R; the event-driven backend separates them by a minimal
// projection, counted), event-driven states none.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "eventdriven/overlap_projection.hpp"
#include "helpers.hpp"

using namespace shaker;

namespace {
int shaker_status(const std::string& args) {
  int status = std::system((std::string(SHAKER_BINARY) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
std::string temp(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("shaker_warm_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}
}  // namespace

TEST_CASE("warm states: soft and event-driven, each starts the other and itself, at Gamma = 2 and 0.7",
          "[warm][cli]") {
  for (const char* gamma : {"2", "0.7"})
    for (const char* from : {"soft", "ed"}) {
      const std::string scene = std::string(" --set N=400 --set Gamma=") + gamma;
      const std::string warm = temp(std::string(from) + "_" + gamma);
      REQUIRE(shaker_status(std::string("run default --backend ") + from + scene +
                            " --set equilibrate_cycles=30 --set average_cycles=30 --quiet --out " + warm) ==
              0);
      for (const char* to : {"soft", "ed"}) {
        INFO(from << " -> " << to << " at Gamma = " << gamma);
        const std::string next = temp(std::string(from) + "_" + to + "_" + gamma);
        CHECK(shaker_status(std::string("run default --backend ") + to + scene + " --initial " + warm +
                            "/final.xyz --set equilibrate_cycles=5 --set average_cycles=5 --quiet --out " +
                            next) == 0);
        std::ifstream in(next + "/summary.json");
        REQUIRE(in);
        auto j = nlohmann::json::parse(in);
        if (std::string(to) == "ed" && std::string(from) == "soft") {
          // A soft state's contacts overlap: the event-driven backend separated them, by less than 0.5 R.
          CHECK(j["counters"]["initial_pair_separations"].get<double>() +
                    j["counters"]["initial_plate_projections"].get<double>() >
                0);
          CHECK(j["diagnostics"]["initial_max_displacement_over_R"].get<double>() < 0.5);
        }
        if (std::string(to) == "ed" && std::string(from) == "ed") {
          CHECK(j["counters"]["initial_pair_separations"].get<double>() == 0);
          CHECK(j["diagnostics"]["initial_max_displacement_over_R"].get<double>() == 0);
        }
      }
    }
}

TEST_CASE("overlap projection: no overlap left, nothing below the plate, untouched when nothing overlaps",
          "[warm][ed]") {
  const double R = 0.595e-3, box = 40 * R, plate = 0;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  // 300 spheres at random, overlapping each other and the plate by up to 0.4 R.
  std::vector<double> x(300), y(300), z(300);
  for (size_t i = 0; i < x.size(); ++i) x[i] = box * u(rng), y[i] = box * u(rng), z[i] = R * (0.6 + u(rng));
  const std::vector<double> x0 = x, y0 = y, z0 = z;
  OverlapProjection p = project_overlaps(x, y, z, box, R, plate);
  REQUIRE(p.resolved);
  CHECK(p.pair_pushes > 0);
  CHECK(p.plate_lifts > 0);
  double closest = 1e300, lowest = 1e300, farthest = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    lowest = std::min(lowest, z[i] - R + 1e-10 * R);
    double dx = minimum_image(x[i] - x0[i], box), dy = minimum_image(y[i] - y0[i], box), dz = z[i] - z0[i];
    farthest = std::max(farthest, std::sqrt(dx * dx + dy * dy + dz * dz));
    for (size_t j = i + 1; j < x.size(); ++j) {
      double rx = minimum_image(x[j] - x[i], box), ry = minimum_image(y[j] - y[i], box), rz = z[j] - z[i];
      closest = std::min(closest, std::sqrt(rx * rx + ry * ry + rz * rz));
    }
  }
  CHECK(closest >= 2 * R * (1 - 1e-10));
  CHECK(lowest >= plate);
  CHECK(p.max_displacement == Approx(farthest).epsilon(1e-12));
  // A state without overlaps is left exactly as it was.
  const std::vector<double> xs = x, ys = y, zs = z;
  OverlapProjection again = project_overlaps(x, y, z, box, R, plate);
  CHECK(again.pair_pushes == 0);
  CHECK(again.plate_lifts == 0);
  CHECK(again.max_displacement == 0);
  CHECK((x == xs && y == ys && z == zs));
  // A budget too small to finish is reported, not hidden.
  std::vector<double> xb = x0, yb = y0, zb = z0;
  CHECK_FALSE(project_overlaps(xb, yb, zb, box, R, plate, 1).resolved);
}

TEST_CASE("overlap projection parts one pair along its centre line by half the overlap each",
          "[warm][ed]") {
  // Two spheres 1.5 R apart along (3, 2, 1)/|.|: each moves (2R - 1.5R)/2 away from the other along that
  // line, to a hair beyond contact; their midpoint stays.
  const double R = 1e-3, box = 20 * R, d = 1.5 * R, norm = std::sqrt(14.0);
  const double ux = 3 / norm, uy = 2 / norm, uz = 1 / norm;
  std::vector<double> x{5 * R, 5 * R + d * ux}, y{5 * R, 5 * R + d * uy}, z{3 * R, 3 * R + d * uz};
  const OverlapProjection p = project_overlaps(x, y, z, box, R, 0);
  REQUIRE(p.resolved);
  CHECK(p.pair_pushes == 1);
  const double half = 0.5 * (2 * R * (1 + 1e-10) - d);
  CHECK(x[0] == Approx(5 * R - half * ux).epsilon(1e-13));
  CHECK(y[0] == Approx(5 * R - half * uy).epsilon(1e-13));
  CHECK(z[0] == Approx(3 * R - half * uz).epsilon(1e-13));
  CHECK(x[1] == Approx(5 * R + (d + half) * ux).epsilon(1e-13));
  CHECK(y[1] == Approx(5 * R + (d + half) * uy).epsilon(1e-13));
  CHECK(z[1] == Approx(3 * R + (d + half) * uz).epsilon(1e-13));
  CHECK(p.max_displacement == Approx(half).epsilon(1e-12));
}
