#include "apps/figure_templates.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace shaker {

std::string figure_script(const std::string& name, const std::map<std::string, std::string>& values) {
  const char* env = std::getenv("SHAKER_FIGURES_DIR");
  const std::string path = std::string(env && *env ? env : SHAKER_FIGURES_DIR) + "/" + name;
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("figure template " + path +
                             " not found (set SHAKER_FIGURES_DIR to shaker's scripts/figures)");
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("##", 0) == 0) continue;
    for (size_t at = line.find("{{"); at != std::string::npos; at = line.find("{{", at)) {
      size_t end = line.find("}}", at);
      if (end == std::string::npos) break;
      const std::string key = line.substr(at + 2, end - at - 2);
      auto it = values.find(key);
      if (it == values.end()) throw std::runtime_error(path + ": no value for {{" + key + "}}");
      line.replace(at, end + 2 - at, it->second);
      at += it->second.size();
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace shaker
