// Long runs survive faults: SIGKILL at a random moment and resume gives bit-identical outputs; SIGINT and
// SIGTERM checkpoint and exit cleanly; damaged or foreign checkpoints are refused.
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
#include <nlohmann/json.hpp>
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
// SIGKILL at a random moment after the run's first checkpoint. Waiting for the checkpoint instead of a fixed
// delay keeps the test meaningful on a slow machine (ASan under a parallel ctest can take longer than any
// fixed delay to reach it, and then every attempt came too early).
void kill_at_random_after_first_checkpoint(pid_t pid, const std::string& dir, std::mt19937& rng, int max_ms) {
  for (int k = 0; k < 30000 && !fs::exists(dir + "/checkpoint.bin"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, max_ms)(rng)));
  kill(pid, SIGKILL);
  wait_for(pid);
}

std::vector<std::string> run_args(const std::string& backend, const std::string& dir) {
  return {"run",       "default",
          "--backend", backend,
          "--set",     "N=300",
          "--set",     "equilibrate_cycles=10",
          "--set",     "average_cycles=60",
          "--quiet",   "--out",
          dir,         "--checkpoint-every",
          "1"};
}
}  // namespace

TEST_CASE("SIGKILL at a random moment, then resume: bit-identical to the uninterrupted run",
          "[resume][two_cores]") {
  std::mt19937 rng(12345);
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    std::string reference = temp(std::string("ref_") + backend);
    REQUIRE(wait_for(spawn(run_args(backend, reference))) == 0);
    int resumed = 0;
    for (int attempt = 0; attempt < 12 && resumed < 2; ++attempt) {
      std::string dir = temp(std::string("kill_") + backend + std::to_string(attempt));
      kill_at_random_after_first_checkpoint(spawn(run_args(backend, dir)), dir, rng, 120);
      if (fs::exists(dir + "/summary.json") || !fs::exists(dir + "/checkpoint.bin"))
        continue;  // too late or too early
      // An interrupted directory is never taken for a complete one.
      CHECK_FALSE(fs::exists(dir + "/summary.json"));
      // The rows made so far are on disk, marked incomplete, and are the start of the finished table.
      const std::string live = read_file(dir + "/observables.csv.partial"),
                        whole = read_file(reference + "/observables.csv");
      CHECK(std::count(live.begin(), live.end(), '\n') >= 2);  // the header and at least one cycle
      CHECK(whole.compare(0, live.size(), live) == 0);
      // The first soft resume runs on two threads: the numbers must not notice.
      const std::string threads = std::string(backend) == "soft" && resumed == 0 ? "2" : "1";
      REQUIRE(wait_for(spawn({"resume", dir, "--quiet", "--threads", threads})) == 0);
      CHECK(read_file(dir + "/final.xyz") == read_file(reference + "/final.xyz"));
      CHECK(read_file(dir + "/observables.csv") == read_file(reference + "/observables.csv"));
      CHECK(read_file(dir + "/histograms.csv") == read_file(reference + "/histograms.csv"));
      CHECK(comparable_summary(dir) == comparable_summary(reference));
      CHECK_FALSE(fs::exists(dir + "/checkpoint.bin"));
      ++resumed;
    }
    CHECK(resumed >= 1);
  }
}

TEST_CASE("a multi-frame trajectory survives SIGKILL and resume, frame for frame", "[resume]") {
  auto args = [](const std::string& dir, bool trajectory) {
    std::vector<std::string> a = {
        "run",   "default",           "--set",   "N=200", "--set", "equilibrate_cycles=10",
        "--set", "average_cycles=50", "--quiet", "--out", dir,     "--checkpoint-every",
        "3",     "--snapshot-every",  "1"};
    if (trajectory) a.push_back("--trajectory");
    return a;
  };
  const std::string reference = temp("traj_ref"), separate = temp("traj_separate");
  REQUIRE(wait_for(spawn(args(reference, true))) == 0);
  REQUIRE(wait_for(spawn(args(separate, false))) == 0);
  // The frames are the separate snapshots, in order.
  std::string frames;
  for (int c = 1; c <= 60; ++c) {
    char name[32];
    std::snprintf(name, sizeof name, "/snapshot_%07d.xyz", c);
    frames += read_file(separate + name);
  }
  CHECK(read_file(reference + "/trajectory.xyz") == frames);
  std::mt19937 rng(99);
  int resumed = 0;
  for (int attempt = 0; attempt < 12 && resumed < 2; ++attempt) {
    const std::string dir = temp("traj_kill" + std::to_string(attempt));
    kill_at_random_after_first_checkpoint(spawn(args(dir, true)), dir, rng, 150);
    if (fs::exists(dir + "/summary.json") || !fs::exists(dir + "/checkpoint.bin")) continue;
    REQUIRE(wait_for(spawn({"resume", dir, "--quiet"})) == 0);
    CHECK(read_file(dir + "/trajectory.xyz") == read_file(reference + "/trajectory.xyz"));
    ++resumed;
  }
  CHECK(resumed >= 1);
}

