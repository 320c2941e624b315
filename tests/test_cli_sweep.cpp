// The sweep-running commands (sweep, phase-diagram, reproduce) as a user meets them: bad input,
// seeds, signals.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/build_info.hpp"
#include "helpers.hpp"
#include "process_harness.hpp"

using namespace shaker::test;

TEST_CASE("reproduce stopped by SIGINT starts no further sweep and says what finished", "[cli][sweep]") {
  const std::string dir = temp("reproduce_interrupted");
  // One sweep at a time: the signal lands in the first, the queued ones must not start.
  Result r = shell_line("timeout --preserve-status -s INT 2 " + std::string(SHAKER_BINARY) +
                        " reproduce --quick --jobs 1 --set N=400 --out " + dir);
  INFO(r.output);
  CHECK(r.status == 130);
  CHECK(r.output.find("sweeps finished, ") != std::string::npos);
  CHECK(r.output.find(" not started; the same command run again reads the finished sweeps back") !=
        std::string::npos);
  CHECK(r.output.find("no report written") != std::string::npos);
  CHECK(r.output.find("failed: ") == std::string::npos);                   // interrupted is not failed
  CHECK(r.output.find("placing the initial layer") == std::string::npos);  // no queued sweep was begun
  CHECK(r.output.find("FAILED: not started") == std::string::npos);        // nor listed one by one
  CHECK_FALSE(std::filesystem::exists(dir + "/docs/RESULTS.md"));
}

