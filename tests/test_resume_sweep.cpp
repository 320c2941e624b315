// A sweep stopped by a signal resumes, point by point, to the uninterrupted sweep's results.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "core/archive.hpp"
#include "core/build_info.hpp"
#include "core/xyz_io.hpp"
#include "helpers.hpp"
#include "process_harness.hpp"

namespace fs = std::filesystem;

using namespace shaker::test;

namespace {
// A sweep's table without its last column (the points' wall times).
std::string without_wall_column(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

}  // namespace

TEST_CASE("a sweep point interrupted by SIGINT resumes at its own Gamma", "[resume]") {
  // The point's checkpoint used to hold the scene as given (Gamma = 2 by default), not the point's: resume,
  // as the interrupted sweep suggests, ran on at Gamma = 2.
  const std::string dir = temp("sweep_point"), point = dir + "/seed_1/point_01_Gamma_0.800";
  const int average_cycles = shaker::test::kSanitized ? 150 : 400;
  pid_t pid = spawn({"sweep", "default", "--set", "N=200", "--set", "equilibrate_cycles=20", "--set",
                     "average_cycles=" + std::to_string(average_cycles), "--gammas", "1.0,0.8", "--seeds",
                     "1", "--jobs", "1", "--out", dir});
  // Until the second point has begun (or the sweep has ended, which fails below).
  int early = 0;
  bool ended = false;
  for (int k = 0; k < 120000 && !fs::exists(point) && !ended; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ended = waitpid(pid, &early, WNOHANG) == pid;
  }
  REQUIRE_FALSE(ended);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGINT);
  const int status = wait_for(pid);
  REQUIRE(status != 0);  // the sweep must still have been running: otherwise nothing below is checked
  CHECK(status == 128 + SIGINT);  // as run exits on a signal; it used to exit 3, as for a watchdog
  REQUIRE(fs::exists(point + "/checkpoint.bin"));
  // The sweep's table holds the finished point already, marked incomplete: the header and Gamma = 1.
  const std::string table = read_file(dir + "/seed_1/sweep.csv.partial");
  CHECK(std::count(table.begin(), table.end(), '\n') == 2);
  CHECK(table.find("\n1,") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/seed_1/sweep.csv"));
  REQUIRE(wait_for(spawn({"resume", point, "--quiet"})) == 0);
  std::istringstream rows(read_file(point + "/observables.csv"));
  std::string line;
  std::getline(rows, line);  // cycle,time_s,Gamma,...
  int checked = 0;
  while (std::getline(rows, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    CHECK(std::stod(line.substr(b + 1, c - b - 1)) == 0.8);
    ++checked;
  }
  CHECK(checked == 20 + average_cycles);
  CHECK(read_file(point + "/summary.json").find("\"Gamma\": 0.8,") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("an interrupted sweep resumes as a sweep, to the uninterrupted sweep's results", "[resume]") {
  // Resume used to continue only the interrupted point; the sweep's later points, its table and its fit
  // were lost. Now shaker resume on the sweep's --out continues it from the point it reached.
  struct Case {
    std::vector<std::string> args;
    std::string second_point;  // exists once the first point has finished
  };
  const std::string ramp = std::string(SHAKER_SOURCE_DIR) + "/scenes/ramp.ini";
  // Shorter under the sanitizers, where this case took 200-240 s at the release lengths, half of it the ramp.
  using shaker::test::kSanitized;
  const std::vector<Case> cases = {
      {{"sweep", "default", "--set", "N=200", "--set", "equilibrate_cycles=20", "--set",
        kSanitized ? "average_cycles=50" : "average_cycles=150", "--gammas", "1.0,0.8,0.7", "--seeds", "1",
        "--jobs", "1"},
       "point_01_Gamma_0.800"},
      {{"sweep", "default", "--backend", "ed", "--set", "N=200", "--set", "equilibrate_cycles=20", "--set",
        kSanitized ? "average_cycles=100" : "average_cycles=300", "--gammas", "1.0,0.8,0.7", "--seeds", "1",
        "--jobs", "1"},
       "point_01_Gamma_0.800"},
      {{"sweep", ramp, "--mode", "ramp", "--set", kSanitized ? "N=120" : "N=300", "--seeds", "1", "--jobs",
        "1"},
       "point_01_Gamma_0.942"},
      // The up-ramp from 0.6 (held to 99.75 cycles, 100-cycle windows from 0.25): window 1's middle is
      // 150.5 cycles up, at 0.6 + (1.2/10) 150.5/70.
      {{"sweep", ramp, "--mode", "up_ramp", "--ramp-low", "0.6", "--set", "N=120", "--seeds", "1", "--jobs",
        "1"},
       "point_01_Gamma_0.858"}};
  int interrupted = 0;
  for (const auto& c : cases) {
    INFO(c.args[2] + " " + c.args[3] + " " + c.args[4]);
    const std::string dir = temp("sweep_resume"), reference = dir + "_ref";
    const auto args = with_arg(c.args, "--out");
    REQUIRE(wait_for(spawn(with_arg(args, reference))) == 0);
    pid_t pid = spawn(with_arg(args, dir));
    int raw = 0;
    bool ended = false;
    for (int k = 0; k < 120000 && !fs::exists(dir + "/seed_1/" + c.second_point) && !ended; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ended = waitpid(pid, &raw, WNOHANG) == pid;
    }
    REQUIRE_FALSE(ended);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    kill(pid, SIGINT);
    REQUIRE(wait_for(pid) == 128 + SIGINT);  // interrupted, not finished before the signal
    ++interrupted;
    REQUIRE(fs::exists(dir + "/seed_1/sweep_checkpoint.bin"));
    CHECK_FALSE(fs::exists(dir + "/seed_1/fit.json"));
    REQUIRE(wait_for(spawn({"resume", dir})) == 0);
    CHECK(read_file(dir + "/sweeps.csv") == read_file(reference + "/sweeps.csv"));
    CHECK(without_wall_column(read_file(dir + "/seed_1/sweep.csv")) ==
          without_wall_column(read_file(reference + "/seed_1/sweep.csv")));
    int points = 0;
    for (const auto& e : fs::directory_iterator(reference + "/seed_1")) {
      if (!e.is_directory()) continue;
      const std::string name = e.path().filename().string(), here = dir + "/seed_1/" + name;
      INFO(name);
      ++points;
      CHECK(read_file(here + "/final.xyz") == read_file(e.path().string() + "/final.xyz"));
      CHECK(read_file(here + "/observables.csv") == read_file(e.path().string() + "/observables.csv"));
      CHECK(comparable_summary(here) == comparable_summary(e.path().string()));
    }
    CHECK(points >= 3);
    CHECK_FALSE(fs::exists(dir + "/seed_1/sweep_checkpoint.bin"));
    // A finished sweep has nothing to resume.
    CHECK(wait_for(spawn({"resume", dir})) == 2);
    fs::remove_all(dir), fs::remove_all(reference);
  }
  CHECK(interrupted == static_cast<int>(cases.size()));
}

TEST_CASE("an interrupted reproduce's main sweep resumes from its checkpoint, which names its backend",
          "[cli][sweep][resume]") {
  // Its quasi-static sweeps' checkpoints stored an empty backend: resume said "--backend : unknown backend".
  namespace fs = std::filesystem;
  const std::string dir = temp("reproduce_resume");
  pid_t pid = spawn({"reproduce", "--quick", "--jobs", "2", "--set", "N=400", "--out", dir});
  int raw = 0;
  bool ended = false;
  const std::string sweep = dir + "/soft/seed_1";
  for (int k = 0; k < 120000 && !fs::exists(sweep + "/point_02_Gamma_2.000") && !ended; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ended = waitpid(pid, &raw, WNOHANG) == pid;
  }
  REQUIRE_FALSE(ended);
  kill(pid, SIGTERM);
  wait_for(pid);
  REQUIRE(fs::exists(sweep + "/sweep_checkpoint.bin"));
  CHECK(wait_for(spawn({"resume", sweep, "--quiet"})) == 0);
  CHECK(fs::exists(sweep + "/fit.json"));
  fs::remove_all(dir);
}

TEST_CASE("reproduce run again after SIGTERM or SIGKILL continues itself to the uninterrupted report",
          "[cli][sweep][resume][two_cores]") {
  // Run again, it recomputed every sweep; after kill -9 the reproduction never got its RESULTS.md.
  namespace fs = std::filesystem;
  const std::vector<std::string> args = {"reproduce", "--quick", "--jobs", "2", "--set", "N=400", "--out"};
  const std::string reference = temp("reproduce_continue_ref");
  REQUIRE(wait_for(spawn(with_arg(args, reference))) == 0);
  // The report without what says how it was run (wall time, sweeps read back) and its directory's name.
  auto report = [](const std::string& dir) {
    std::string text = read_file(dir + "/docs/RESULTS.md");
    const auto at = text.find("Written by");
    text.erase(at, text.find(". Quasi-static", at) - at);
    return text.substr(0, text.rfind("Data: `"));
  };
  for (int signal : {SIGTERM, SIGKILL}) {
    INFO("signal " << signal);
    const std::string dir = temp("reproduce_continue");
    pid_t pid = spawn(with_arg(args, dir));
    int raw = 0;
    bool ended = false;
    for (int k = 0; k < 120000 && !fs::exists(dir + "/ed/seed_1/fit.json") && !ended; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ended = waitpid(pid, &raw, WNOHANG) == pid;
    }
    REQUIRE_FALSE(ended);
    kill(pid, signal);
    wait_for(pid);
    REQUIRE_FALSE(fs::exists(dir + "/docs/RESULTS.md"));
    const Result again = shell("reproduce --quick --jobs 2 --set N=400 --out '" + dir + "'");
    REQUIRE(again.status == 0);
    CHECK(again.output.find("read back") != std::string::npos);
    CHECK(read_file(dir + "/docs/RESULTS.md").find("sweeps read back from an earlier run") !=
          std::string::npos);
    CHECK(report(dir) == report(reference));
    fs::remove_all(dir);
  }
  fs::remove_all(reference);
}
