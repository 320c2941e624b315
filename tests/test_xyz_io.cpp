#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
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
  CHECK(comment.find("Properties=species:S:1:id:I:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3") !=
        std::string::npos);
  CHECK(comment.find("pbc=\"T T F\"") != std::string::npos);
  // Species X (ASE's dummy element; S was read as sulfur), then the sphere's number.
  std::string row;
  std::getline(buffer, row);
  CHECK(row.rfind("X 0 ", 0) == 0);
  // A cell that frames the layer: whole 10 R just above the highest sphere, not 1000 R.
  const State st = initial_state(s);
  const double height = std::stod(comment.substr(comment.rfind(' ', comment.find('"', 9) - 1) + 1));
  CHECK(height >= st.z.maxCoeff() + st.radius);
  CHECK(height <= st.z.maxCoeff() + st.radius + 10 * st.radius);
  // A sphere flying at 9.5 R reaches 10.5 R: the cell is 20 R, not the minimum 10 R that would cut it.
  State high = st;
  high.z[1] = 9.5 * st.radius;
  std::stringstream raised;
  write_xyz(raised, high);
  std::getline(raised, first), std::getline(raised, comment);
  const double framed = std::stod(comment.substr(comment.rfind(' ', comment.find('"', 9) - 1) + 1));
  CHECK(framed == Approx(20 * st.radius).epsilon(1e-12));
}

TEST_CASE("extended XYZ rows are placed by their id, and files without ids still read", "[xyz]") {
  Scene s;
  s.N = 5;
  State st = initial_state(s);
  std::stringstream buffer;
  write_xyz(buffer, st);
  std::vector<std::string> lines;
  for (std::string l; std::getline(buffer, l);) lines.push_back(l);
  std::swap(lines[2], lines[6]);  // the rows of spheres 0 and 4, exchanged
  std::string swapped;
  for (const auto& l : lines) swapped += l + "\n";
  std::stringstream in(swapped);
  CHECK(read_xyz(in, "swapped") == st);
  // The layout before the id column: drop it from every row and from Properties.
  std::string old_layout;
  for (size_t k = 0; k < lines.size(); ++k) {
    std::string l = lines[k];
    if (k == 1) l.replace(l.find(":id:I:1"), 7, "");
    if (k >= 2) l.erase(l.find(' '), l.find(' ', l.find(' ') + 1) - l.find(' '));
    old_layout += l + "\n";
  }
  std::stringstream old_in(old_layout);
  State back = read_xyz(old_in, "old");
  CHECK(back.x[0] == st.x[4]);  // without ids, rows are taken in order
  // A repeated id is refused with its line.
  lines[3] = "X 4" + lines[3].substr(lines[3].find(' ', 2));
  std::string twice;
  for (const auto& l : lines) twice += l + "\n";
  std::stringstream twice_in(twice);
  CHECK_THROWS_WITH(read_xyz(twice_in, "twice"), Catch::Contains("appears twice"));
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
  CHECK(error_of(join(w)).find("f.xyz:5: expected 12 columns") != std::string::npos);
  w = v;
  w[2].replace(w[2].find(' ') + 1, 1, "n");
  CHECK(error_of(join(w)).find("f.xyz:3") != std::string::npos);
  w = v;
  w[1] = "Properties=pos:R:3";
  CHECK(error_of(join(w)).find("f.xyz:2") != std::string::npos);
  w = v;
  w[2] = "X 0 nan 0 0 1 0 0 0 0 0 0";
  CHECK(error_of(join(w)).find("finite") != std::string::npos);
  // What used to be read silently as something it is not: a sphere more than announced, a trajectory's second
  // frame, a cell periodic in z. Blank lines at the end are harmless.
  w = v;
  w.push_back(v[2]);
  CHECK(error_of(join(w)).find("f.xyz:7: a line after the 4 spheres") != std::string::npos);
  CHECK(error_of(text + text).find("f.xyz:7: a second frame begins here") != std::string::npos);
  CHECK(error_of(text + "\n  \n").empty());
  w = v;
  w[1].replace(w[1].find("pbc=\"T T F\""), 11, "pbc=\"F F F\"");
  CHECK(error_of(join(w)).find("f.xyz:2: pbc=\"F F F\"") != std::string::npos);
}

TEST_CASE("a state file reads as a scene file does: tabs between header pairs, a leading plus", "[xyz]") {
  Scene s = default_scene({"N=20", "rho=0.3"});
  const State st = initial_state(s);
  std::stringstream buffer;
  write_xyz(buffer, st);
  std::string text = buffer.str();
  // A tab before Time= was read as part of the Properties value ("Properties must be ...").
  const size_t time = text.find(" Time=");
  REQUIRE(time != std::string::npos);
  text[time] = '\t';
  // "+0.0091" is a number in a scene file; it was "not a finite number" in a state file.
  const size_t row = text.find("\nX 0 ") + 5;
  REQUIRE(row < text.size());
  auto plus_at_row = [&](const std::string& t) {  // a stream, not string::insert: GCC 12 warns falsely there
    std::ostringstream out;
    out << t.substr(0, row) << '+' << t.substr(row);
    return out.str();
  };
  text = plus_at_row(text);
  std::istringstream in(text);
  const State back = read_xyz(in, "edited");
  CHECK(back.time == st.time);
  CHECK(back.x[0] == st.x[0]);
  std::istringstream twice(plus_at_row(text));  // "++": not a number
  CHECK_THROWS_WITH(read_xyz(twice, "plus twice"), Catch::Contains("not a finite number"));
  // A plus before one digit, the shortest such number: "+5" as the first sphere's v_x.
  std::istringstream lines(text);
  std::string line, edited;
  for (int k = 0; std::getline(lines, line); ++k) {
    if (k == 2) {
      std::istringstream fields(line);
      std::vector<std::string> f{std::istream_iterator<std::string>(fields), {}};
      REQUIRE(f.size() == 12);  // species, id, x y z, radius, v, w
      f[6] = "+5";
      line.clear();
      for (const auto& field : f) line += (line.empty() ? "" : " ") + field;
    }
    edited += line + "\n";
  }
  std::istringstream short_plus(edited);
  CHECK(read_xyz(short_plus, "short plus").vx[0] == 5);
}
