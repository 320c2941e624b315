// A stop honoured where the run is, however long its cycles and slots: at the next slot inside a long cycle,
// and inside a long slot, each resumed bit for bit against the uninterrupted run.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "helpers.hpp"
#include "process_harness.hpp"

namespace fs = std::filesystem;

using namespace shaker::test;

TEST_CASE("a signal inside a long cycle stops the run at the next slot, and resume is exact", "[resume]") {
  // A signal used to wait for the end of the cycle: at N = 10^6 that is many seconds. N = 5e4 makes a cycle
  // last about a second in the release build; under the sanitizers N = 1.5e4 lasts several. The signal comes
  // early in the first one.
  const std::string dir = temp("slot_stop"), reference = dir + "_ref";
  const std::vector<std::string> args = {"run",     "default",
                                         "--set",   shaker::test::kSanitized ? "N=15000" : "N=50000",
                                         "--set",   "equilibrate_cycles=1",
                                         "--set",   "average_cycles=2",
                                         "--quiet", "--out"};
  REQUIRE(wait_for(spawn(with_arg(args, reference))) == 0);
  pid_t pid = spawn(with_arg(args, dir));
  for (int k = 0; k < 60000 && !fs::exists(dir + "/observables.csv.partial"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  kill(pid, SIGINT);
  REQUIRE(wait_for(pid) == 128 + SIGINT);
  REQUIRE(fs::exists(dir + "/checkpoint.bin"));
  // Stopped inside the first cycle: no cycle's row yet (the table holds its header only).
  const std::string rows = read_file(dir + "/observables.csv.partial");
  CHECK(std::count(rows.begin(), rows.end(), '\n') == 1);
  REQUIRE(wait_for(spawn({"resume", dir, "--quiet"})) == 0);
  CHECK(read_file(dir + "/final.xyz") == read_file(reference + "/final.xyz"));
  CHECK(read_file(dir + "/observables.csv") == read_file(reference + "/observables.csv"));
  CHECK(comparable_summary(dir) == comparable_summary(reference));
  fs::remove_all(dir), fs::remove_all(reference);
}

TEST_CASE("a signal inside one long slot stops the run within it, and resume is exact", "[resume]") {
  // One slot a cycle, averaged from the first: a stop honoured only at a slot's end would finish the cycle
  // and write its row. A slot
  // of more than 1e7 sphere-steps (5e4 spheres x 1020 steps here; 1.5e4 under the sanitizers) is advanced in
  // sixteenths that watch for the signal, so the run stops inside the first slot, before any row.
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    const std::string dir = temp(std::string("inslot_") + backend), reference = dir + "_ref";
    const std::vector<std::string> args = {"run",       "default",
                                           "--backend", backend,
                                           "--set",     shaker::test::kSanitized ? "N=15000" : "N=50000",
                                           "--set",     "samples_per_cycle=1",
                                           "--set",     "equilibrate_cycles=0",
                                           "--set",     "average_cycles=3",
                                           "--quiet",   "--out"};
    REQUIRE(wait_for(spawn(with_arg(args, reference))) == 0);
    pid_t pid = spawn(with_arg(args, dir));
    for (int k = 0; k < 60000 && !fs::exists(dir + "/observables.csv.partial"); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(pid, SIGINT);
    REQUIRE(wait_for(pid) == 128 + SIGINT);
    REQUIRE(fs::exists(dir + "/checkpoint.bin"));
    const std::string rows = read_file(dir + "/observables.csv.partial");
    CHECK(std::count(rows.begin(), rows.end(), '\n') == 1);  // the header only: no cycle finished
    REQUIRE(wait_for(spawn({"resume", dir, "--quiet"})) == 0);
    CHECK(read_file(dir + "/final.xyz") == read_file(reference + "/final.xyz"));
    CHECK(read_file(dir + "/observables.csv") == read_file(reference + "/observables.csv"));
    CHECK(read_file(dir + "/phase_resolved.csv") == read_file(reference + "/phase_resolved.csv"));
    CHECK(comparable_summary(dir) == comparable_summary(reference));
    fs::remove_all(dir), fs::remove_all(reference);
  }
}