TEST_CASE("resume --more-cycles extends a finished run as if the cycles had been asked for from the start",
          "[resume]") {
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    const std::string reference = temp(std::string("extend_ref_") + backend);
    const std::string dir = temp(std::string("extend_") + backend);
    REQUIRE(wait_for(spawn(run_args(backend, reference))) == 0);  // 60 averaged cycles
    auto shorter = run_args(backend, dir);
    for (auto& arg : shorter)
      if (arg == "average_cycles=60") arg = "average_cycles=40";
    REQUIRE(wait_for(spawn(shorter)) == 0);
    const double first_wall = nlohmann::json::parse(read_file(dir + "/summary.json"))["wall_seconds"];
    CHECK(read_file(dir + "/observables.csv") != read_file(reference + "/observables.csv"));
    CHECK(wait_for(spawn({"resume", dir, "--quiet"})) == 2);  // complete: nothing to resume
    CHECK(wait_for(spawn({"resume", dir, "--quiet", "--more-cycles", "0"})) == 2);
    CHECK(wait_for(spawn({"resume", dir, "--quiet", "--more-cycles", "2.5"})) == 2);
    // Two extensions in a row: 40 + 10 + 10.
    REQUIRE(wait_for(spawn({"resume", dir, "--quiet", "--more-cycles", "10"})) == 0);
    REQUIRE(wait_for(spawn({"resume", dir, "--quiet", "--more-cycles", "10"})) == 0);
    CHECK(read_file(dir + "/final.xyz") == read_file(reference + "/final.xyz"));
    CHECK(read_file(dir + "/observables.csv") == read_file(reference + "/observables.csv"));
    CHECK(read_file(dir + "/histograms.csv") == read_file(reference + "/histograms.csv"));
    CHECK(read_file(dir + "/phase_resolved.csv") == read_file(reference + "/phase_resolved.csv"));
    CHECK(comparable_summary(dir) == comparable_summary(reference));
    CHECK_FALSE(fs::exists(dir + "/checkpoint.bin"));
    // The wall time and the rates cover the whole run, as its step counts do (an extension's rate was its
    // own wall time over the whole run's steps: 5x too fast).
    CHECK(nlohmann::json::parse(read_file(dir + "/summary.json"))["wall_seconds"].get<double>() > first_wall);
  }
  // An unfinished run is finished first, not extended.
  const std::string unfinished = temp("extend_unfinished");
  pid_t pid = spawn(run_args("soft", unfinished));
  for (int k = 0; k < 5000 && !fs::exists(unfinished + "/checkpoint.bin"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  wait_for(pid);
  CHECK(wait_for(spawn({"resume", unfinished, "--quiet", "--more-cycles", "5"})) == 2);
}

TEST_CASE("resume --more-cycles says why it cannot: a sweep's point, a total past 1e9 cycles", "[resume]") {
  // It blamed "runs before this version" for a sweep point, and a --set average_cycles never given.
  const std::string sweep = temp("extend_sweep"), run = temp("extend_total");
  REQUIRE(shell("sweep tiny --gammas 1 --out '" + sweep + "'").status == 0);
  Result r = shell("resume '" + sweep + "/seed_1/point_00_Gamma_1.000' --more-cycles 10");
  CHECK(r.status == 2);
  CHECK(r.output.find("a sweep's points are not extendable") != std::string::npos);
  REQUIRE(shell("run tiny --quiet --out '" + run + "'").status == 0);
  r = shell("resume '" + run + "' --more-cycles 1e9");
  CHECK(r.status == 2);
  CHECK(r.output.find("--more-cycles 1e+09: the run has 3 averaged cycles") != std::string::npos);
  CHECK(r.output.find("--set") == std::string::npos);
  std::filesystem::remove_all(sweep), std::filesystem::remove_all(run);
}

TEST_CASE("SIGINT, SIGTERM and SIGHUP write a checkpoint and exit cleanly, and resume finishes the run",
          "[resume]") {
  const std::string reference = temp("signal_ref");  // one uninterrupted run for all three
  REQUIRE(wait_for(spawn(run_args("soft", reference))) == 0);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {  // SIGHUP used to kill the run without a checkpoint
    std::string dir = temp("signal" + std::to_string(sig));
    auto args = run_args("soft", dir);
    args.resize(args.size() - 2);  // no periodic checkpoints: the signal alone writes one
    pid_t pid = spawn(args);
    // Signal only once the run has begun (its directory exists): earlier, the process may not yet have
    // installed its handlers (slow start-up under the sanitizers) and would simply die.
    for (int k = 0; k < 2000 && !fs::exists(dir); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(pid, sig);
    int status = wait_for(pid);
    // A run that ended before the signal checks nothing: it must not pass as a checked one.
    INFO("signal " << sig << ": exit status " << status);
    REQUIRE(status != 0);
    CHECK(status == 128 + sig);
    REQUIRE(fs::exists(dir + "/checkpoint.bin"));
    CHECK_FALSE(fs::exists(dir + "/summary.json"));
    REQUIRE(wait_for(spawn({"resume", dir, "--quiet"})) == 0);
    CHECK(read_file(dir + "/final.xyz") == read_file(reference + "/final.xyz"));
  }
}

TEST_CASE("damaged, foreign or misplaced checkpoints are refused with status 2", "[resume]") {
  std::string dir = temp("damaged");
  auto args = run_args("soft", dir);
  pid_t pid = spawn(args);
  for (int k = 0; k < 4000 && !fs::exists(dir + "/checkpoint.bin"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  wait_for(pid);
  REQUIRE(fs::exists(dir + "/checkpoint.bin"));
  std::string good = read_file(dir + "/checkpoint.bin");
  // A new run into a directory holding an unfinished one is refused.
  CHECK(wait_for(spawn(run_args("soft", dir))) == 2);
  auto write = [&](const std::string& bytes) {
    std::ofstream(dir + "/checkpoint.bin", std::ios::binary) << bytes;
  };
  write(good.substr(0, good.size() / 2));  // truncated
  CHECK(wait_for(spawn({"resume", dir})) == 2);
  // Other versions, each resealed so that the checksum alone would not catch it.
  auto reseal = [](std::string payload) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : payload) h = (h ^ c) * 1099511628211ull;
    return payload + std::string(reinterpret_cast<const char*>(&h), 8);
  };
  const std::string payload = good.substr(0, good.size() - 8);
  {  // another file layout
    std::string other = payload;
    auto at = other.find("shaker checkpoint 9");
    REQUIRE(at != std::string::npos);
    other[at + 18] = '8';
    write(reseal(other));
    CHECK(wait_for(spawn({"resume", dir})) == 2);
  }
  {  // other dynamics: the physics version differs
    std::string other = payload;
    auto at = other.find("physics");
    REQUIRE(at != std::string::npos);
    int version = 0;
    std::memcpy(&version, other.data() + at + 7 + 16, sizeof version);
    CHECK(version == shaker::kPhysicsVersion);
    version += 1;
    std::memcpy(other.data() + at + 7 + 16, &version, sizeof version);
    write(reseal(other));
    CHECK(wait_for(spawn({"resume", dir})) == 2);
  }
  write("garbage that is not a checkpoint at all");
  CHECK(wait_for(spawn({"resume", dir})) == 2);
  std::mt19937 rng(7);
  for (int k = 0; k < 20; ++k) {  // random byte flips anywhere: the checksum refuses every one
    std::string flipped = good;
    flipped[std::uniform_int_distribution<size_t>(0, flipped.size() - 1)(rng)] ^= 0x5a;
    write(flipped);
    INFO("flip " << k);
    CHECK(wait_for(spawn({"resume", dir, "--quiet"})) == 2);
  }
  CHECK_FALSE(fs::exists(dir + "/summary.json"));
  // Another revision with the same format and physics is resumed: only what changes the result refuses.
  std::string other = payload;
  const std::string revision = shaker::git_revision();
  auto at = other.find(revision);
  REQUIRE(at != std::string::npos);
  other.replace(at, revision.size(), std::string(revision.size(), '0'));
  write(reseal(other));
  CHECK(wait_for(spawn({"resume", dir, "--quiet"})) == 0);
  CHECK(fs::exists(dir + "/summary.json"));
}

TEST_CASE("a run started from a state file too dense for the random layout resumes bit for bit", "[resume]") {
  // Resume used to place the scene's seeded random layer before loading the checkpoint; at rho = 0.6 that
  // layer cannot be placed, so the checkpoint of a run started from a lattice could never be resumed.
  const std::string state = temp("dense_state.xyz");
  REQUIRE(wait_for(spawn({"init", "default", "--set", "N=400", "--set", "rho=0.6", "--set", "layout=lattice",
                          "-o", state})) == 0);
  int interrupted = 0;
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    const std::string dir = temp(std::string("dense_") + backend), reference = dir + "_ref";
    const std::vector<std::string> args = {
        "run",       "default",
        "--backend", backend,
        "--set",     "N=400",
        "--set",     "rho=0.6",
        "--set",     "equilibrate_cycles=20",
        "--set",     shaker::test::kSanitized ? "average_cycles=100" : "average_cycles=300",
        "--initial", state,
        "--quiet",   "--out"};
    REQUIRE(wait_for(spawn(with_arg(args, reference))) == 0);
    pid_t pid = spawn(with_arg(args, dir));
    for (int k = 0; k < 20000 && !fs::exists(dir); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(pid, SIGINT);
    REQUIRE(wait_for(pid) == 128 + SIGINT);  // interrupted, not finished before the signal
    ++interrupted;
    REQUIRE(fs::exists(dir + "/checkpoint.bin"));
    REQUIRE(wait_for(spawn({"resume", dir, "--quiet"})) == 0);
    CHECK(read_file(dir + "/final.xyz") == read_file(reference + "/final.xyz"));
    CHECK(comparable_summary(dir) == comparable_summary(reference));
    fs::remove_all(dir), fs::remove_all(reference);
  }
  CHECK(interrupted == 2);
  fs::remove(state);
}

TEST_CASE("two processes never share an output directory", "[resume]") {
  // Two runs into one --out, started 0.5 s apart, both exited 0 and one result disappeared.
  const std::string dir = temp("locked");
  pid_t first = spawn({"run", "default", "--set", "N=400", "--set", "average_cycles=100000", "--out", dir});
  for (int k = 0; k < 20000 && !fs::exists(dir + "/.shaker.lock"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::string message = temp("locked_message");
  const std::string second =
      std::string(SHAKER_BINARY) + " run default --set N=400 --out " + dir + " > " + message + " 2>&1";
  const int status = std::system(second.c_str());
  CHECK(WEXITSTATUS(status) == 2);
  CHECK(read_file(message).find("in use by another shaker process (pid " + std::to_string(first) + ")") !=
        std::string::npos);
  kill(first, SIGKILL);
  wait_for(first);
  // The kernel drops the lock with its holder (no stale lock): a new run takes the directory over.
  CHECK(wait_for(spawn({"run", "default", "--set", "N=200", "--set", "equilibrate_cycles=2", "--set",
                        "average_cycles=2", "--quiet", "--out", dir})) == 0);
  fs::remove_all(dir), fs::remove(message);
}

TEST_CASE("compare refuses a directory that holds a comparison", "[resume]") {
  const std::string dir = temp("compared");
  const std::vector<std::string> args = {
      "compare", "default",          "--set",   "N=200", "--set", "equilibrate_cycles=2",
      "--set",   "average_cycles=2", "--quiet", "--out", dir};
  REQUIRE(wait_for(spawn(args)) == 0);
  const std::string before = read_file(dir + "/soft/summary.json");
  CHECK(wait_for(spawn(args)) == 2);
  CHECK(read_file(dir + "/soft/summary.json") == before);
  fs::remove_all(dir);
}

TEST_CASE("a full disk during snapshots and checkpoints leaves nothing half-written, and resume is exact",
          "[resume]") {
  // A 2 MiB tmpfs fills after a few snapshots. Needs root (mount); skipped elsewhere.
  const std::string mount_point = temp("full_disk"), dir = mount_point + "/run", reference = temp("full_ref");
  fs::create_directories(mount_point);
  if (geteuid() != 0 ||
      std::system(("mount -t tmpfs -o size=2m tmpfs '" + mount_point + "' 2>/dev/null").c_str()) != 0) {
    WARN("not root, or mount is not allowed here: the full-disk test is skipped");
    fs::remove_all(mount_point);
    return;
  }
  struct Unmount {
    std::string at;
    ~Unmount() { std::system(("umount '" + at + "'").c_str()), fs::remove_all(at); }
  } unmount{mount_point};
  const std::vector<std::string> args = {"run",
                                         "default",
                                         "--set",
                                         "N=500",
                                         "--set",
                                         "equilibrate_cycles=10",
                                         "--set",
                                         "average_cycles=30",
                                         "--checkpoint-every",
                                         "2",
                                         "--snapshot-every",
                                         "1",
                                         "--quiet",
                                         "--out"};
  REQUIRE(wait_for(spawn(with_arg(args, reference))) == 0);
  CHECK(wait_for(spawn(with_arg(args, dir))) != 0);  // the disk filled
  REQUIRE(fs::exists(dir + "/checkpoint.bin"));
  // Every file that looks complete is: each snapshot reads whole, the checkpoint's hash holds; no .partial is
  // left but the live table.
  int snapshots = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    INFO(name);
    if (name.rfind("snapshot_", 0) == 0) {
      CHECK_NOTHROW(shaker::read_xyz_file(e.path().string()));
      CHECK(read_file(e.path().string()) == read_file(reference + "/" + name));
      ++snapshots;
    }
    if (name.size() > 8 && name.substr(name.size() - 8) == ".partial")
      CHECK(name == "observables.csv.partial");
  }
  CHECK(snapshots > 0);
  CHECK_NOTHROW(shaker::read_sealed_file(dir + "/checkpoint.bin", "a checkpoint"));
  // Room again: resume ends where the uninterrupted run ended, every snapshot and the summary included.
  REQUIRE(std::system(("mount -o remount,size=64m '" + mount_point + "'").c_str()) == 0);
  REQUIRE(wait_for(spawn({"resume", dir, "--quiet"})) == 0);
  CHECK(read_file(dir + "/final.xyz") == read_file(reference + "/final.xyz"));
  CHECK(comparable_summary(dir) == comparable_summary(reference));
  for (const auto& e : fs::directory_iterator(reference))
    if (e.path().filename().string().rfind("snapshot_", 0) == 0)
      CHECK(read_file(dir + "/" + e.path().filename().string()) == read_file(e.path().string()));
  fs::remove_all(reference);
}

TEST_CASE("an impossible random layer is refused at once, and a slow one stops on a signal", "[resume]") {
  // Above the jamming density random sequential addition can never finish; it used to try for minutes.
  const std::string state = temp("jammed.xyz");
  pid_t pid = spawn({"init", "default", "--set", "N=200000", "--set", "rho=0.6", "-o", state});
  CHECK(wait_for(pid) == 2);
  CHECK_FALSE(fs::exists(state));
  // Just below it, N = 2e5 takes a minute to place (0.535: about 60 s): a signal stops it within the placing.
  pid = spawn({"init", "default", "--set", "N=200000", "--set", "rho=0.535", "-o", state});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGINT);
  int status = -1;
  for (int k = 0; k < 100 && status < 0; ++k) {
    int raw = 0;
    if (waitpid(pid, &raw, WNOHANG) == pid)
      status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (status < 0) kill(pid, SIGKILL), wait_for(pid);
  CHECK(status == 128 + SIGINT);  // within 10 s of the signal, not at the end of the placing
  CHECK_FALSE(fs::exists(state));
  CHECK_FALSE(fs::exists(state + ".partial"));
}
