#include "core/atomic_file.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace shaker {

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    writer(out);
    out.flush();
    if (!out) throw std::runtime_error("error while writing " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

}  // namespace shaker
