// Readers fed thousands of mutated inputs (a seeded mutator): every outcome is either a valid object or an
// InputError with a one-line message; never another exception, a crash or a hang.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "core/initial_state.hpp"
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

TEST_CASE("scene reader: 3000 mutated scene files give a valid scene or a one-line InputError", "[fuzz]") {
  std::ifstream in(std::string(SHAKER_SOURCE_DIR) + "/scenes/paper.ini");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string base = buffer.str();
  auto path = (std::filesystem::temp_directory_path() / ("shaker_fuzz_" + std::to_string(getpid()) + ".ini"))
                  .string();
  std::mt19937 rng(2026);
  int accepted = 0, refused = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string text = mutate(base, rng);
    std::ofstream(path, std::ios::binary) << text;
    try {
      Scene s = load_scene(path);
      ++accepted;
      CHECK(s.R > 0);
      CHECK(s.N >= 1);
      CHECK((s.rho > 0 && s.rho < 0.9069));
      CHECK(s.box_side() >= 2 * s.R);
    } catch (const InputError& e) {
      ++refused;
      std::string what = e.what();
      INFO(what);
      CHECK(what.find('\n') == std::string::npos);
      CHECK(what.find(path) == 0);
    }
  }
  CHECK(accepted > 100);
  CHECK(refused > 1000);
}

TEST_CASE("state reader: 3000 mutated state files give a valid state or a one-line InputError", "[fuzz]") {
  Scene scene = default_scene({"N=20", "rho=0.2"});
  std::ostringstream good;
  write_xyz(good, initial_state(scene));
  const std::string base = good.str();
  std::mt19937 rng(99);
  int accepted = 0, refused = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string text = mutate(base, rng);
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
  CHECK(accepted > 50);
  CHECK(refused > 1000);
}
