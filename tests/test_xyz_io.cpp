#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/xyz_io.hpp"

using namespace shaker;

TEST_CASE("extended XYZ round-trips a state bit-exactly", "[xyz]") {
  Scene s;
  s.N = 200;
  State st = initial_state(s);
  st.time = 0.123456789012345678;
  for (int i = 0; i < st.size(); ++i) st.wx[i] = 1.0 / (i + 3), st.wz[i] = -std::sqrt(i + 0.5);
  std::stringstream buffer;
  write_xyz(buffer, st);
  State back = read_xyz(buffer, "mem");
  CHECK(back == st);
}

TEST_CASE("extended XYZ header is what OVITO and ASE read", "[xyz]") {
  Scene s;
  s.N = 3;
  std::stringstream buffer;
  write_xyz(buffer, initial_state(s));
  std::string first, comment;
  std::getline(buffer, first);
  std::getline(buffer, comment);
  CHECK(first == "3");
  CHECK(comment.find("Lattice=\"") == 0);
  CHECK(comment.find("Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3") != std::string::npos);
  CHECK(comment.find("pbc=\"T T F\"") != std::string::npos);
}

TEST_CASE("malformed state files give one-line errors with the line number", "[xyz]") {
  Scene s;
  s.N = 4;
  std::stringstream good;
  write_xyz(good, initial_state(s));
  std::string text = good.str();
  auto error_of = [](const std::string& t) {
    std::stringstream in(t);
    try {
      read_xyz(in, "f.xyz");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error_of("").find("f.xyz:1") != std::string::npos);
  CHECK(error_of("abc\n").find("f.xyz:1") != std::string::npos);
  CHECK(error_of("99999999999\n").find("f.xyz:1") != std::string::npos);
  // Truncated: drop the last line.
  std::string truncated = text.substr(0, text.rfind('\n', text.size() - 2) + 1);
  CHECK(error_of(truncated).find("f.xyz:6: file ends after 3 of 4") != std::string::npos);
  // Wrong column count on line 4.
  std::istringstream lines(text);
  std::vector<std::string> v;
  for (std::string l; std::getline(lines, l);) v.push_back(l);
  auto join = [&](std::vector<std::string> w) {
    std::string o;
    for (auto& l : w) o += l + "\n";
    return o;
  };
  auto w = v;
  w[3] += " 7";
  CHECK(error_of(join(w)).find("f.xyz:4") != std::string::npos);
  w = v;
  w[4] = "S 1 2";
  CHECK(error_of(join(w)).find("f.xyz:5: expected 11 columns") != std::string::npos);
  w = v;
  w[2].replace(w[2].find(' ') + 1, 1, "n");
  CHECK(error_of(join(w)).find("f.xyz:3") != std::string::npos);
  w = v;
  w[1] = "Properties=pos:R:3";
  CHECK(error_of(join(w)).find("f.xyz:2") != std::string::npos);
  w = v;
  w[2] = "S nan 0 0 1 0 0 0 0 0 0";
  CHECK(error_of(join(w)).find("finite") != std::string::npos);
}