TEST_CASE("a sweep of two seeds stopped by SIGTERM says so once, with one way to continue", "[cli][sweep]") {
  const std::string dir = temp("sweep_interrupted");
  Result r = shell_line("timeout --preserve-status -s TERM 2 " + std::string(SHAKER_BINARY) +
                        " sweep default --seeds 1,2 --jobs 2 --set N=400 --gammas 2,1.6,1.2,1 --out " + dir);
  INFO(r.output);
  CHECK(r.status == 143);
  // Before: each seed "FAILED", a point-level resume line per seed, then "the sweeps above finished".
  CHECK(r.output.find("FAILED") == std::string::npos);
  CHECK(r.output.find("failed: ") == std::string::npos);
  CHECK(r.output.find("sweeps above finished") == std::string::npos);
  CHECK(r.output.find("0 of 2 sweeps finished, 2 interrupted, 0 not started; continue the interrupted ones "
                      "with: shaker resume " +
                      dir) != std::string::npos);
  const std::string table = read_file(dir + "/sweeps.csv");
  CHECK(table.find("soft seed 1,soft,1,interrupted,") != std::string::npos);
  // A resume stopped the same way says so the same way (it printed "FAILED: interrupted ..." for each).
  Result stopped =
      shell_line("timeout --preserve-status -s TERM 0.5 " + std::string(SHAKER_BINARY) + " resume " + dir);
  INFO(stopped.output);
  CHECK(stopped.status == 143);
  CHECK(stopped.output.find("FAILED") == std::string::npos);
  CHECK(stopped.output.find("shaker resume: interrupted: 0 of 2 sweeps finished") != std::string::npos);
  CHECK(stopped.output.find("continue with: shaker resume " + dir + "\n") != std::string::npos);
  // Under MPI a killed run leaves no sweeps.csv (rank 0 writes it at the end): resume writes it all the same.
  std::filesystem::remove(dir + "/sweeps.csv");
  Result resumed = shell_line(std::string(SHAKER_BINARY) + " resume " + dir);
  INFO(resumed.output);
  CHECK(resumed.status == 0);
  REQUIRE(std::filesystem::exists(dir + "/sweeps.csv"));
  CHECK(read_file(dir + "/sweeps.csv").find("interrupted") == std::string::npos);
  CHECK(read_file(dir + "/sweeps.csv").find("soft seed 2,soft,2,ok,") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("sweep and compare answer bad input with status 2", "[cli][sweep]") {
  CHECK(shell("sweep default --gammas 2,x").status == 2);
  CHECK(shell("sweep default --backend nope").status == 2);
  CHECK(shell("sweep default --mode zigzag").status == 2);
  // The up-ramp rises to the scene's Gamma (2 here): a low end at or above it is no ramp.
  Result high = shell("sweep default --mode up_ramp --ramp-low 2");
  CHECK(high.status == 2);
  CHECK(high.output.find("--ramp-low 2: the up_ramp rises to the scene's Gamma = 2") != std::string::npos);
  CHECK(shell("sweep default --mode up_ramp --ramp-low -1").status == 2);
  CHECK(shell("sweep default --initial /nonexistent.xyz").status == 2);
  CHECK(shell("compare default --set N=-1").status == 2);
}

TEST_CASE("phase-diagram --vary refuses what cannot be mapped, naming it, before any work", "[cli]") {
  const std::string out = temp("vary_bad");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--vary frobs=1,2", "frobs is not a scene key"},
      {"--vary Gamma=1,2", "its schedule is --gammas"},
      {"--vary A=1e-4,2e-4", "its schedule is --gammas"},
      {"--vary seed=1,2", "--seeds"},
      {"--vary layout=1,2", "takes a word"},
      {"--vary gamma_n=", "--vary gamma_n: empty list"},
      {"--vary gamma_n=100,abc", "'abc' is not a number"},
      {"--vary gamma_n=100,100", "100 is given twice"},
      {"--vary gamma_n", "expected KEY=LIST"},
      {"--vary gamma_n=100 --vary gamma_n=200", "vary two different keys"},
      {"--vary gamma_n=100 --vary gamma_s=0 --vary e=0.9", "at most two keys"},
      {"--vary gamma_n=100,200 --rho 0.3", "--vary replaces them"},
      {"--vary gamma_n=100,200 --set gamma_n=300", "varied or set, not both"},
      {"--vary gamma_n=100,-5", "--vary gamma_n: gamma_n = -5"},
      {"--vary N=100,-5", "--vary N: N = -5"}};
  for (const auto& [args, says] : cases) {
    INFO(args);
    Result r = shell("phase-diagram default " + args + " --seeds 1 --out " + out);
    CHECK(r.status == 2);
    CHECK(r.output.find(says) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("seeds the generator cannot tell apart, and repeated seeds or grid values, are refused", "[cli]") {
  // GSL's mt19937 keeps 32 bits: seed 4294967297 ran as seed 1, and 0 as 4357. A repeated seed is one run
  // counted twice (the error over seeds shrinks) and two jobs in one directory.
  for (const std::string& args :
       {std::string("run default --set seed=0 --quiet"),
        std::string("run default --set seed=4294967297 --quiet"),
        std::string("sweep default --seeds 1,4294967297 --gammas 2"),
        std::string("sweep default --seeds 1,1"), std::string("sweep default --seeds 0"),
        std::string("phase-diagram default --rho 0.3,0.3"),
        std::string("phase-diagram default --nu 70,70")}) {
    INFO(args);
    Result r = shell(args);
    CHECK(r.status == 2);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  }
}

TEST_CASE("a sweep whose layer cannot be laid out is refused as run refuses it, with nothing written",
          "[cli][sweep]") {
  // It exited 3 after creating its directory, reporting a failed seed; run exits 2 and writes nothing.
  const std::string dir = temp("unplaceable");
  const Result r = shell("sweep tiny --set rho=0.8 --set layout=random --gammas 1 --out '" + dir + "'");
  CHECK(r.status == 2);
  CHECK(r.output.find("jams at rho = 0.547") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("one command's directory is refused by the others: run, comparison, sweep", "[cli][sweep]") {
  // compare into a run directory, and run into a comparison, exited 0 and mixed the two.
  const std::string run = temp("kind_run"), cmp = temp("kind_compare"), swp = temp("kind_sweep");
  REQUIRE(shell("run tiny --quiet --out '" + run + "'").status == 0);
  REQUIRE(shell("compare tiny --quiet --out '" + cmp + "'").status == 0);
  REQUIRE(shell("sweep tiny --gammas 1 --out '" + swp + "'").status == 0);
  const std::string before = read_file(run + "/summary.json");
  for (const auto& [command, dir, holds] : {std::tuple{"compare tiny --quiet", run, "holds a run"},
                                            std::tuple{"sweep tiny --gammas 1", run, "holds a run"},
                                            std::tuple{"run tiny --quiet", cmp, "holds a comparison"},
                                            std::tuple{"sweep tiny --gammas 1", cmp, "holds a comparison"},
                                            std::tuple{"run tiny --quiet", swp, "holds a sweep"},
                                            std::tuple{"compare tiny --quiet", swp, "holds a sweep"}}) {
    INFO(command << " into " << dir);
    const Result r = shell(std::string(command) + " --out '" + dir + "'");
    CHECK(r.status == 2);
    CHECK(r.output.find(holds) != std::string::npos);
  }
  CHECK(read_file(run + "/summary.json") == before);
  CHECK_FALSE(std::filesystem::exists(run + "/soft"));
  CHECK_FALSE(std::filesystem::exists(cmp + "/summary.json"));
  for (const auto& d : {run, cmp, swp}) std::filesystem::remove_all(d);
  // A comparison whose event-driven half refuses the scene (a box below 8 R) writes nothing: it left a lock
  // and an empty soft/ that then blocked the directory.
  const std::string small = temp("kind_small_box");
  CHECK(shell("compare tiny --set N=4 --set rho=0.5 --quiet --out '" + small + "'").status == 2);
  CHECK_FALSE(std::filesystem::exists(small));
}

TEST_CASE("the plate watchdog at a low frequency names the plate speed and the way out", "[cli]") {
  // A sweep at 50 Hz died at its first point, Gamma = 6, advising only "raise Y or lower dt".
  const Result r = shell(
      "run default --set N=300 --set nu=50 --set Gamma=6 --set equilibrate_cycles=300 --set "
      "average_cycles=10 "
      "--quiet");
  CHECK(r.status == 3);
  CHECK(r.output.find("with the plate") != std::string::npos);
  CHECK(r.output.find("A omega = 0.187") != std::string::npos);
  CHECK(r.output.find("--gammas") != std::string::npos);
}

TEST_CASE("a sweep shows its progress off a terminal too: each point, or each seed as it ends",
          "[cli][sweep]") {
  // Off a terminal it printed nothing until the end (190 s for a short sweep).
  const std::string one = temp("progress_one"), two = temp("progress_two");
  const Result a = shell("sweep tiny --gammas 2,1 --out '" + one + "'");
  CHECK(a.output.find("Gamma = 2.000  T_H = ") != std::string::npos);
  CHECK(a.output.find("Gamma = 1.000  T_H = ") != std::string::npos);
  const Result b = shell("sweep tiny --gammas 2,1 --seeds 1,2 --jobs 1 --out '" + two + "'");
  CHECK(b.output.find("] soft seed 1: ") != std::string::npos);
  CHECK(b.output.find("] soft seed 2: ") != std::string::npos);
  std::filesystem::remove_all(one), std::filesystem::remove_all(two);
}

TEST_CASE(
    "reproduce's report states the parameters it ran with, every --set named, and a finished one is kept",
    "[cli][sweep]") {
  // It said "N = 2000, the paper's parameters" whatever --set said.
  const std::string dir = temp("report_parameters");
  const Result r = shell("reproduce --quick --jobs 2 --set N=64 --set average_cycles=20 --out '" + dir + "'");
  REQUIRE(r.status == 0);
  const std::string report = read_file(dir + "/docs/RESULTS.md");
  CHECK(report.find("N = 64, rho = 0.463, the paper's parameters except --set N=64, average_cycles=20") !=
        std::string::npos);
  CHECK(report.find("N = 2000") == std::string::npos);
  // A second reproduction into the finished directory is refused before any work, and the first stays.
  const Result again = shell("reproduce --quick --jobs 2 --set N=100 --out '" + dir + "'");
  CHECK(again.status == 2);
  CHECK(again.output.find("holds a complete reproduction already") != std::string::npos);
  CHECK(read_file(dir + "/docs/RESULTS.md") == report);
  std::filesystem::remove_all(dir);
}

TEST_CASE(
    "a sweep run again where one failed leaves none of the failed points, and an interrupted one is kept",
    "[cli][sweep]") {
  const std::string dir = temp("sweep_again");
  // At 50 Hz the default schedule's Gamma = 6 overloads the contact: the sweep fails at its first point.
  Result failed =
      shell_line(std::string(SHAKER_BINARY) + " sweep default --set nu=50 --set N=200 --out " + dir);
  INFO(failed.output);
  REQUIRE(std::filesystem::exists(dir + "/seed_1/point_00_Gamma_6.000"));
  CHECK_FALSE(std::filesystem::exists(dir + "/seed_1/sweep_checkpoint.bin"));  // nothing to resume into
  Result again =
      shell_line(std::string(SHAKER_BINARY) + " sweep default --set nu=50 --set N=200 --gammas 2,1.5 " +
                 "--set equilibrate_cycles=5 --set average_cycles=5 --out " + dir);
  INFO(again.output);
  CHECK(again.status == 0);
  CHECK_FALSE(std::filesystem::exists(dir + "/seed_1/point_00_Gamma_6.000"));
  CHECK(std::filesystem::exists(dir + "/seed_1/point_01_Gamma_1.500"));
  std::filesystem::remove_all(dir);
  // An interrupted sweep is not started over: sweep refuses its directory and names resume.
  Result stopped = shell_line("timeout --preserve-status -s TERM 1.5 " + std::string(SHAKER_BINARY) +
                              " sweep default --set N=400 --out " + dir);
  REQUIRE(stopped.status == 143);
  Result refused = shell_line(std::string(SHAKER_BINARY) + " sweep default --set N=400 --out " + dir);
  CHECK(refused.status == 2);
  CHECK(refused.output.find("holds an unfinished sweep") != std::string::npos);
  CHECK(refused.output.find("shaker resume " + dir) != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a soft run or sweep whose plate is surely too fast for the law is warned about first", "[cli]") {
  // At 50 Hz, Gamma = 6: A omega = 6 * 9.8 / (2 pi 50) = 0.1872 m/s; six times that over sqrt(Y) R =
  // 1.8815 m/s is 0.597 R, past the 0.45 R of the warning; below Gamma = 6 * 0.45 / 0.597 = 4.52 it is not
  // (runs at 65 Hz, 0.459 R, stopped on the 0.5 R watchdog; at 70 Hz, 0.426 R, they did not).
  const std::string quick = " --set N=64 --set equilibrate_cycles=0 --set average_cycles=1";
  Result run = shell("run default --set nu=50 --set Gamma=6" + quick);
  CHECK_THAT(run.output, Catch::Contains("warning: at Gamma = 6 and nu = 50 Hz the plate moves at up to A "
                                         "omega = 0.187 m/s") &&
                             Catch::Contains("overlap by about 0.597 R") && Catch::Contains("below 4.52)"));
  CHECK(shell("run default --set nu=70 --set Gamma=6" + quick).output.find("plate moves") ==
        std::string::npos);
  CHECK(shell("run default --backend ed --set nu=50 --set Gamma=6" + quick).output.find("plate moves") ==
        std::string::npos);
  // A sweep is warned about at its schedule's top, whatever the scene's Gamma.
  Result sweep = shell("sweep default --set nu=50 --gammas 6,1" + quick + " --out " + temp("fast_sweep"));
  CHECK_THAT(sweep.output, Catch::Contains("at Gamma = 6 and nu = 50 Hz"));
  CHECK(shell("sweep default --set nu=50 --gammas 4.5,1" + quick + " --out " + temp("slow_sweep"))
            .output.find("plate moves") == std::string::npos);
}
