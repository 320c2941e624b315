#pragma once
// Command-line helpers shared by the benchmark programs.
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

}  // namespace shaker::bench
