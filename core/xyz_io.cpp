#include "core/xyz_io.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"

namespace shaker {

namespace {
// Species X: ASE's dummy element (S would be read as sulfur); OVITO takes it as a type name. id: the
// sphere's number, as in every message. The layout before the id column is still read.
constexpr const char* kProperties = "species:S:1:id:I:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3";
constexpr const char* kPropertiesWithoutId = "species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3";
constexpr const char* kSpecies = "X";

void put(std::string& line, double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  line.push_back(' ');
  line.append(buf, ptr);
}

// Value of KEY=VALUE or KEY="VALUE" in the comment line, whose pairs spaces or tabs separate.
bool comment_value(const std::string& comment, const std::string& key, std::string& value) {
  auto pos = comment.find(key + "=");
  while (pos != std::string::npos && pos > 0 && comment[pos - 1] != ' ' && comment[pos - 1] != '\t')
    pos = comment.find(key + "=", pos + 1);
  if (pos == std::string::npos) return false;
  pos += key.size() + 1;
  if (pos < comment.size() && comment[pos] == '"') {
    auto end = comment.find('"', pos + 1);
    if (end == std::string::npos) return false;
    value = comment.substr(pos + 1, end - pos - 1);
  } else {
    auto end = comment.find_first_of(" \t", pos);
    value = comment.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
  }
  return true;
}

// As a scene file reads a number: decimal or exponent, an optional leading '+'.
bool parse_double(std::string_view text, double& v) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  return ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(v);
}
}  // namespace

void write_xyz(std::ostream& out, const State& s, const std::string& extra_comment) {
  out << s.size() << "\n";
  std::string header = "Lattice=\"";
  char buf[128];
  // No ceiling: a cell just above the highest sphere (in whole 10 R, at least 10 R) frames the
  // layer in a viewer.
  const double top = s.size() > 0 ? s.z.maxCoeff() + s.radius : 0.0, step = 10 * s.radius;
  const double height = std::max(step, std::ceil(top / step) * step);
  std::snprintf(buf, sizeof buf, "%.17g 0 0 0 %.17g 0 0 0 %.17g", s.box, s.box, height);
  header += buf;
  header += "\" Properties=";
  header += kProperties;
  std::snprintf(buf, sizeof buf, " Time=%.17g", s.time);
  header += buf;
  header += " pbc=\"T T F\"";
  if (!extra_comment.empty()) header += " " + extra_comment;
  out << header << "\n";
  std::string line;
  for (int i = 0; i < s.size(); ++i) {
    line = kSpecies;
    line += ' ' + std::to_string(i);
    for (double v : {s.x[i], s.y[i], s.z[i], s.radius, s.vx[i], s.vy[i], s.vz[i], s.wx[i], s.wy[i], s.wz[i]})
      put(line, v);
    line.push_back('\n');
    out << line;
  }
}

void write_xyz_file(const std::string& path, const State& state, const std::string& extra_comment) {
  write_atomically(path, [&](std::ostream& out) { write_xyz(out, state, extra_comment); });
}

