// Readers fed 10^4 mutated inputs each (a seeded mutator): scene files, state files, checkpoints, --set
// overrides and the list flags. Every outcome is either a valid object or an InputError with a one-line
// message; never another exception, a crash or a hang. Through the CLI, every input runs or exits 2 and a
// refusal writes nothing.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "core/archive.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"
#include "core/xyz_io.hpp"

using namespace shaker;

namespace {
std::string mutate(std::string text, std::mt19937& rng) {
  static const std::vector<std::string> tokens = {
      "nan",   "-inf",       "inf",       "1e400", "-1",  "0",  "1e-400", "0x1p3",
      "",      "=",          "==",        "#",     "[x]", "\n", "\r\n",   "999999999999999999999",
      "N = 3", "rho = 0.95", "Gamma = 1", "A = 1", "\t",  " "};
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n)(rng); };
  int edits = 1 + static_cast<int>(pick(3));
  for (int e = 0; e < edits; ++e) {
    size_t at = text.empty() ? 0 : pick(text.size() - 1);
    switch (pick(6)) {
      case 0:
        if (!text.empty()) text.erase(at, 1 + pick(8));
        break;
      case 1:
        text.insert(at, 1, static_cast<char>(pick(255)));
        break;
      case 2:
        text.insert(at, tokens[pick(tokens.size() - 1)]);
        break;
      case 3:
        text = text.substr(0, at);
        break;   // truncated
      case 4: {  // duplicate a line
        size_t b = text.rfind('\n', at), end = text.find('\n', at);
        b = b == std::string::npos ? 0 : b + 1;
        text.insert(b, text.substr(b, end == std::string::npos ? std::string::npos : end - b + 1));
        break;
      }
      case 5:
        for (size_t k = 0; k < 1 + pick(30); ++k) text.insert(at, 1, static_cast<char>(pick(255)));
        break;
      default:
        if (!text.empty()) text[at] = static_cast<char>(pick(255));
        break;
    }
  }
  return text;
}
}  // namespace

constexpr int kInputs = 10000;

TEST_CASE("scene reader: 10^4 mutated scene files give a valid scene or a one-line InputError", "[fuzz]") {
  std::ifstream in(std::string(SHAKER_SOURCE_DIR) + "/scenes/paper.ini");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string base = buffer.str();
  auto path = (std::filesystem::temp_directory_path() / ("shaker_fuzz_" + std::to_string(getpid()) + ".ini"))
                  .string();
  std::mt19937 rng(2026);
  int accepted = 0, refused = 0;
  for (int k = 0; k < kInputs; ++k) {
    std::string text = mutate(base, rng);
    std::ofstream(path, std::ios::binary) << text;
    try {
      Scene s = load_scene(path);
      ++accepted;
      CHECK(s.R > 0);
      CHECK(s.N >= 1);
      CHECK((s.rho >= 1e-4 && s.rho < 0.9069));
      CHECK(s.box_side() >= 2 * s.R);
    } catch (const InputError& e) {
      ++refused;
      std::string what = e.what();
      INFO(what);
      CHECK(what.find('\n') == std::string::npos);
      CHECK(what.find(path) == 0);
    }
  }
  CHECK(accepted > 300);
  CHECK(refused > 3000);
}

