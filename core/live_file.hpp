#pragma once
// A table written line by line while a run or a sweep goes (observables.csv.partial, positions.csv.partial,
// sweep.csv.partial): an ostream on a file opened without following a link, as write_atomically opens its
// files, so that a link planted under the name does not receive the table.
#include <ext/stdio_filebuf.h>
#include <memory>
#include <ostream>
#include <string>

namespace shaker {

class LiveFile : public std::ostream {
 public:
  LiveFile() : std::ostream(nullptr) {}
  ~LiveFile() override { close(); }
  // Truncates or creates `path`; InputError when it is a symbolic link, runtime_error when it fails to
  // open at all.
  void open(const std::string& path);
  bool is_open() const { return buffer_ != nullptr; }
  void close();

 private:
  std::unique_ptr<__gnu_cxx::stdio_filebuf<char>> buffer_;
};

}  // namespace shaker