State read_xyz(std::istream& in, const std::string& name) {
  auto fail = [&](long line, const std::string& why) -> void {
    throw InputError(name + ":" + std::to_string(line) + ": " + why);
  };
  std::string line;
  if (!std::getline(in, line)) fail(1, "empty file; expected the particle count");
  long long n = 0;
  {
    std::string t = line;
    while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
    auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
    if (ec != std::errc() || ptr != t.data() + t.size() || n < 1 || n > 50'000'000)
      fail(1, "particle count '" + t.substr(0, 40) + "' is not an integer in [1, 50000000]");
  }
  if (!std::getline(in, line)) fail(2, "missing comment line");
  std::string value;
  if (!comment_value(line, "Properties", value) || (value != kProperties && value != kPropertiesWithoutId))
    fail(2, std::string("Properties must be ") + kProperties + " (or, without id, " + kPropertiesWithoutId +
                ")");
  const bool with_id = value == kProperties;
  const int columns = with_id ? 12 : 11;
  State s;
  if (!comment_value(line, "Lattice", value)) fail(2, "missing Lattice=\"...\"");
  {
    std::istringstream lat(value);
    double a[9];
    for (double& v : a) {
      std::string tok;
      if (!(lat >> tok) || !parse_double(tok, v)) fail(2, "Lattice must hold 9 numbers");
    }
    if (!(a[0] > 0) || a[0] != a[4] || a[1] != 0 || a[2] != 0 || a[3] != 0 || a[5] != 0)
      fail(2, "Lattice must be a square periodic cell \"L 0 0 0 L 0 0 0 H\" with L > 0");
    s.box = a[0];
  }
  if (!comment_value(line, "Time", value) || !parse_double(value, s.time)) fail(2, "missing or bad Time=");
  // The layer is periodic in x and y only; a file that says otherwise describes another system.
  if (comment_value(line, "pbc", value) && value != "T T F")
    fail(2, "pbc=\"" + value + "\": shaker's cell is periodic in x and y, not z (pbc=\"T T F\")");
  // Grow as lines arrive: a short file that claims a huge count must fail at its end, not allocate first.
  std::vector<std::array<double, 10>> rows;
  std::vector<long long> ids;
  for (long long i = 0; i < n; ++i) {
    long line_no = 3 + i;
    if (!std::getline(in, line))
      fail(line_no, "file ends after " + std::to_string(i) + " of " + std::to_string(n) + " particles");
    std::string_view rest(line);
    double v[10];
    int count = 0, tokens = 0;
    size_t pos = 0;
    bool first = true;
    while (pos < rest.size()) {
      while (pos < rest.size() && (rest[pos] == ' ' || rest[pos] == '\t' || rest[pos] == '\r')) ++pos;
      if (pos >= rest.size()) break;
      size_t end = pos;
      while (end < rest.size() && rest[end] != ' ' && rest[end] != '\t' && rest[end] != '\r') ++end;
      std::string_view tok = rest.substr(pos, end - pos);
      ++tokens;
      if (first) {
        first = false;
      } else if (with_id && ids.size() == static_cast<size_t>(i)) {
        long long id = -1;
        auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), id);
        if (ec != std::errc() || ptr != tok.data() + tok.size() || id < 0 || id >= n)
          fail(line_no, "column 2 (id) is not a whole number in [0, " + std::to_string(n - 1) + "]");
        ids.push_back(id);
      } else {
        if (count >= 10) fail(line_no, "more than " + std::to_string(columns) + " columns");
        if (!parse_double(tok, v[count]))
          fail(line_no, "column " + std::to_string(count + columns - 9) + " is not a finite number");
        ++count;
      }
      pos = end;
    }
    if (count != 10 || (with_id && ids.size() != static_cast<size_t>(i + 1)))
      fail(line_no, std::string("expected ") + std::to_string(columns) + " columns (species " +
                        (with_id ? "id " : "") + "x y z radius vx vy vz wx wy wz), got " +
                        std::to_string(tokens));
    if (!(v[3] > 0)) fail(line_no, "radius must be > 0");
    if (i == 0)
      s.radius = v[3];
    else if (v[3] != s.radius)
      fail(line_no, "all spheres must have the same radius");
    if (!(v[0] >= 0 && v[0] < s.box && v[1] >= 0 && v[1] < s.box))
      fail(line_no, "horizontal position outside the periodic cell [0, L)");
    std::array<double, 10> row;
    std::copy(v, v + 10, row.begin());
    rows.push_back(row);
  }
  // A state is one frame of exactly N spheres: a further sphere line or a second frame (a trajectory given
  // as a state) was read silently as its first frame.
  for (long line_no = 3 + n; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    long long count = 0;
    std::string t = line;
    while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
    auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), count);
    if (ec == std::errc() && ptr == t.data() + t.size())
      fail(line_no,
           "a second frame begins here; a state file holds one (take one frame out of a trajectory)");
    fail(line_no, "a line after the " + std::to_string(n) + " spheres the first line announces");
  }
  s.resize(static_cast<int>(n));
  // Rows may come in any order; each id once.
  std::vector<char> seen(with_id ? n : 0, 0);
  for (long long i = 0; i < n && with_id; ++i) {
    if (seen[ids[i]]) fail(3 + i, "id " + std::to_string(ids[i]) + " appears twice");
    seen[ids[i]] = 1;
  }
  for (long long row = 0; row < n; ++row) {
    const long long i = with_id ? ids[row] : row;
    const auto& v = rows[row];
    s.x[i] = v[0], s.y[i] = v[1], s.z[i] = v[2];
    s.vx[i] = v[4], s.vy[i] = v[5], s.vz[i] = v[6];
    s.wx[i] = v[7], s.wy[i] = v[8], s.wz[i] = v[9];
  }
  return s;
}

State read_xyz_file(const std::string& path) {
  refuse_irregular_file(path, "a state file (extended XYZ)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open state file");
  return read_xyz(in, path);
}

}  // namespace shaker
