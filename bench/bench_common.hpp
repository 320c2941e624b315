#pragma once
// Helpers shared by the benchmark programs: argument lists and the statistics they report.
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace shaker::bench {

// "6,2,1" -> {6, 2, 1}
inline std::vector<double> number_list(const char* text) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stod(item));
  return out;
}

// The median (the mean of the middle two for an even count); benchmarks quote medians of repeated runs.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace shaker::bench