namespace {
// One whitespace-separated field of one line replaced by a value at or just past a limit of the format: the
// count and the ids at N - 1, N and N + 1, signs, non-numbers. Byte-level mutations almost never write such a
// value, and an off-by-one in a range check reads past the end of a table only with one.
std::string mutate_field(const std::string& text, std::mt19937& rng, int n) {
  const std::vector<std::string> limits = {std::to_string(n - 1),
                                           std::to_string(n),
                                           std::to_string(n + 1),
                                           "0",
                                           "-1",
                                           "-0",
                                           "1e308",
                                           "nan",
                                           "inf",
                                           "2147483648",
                                           "x"};
  std::vector<size_t> starts = {0};
  for (size_t at = text.find('\n'); at != std::string::npos && at + 1 < text.size();
       at = text.find('\n', at + 1))
    starts.push_back(at + 1);
  auto pick = [&](size_t count) { return std::uniform_int_distribution<size_t>(0, count - 1)(rng); };
  const size_t line = pick(starts.size());
  const size_t begin = starts[line], end = std::min(text.find('\n', begin), text.size());
  std::vector<std::pair<size_t, size_t>> fields;
  for (size_t at = begin; at < end;) {
    while (at < end && text[at] == ' ') ++at;
    size_t stop = at;
    while (stop < end && text[stop] != ' ') ++stop;
    if (stop > at) fields.emplace_back(at, stop - at);
    at = stop;
  }
  if (fields.empty()) return text;
  const auto [at, length] = fields[line >= 2 && fields.size() > 1 && pick(2) ? 1 : pick(fields.size())];
  std::string out = text;
  out.replace(at, length, limits[pick(limits.size())]);
  return out;
}
}  // namespace

TEST_CASE("state reader: 10^4 mutated state files give a valid state or a one-line InputError", "[fuzz]") {
  Scene scene = default_scene({"N=20", "rho=0.2"});
  std::ostringstream good;
  write_xyz(good, initial_state(scene));
  const std::string base = good.str();
  std::mt19937 rng(99);
  int accepted = 0, refused = 0;
  for (int k = 0; k < kInputs; ++k) {
    // A third of the inputs change one field to a limit (half the time a sphere's id), the rest bytes.
    std::string text = k % 3 == 1 ? mutate_field(base, rng, scene.N) : mutate(base, rng);
    if (k % 10 == 0) text = "50000000\n" + text.substr(text.find('\n') + 1);  // claims a huge count
    std::istringstream in(text);
    try {
      State s = read_xyz(in, "f.xyz");
      try {
        validate_state(s, scene, "f.xyz");
        ++accepted;
      } catch (const InputError&) {
        ++refused;
      }
    } catch (const InputError& e) {
      ++refused;
      std::string what = e.what();
      INFO(what);
      CHECK(what.find('\n') == std::string::npos);
      CHECK(what.rfind("f.xyz:", 0) == 0);
    }
  }
  CHECK(accepted > 150);
  CHECK(refused > 3000);
}

namespace {
// Absurd and ordinary values for any key.
const std::vector<std::string> values = {
    "nan",  "-inf", "inf", "1e400", "-1",   "0",  "1e-400", "0x1p3", "",      "1",  "2", "0.5",   "1e9",
    "1e-9", "+1",   "abc", "1,2",   "true", "3.", ".5e-3",  "5e",    "1e308", "-0", " ", "\"1\"", "10000001"};
}  // namespace

// A refusal: one line, beginning with what the user typed (the option that carried the input).
void check_one_line(const InputError& e, const std::string& begins_with) {
  const std::string what = e.what();
  INFO(what);
  CHECK(what.find('\n') == std::string::npos);
  CHECK(what.rfind(begins_with, 0) == 0);
}

TEST_CASE("scene overrides: 10^4 random --set give a valid scene or a one-line InputError naming --set",
          "[fuzz]") {
  std::mt19937 rng(17);
  const auto& keys = scene_keys();
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  int accepted = 0, refused = 0;
  for (int k = 0; k < kInputs; ++k) {
    std::vector<std::string> overrides;
    for (size_t m = 0; m < 1 + pick(3); ++m) {
      // Mostly a real key, sometimes a mangled one.
      std::string key = pick(10) ? keys[pick(keys.size())].first : mutate(keys[pick(keys.size())].first, rng);
      overrides.push_back(key + "=" + (pick(4) ? values[pick(values.size())] : mutate("0.25", rng)));
    }
    try {
      Scene s = default_scene(overrides);
      ++accepted;
      CHECK(s.N >= 1);
      CHECK(s.box_side() >= 2 * s.R);
      CHECK(std::isfinite(s.omega()));
    } catch (const InputError& e) {
      ++refused;
      check_one_line(e, "--set");
    }
  }
  CHECK(accepted > 300);
  CHECK(refused > 3000);
}

