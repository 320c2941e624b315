#include "core/live_file.hpp"

#include <fcntl.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/error.hpp"

namespace shaker {

void LiveFile::open(const std::string& path) {
  close();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0 && errno == ELOOP)
    throw InputError(path + ": a symbolic link, which shaker does not write through; remove it");
  if (fd < 0) throw std::runtime_error("cannot write " + path + " (" + std::strerror(errno) + ")");
  buffer_ = std::make_unique<__gnu_cxx::stdio_filebuf<char>>(fd, std::ios::out | std::ios::binary);
  rdbuf(buffer_.get());
  clear();
}

void LiveFile::close() {
  if (!buffer_) return;
  flush();
  buffer_->close();
  rdbuf(nullptr);
  buffer_.reset();
}

}  // namespace shaker
