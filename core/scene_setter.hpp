#pragma once
// Reading one scene key's text into its field, with the refusal every key of its kind gives (what, where, the
// allowed range). Internal to core/: the key table (core/scene_keys.cpp) binds each key to one of these.
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/scene.hpp"

namespace shaker {

struct SceneSetter {
  const std::map<std::string, std::string>& raw;
  const std::map<std::string, std::string>& origin;
  const std::string& source;  // the scene file, or "scene", for what no single key caused

  bool given(const std::string& key) const { return raw.count(key) != 0; }

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    auto it = origin.find(key);
    std::string where = it != origin.end() ? it->second : std::string("scene");
    throw InputError(where + ": " + key + " = " + raw.at(key) + ": " + why);
  }

  // `allowed` (e.g. "allowed range [0, 1]") goes into every refusal, so that "not a number" says what is.
  double number(const std::string& key, double& out, const std::string& allowed = "") const {
    auto it = raw.find(key);
    if (it == raw.end()) return out;
    const std::string& text = it->second;
    const char* begin = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);  // "+1" is a number
    double v = 0;
    auto [ptr, ec] = std::from_chars(begin, text.data() + text.size(), v);
    const std::string tail = allowed.empty() ? "" : "; " + allowed;
    if (ec == std::errc::result_out_of_range) fail(key, "beyond the range of a double" + tail);
    if (ec != std::errc() || ptr != text.data() + text.size()) fail(key, "not a number" + tail);
    if (!std::isfinite(v)) fail(key, "must be finite" + tail);
    out = v;
    return v;
  }
  // hi: the largest value that still works (beyond it a derived quantity overflows or no run can end).
  void positive(const std::string& key, double& out, double hi = INFINITY) const {
    number(key, out, "must be > 0");
    if (raw.count(key) && !(out > 0)) fail(key, "must be > 0");
    if (raw.count(key) && out > hi) fail(key, "allowed range (0, " + readable_value(hi) + "]");
  }
  void non_negative(const std::string& key, double& out, double hi = INFINITY) const {
    number(key, out, "must be >= 0");
    if (raw.count(key) && !(out >= 0)) fail(key, "must be >= 0");
    if (raw.count(key) && out > hi) fail(key, "allowed range [0, " + readable_value(hi) + "]");
  }
  void range(const std::string& key, double& out, double lo, double hi) const {
    const std::string r = "allowed range [" + readable_value(lo) + ", " + readable_value(hi) + "]";
    number(key, out, r);
    if (raw.count(key) && !(out >= lo && out <= hi)) fail(key, r);
  }
  // A count of whole cycles: a fraction would be rounded by the loop and reported unrounded.
  void whole(const std::string& key, double& out, double lo, double hi) const {
    range(key, out, lo, hi);
    if (raw.count(key) && out != std::floor(out)) fail(key, "a whole number of cycles");
  }
  template <class Int>
  void integer(const std::string& key, Int& out, long long lo, long long hi) const {
    auto it = raw.find(key);
    if (it == raw.end()) return;
    const std::string& text = it->second;
    long long v = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || ptr != text.data() + text.size()) fail(key, "not an integer");
    if (v < lo || v > hi) {
      std::ostringstream r;
      r << "allowed range [" << lo << ", " << hi << "]";
      fail(key, r.str());
    }
    out = static_cast<Int>(v);
  }
  void boolean(const std::string& key, bool& out) const {
    auto it = raw.find(key);
    if (it == raw.end()) return;
    if (it->second == "true" || it->second == "1" || it->second == "yes")
      out = true;
    else if (it->second == "false" || it->second == "0" || it->second == "no")
      out = false;
    else
      fail(key, "allowed values: true, false");
  }
  template <class E>
  void choice(const std::string& key, E& out, const std::vector<std::pair<const char*, E>>& options) const {
    auto it = raw.find(key);
    if (it == raw.end()) return;
    std::string allowed;
    for (auto& [name, value] : options) {
      if (it->second == name) {
        out = value;
        return;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    }
    fail(key, "allowed values: " + allowed);
  }
};

inline std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace shaker