TEST_CASE("list flags read each number as a scene file does, spaces around items ignored", "[cli]") {
  // --gammas 0x1,0.5 was accepted where --set Gamma=0x1 is refused; "1 ,0.8" was refused, "1, 0.8" not.
  for (const char* bad : {"0x1,0.5", "inf", "nan", "1,,2", "1;2", " ", "1e999", "0.5.1", "--1"}) {
    INFO(bad);
    CHECK_THROWS_AS(number_list(bad, "--gammas"), InputError);
    std::string key = "Gamma=";
    key.append(bad);
    CHECK_THROWS_AS(default_scene({key}), InputError);
  }
  for (const char* same : {"1,0.8", "1 ,0.8", "1, 0.8", " 1 , 0.8 ", "+1,0.8", "1e0,8e-1"}) {
    INFO(same);
    CHECK(number_list(same, "--gammas") == std::vector<double>{1, 0.8});
  }
}

TEST_CASE("list flags: 10^4 mutated lists give numbers or a one-line InputError", "[fuzz]") {
  std::mt19937 rng(23);
  int accepted = 0, refused = 0;
  for (int k = 0; k < kInputs; ++k) {
    const std::string text = mutate(k % 2 ? "6,2,1,0.8,0.6" : "1,2,3", rng);
    try {
      if (k % 2) {
        for (double v : number_list(text, "--gammas")) CHECK(std::isfinite(v));
      } else {
        for (long long seed : seed_list(text)) CHECK((seed >= 1 && seed <= 4294967295LL));
      }
      ++accepted;
    } catch (const InputError& e) {
      ++refused;
      check_one_line(e, "--");
    }
  }
  CHECK(accepted > 300);
  CHECK(refused > 3000);
}

namespace {
// The sealed checkpoint of a run of the scene stopped by a signal after its first cycle, written in dir.
std::string stopped_run_checkpoint(const char* backend_name, const Scene& scene, const std::string& dir) {
  {
    auto backend = make_backend(backend_name, scene, initial_state(scene));
    RunOptions o;
    o.out_dir = dir, o.quiet = true;
    request_stop(SIGINT);  // checkpoint at the end of the first cycle
    CHECK_THROWS_AS(run_scene(*backend, scene, o), RunInterrupted);
    request_stop(0);
  }
  std::ifstream in(dir + "/checkpoint.bin", std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}
}  // namespace

TEST_CASE("an event-driven checkpoint with a pending cell crossing in no direction is refused", "[fuzz]") {
  // Behind a valid hash: the archive's field ed.pending (u32 tag length, tag, u64 element size, u64 count,
  // then 16-byte events: kind, direction, partner, partner count) with sphere 0's direction set to 7.
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("shaker_fuzz_dir_" + std::to_string(getpid()))).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Scene scene = default_scene({"N=20", "rho=0.2", "equilibrate_cycles=1", "average_cycles=2"});
  std::string payload = unseal(stopped_run_checkpoint("ed", scene, dir), "cp");
  const size_t tag = payload.find("ed.pending");
  REQUIRE(tag != std::string::npos);
  const size_t data = tag + std::strlen("ed.pending") + 16;
  REQUIRE(payload[data + 16] <= 3);  // sphere 1's direction as written: one of the four
  for (std::int8_t direction : {std::int8_t{-1}, std::int8_t{4}, std::int8_t{7}}) {
    payload[data + 1] = static_cast<char>(direction);
    ArchiveReader archive(payload, "cp");
    const CheckpointHeader header = read_checkpoint_header(archive);
    const Scene s = default_scene(header.scene_overrides);
    auto backend = make_backend(header.backend, s, placeholder_state(s, header.start_time));
    RunOptions o;
    o.quiet = true;
    CHECK_THROWS_WITH(resume_scene(*backend, s, o, archive),
                      Catch::Contains("has a pending event no run writes"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("checkpoint reader: 10^4 damaged checkpoints are refused, resealed ones resume or are refused",
          "[fuzz]") {
  // A real checkpoint: a tiny run stopped after its first cycle.
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("shaker_fuzz_cp_" + std::to_string(getpid()))).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Scene scene = default_scene({"N=20", "rho=0.2", "equilibrate_cycles=1", "average_cycles=2"});
  for (const char* backend_name : {"soft", "ed"}) {
    INFO(backend_name);
    const std::string sealed = stopped_run_checkpoint(backend_name, scene, dir),
                      payload = unseal(sealed, "cp");
    std::mt19937 rng(31);
    int resumed = 0, refused = 0, stopped = 0;
    for (int k = 0; k < kInputs / 2; ++k) {
      // Odd k: damage on disk, which the hash must catch. Even k: damage behind a valid hash, which only the
      // reader's own checks can catch.
      const bool resealed = k % 2 == 0;
      try {
        std::string bytes = resealed ? mutate(payload, rng) : unseal(mutate(sealed, rng), "cp");
        ArchiveReader archive(bytes, "cp");
        CheckpointHeader header = read_checkpoint_header(archive);
        Scene s = default_scene(header.scene_overrides);
        // A mangled cycle count could ask for a long run: such a checkpoint is read, not run.
        if (s.N != scene.N || s.equilibrate_cycles + s.average_cycles > 10 || s.samples_per_cycle > 100) {
          ++refused;
          continue;
        }
        auto backend = make_backend(header.backend, s, placeholder_state(s, header.start_time));
        RunOptions o;
        o.quiet = true;
        resume_scene(*backend, s, o, archive);
        ++resumed;
      } catch (const InputError& e) {
        ++refused;
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find('\n') == std::string::npos);
      } catch (const IntegrityError&) {
        ++stopped;  // a state the watchdogs stop (exit 3), e.g. a sphere written under the plate
      }
    }
    CHECK(refused > kInputs / 4);
    CHECK(resumed + stopped < kInputs / 4);
    std::filesystem::remove(dir + "/checkpoint.bin");
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("through the CLI, 300 random --set inputs either run or exit 2 having written nothing", "[fuzz]") {
  std::mt19937 rng(41);
  const auto& keys = scene_keys();
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  const std::string out =
      (std::filesystem::temp_directory_path() / ("shaker_fuzz_cli_" + std::to_string(getpid()) + ".xyz"))
          .string();
  int ran = 0, refused = 0;
  for (int k = 0; k < 300; ++k) {
    std::string args;
    for (size_t m = 0; m < 1 + pick(2); ++m)
      args += " --set '" + keys[pick(keys.size())].first + "=" + values[pick(values.size())] + "'";
    // init builds and places the scene (N kept small) and writes one file: the whole --set path, no long run.
    std::string command =
        SHAKER_BINARY;  // appended piecewise: GCC 12 warns falsely on one long concatenation
    command.append(" init default")
        .append(args)
        .append(" --set N=20 -o ")
        .append(out)
        .append(" >/dev/null 2>&1");
    const int raw = std::system(command.c_str());
    REQUIRE(WIFEXITED(raw));
    const int status = WEXITSTATUS(raw);
    INFO(args);
    CHECK((status == 0 || status == 2));
    if (status == 2) {
      ++refused;
      CHECK_FALSE(std::filesystem::exists(out));
    } else {
      ++ran;
      CHECK(std::filesystem::exists(out));
    }
    std::filesystem::remove(out);
  }
  CHECK(ran > 20);
  CHECK(refused > 100);
}
