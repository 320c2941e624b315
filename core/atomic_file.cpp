#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/error.hpp"

namespace shaker {

namespace {
// fsync of a file or directory by path; cluster filesystems lose a renamed file whose data or directory
// entry was never synced.
void sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " to sync it");
  const int status = ::fsync(fd), error = errno;
  ::close(fd);
  // Some filesystems refuse fsync on a directory (EINVAL): nothing more can be done there.
  if (status != 0 && !(directory && error == EINVAL)) throw std::runtime_error("cannot sync " + path);
}
}  // namespace

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  std::string tmp = path + ".partial";
  {
    // Opened without following a link: one planted as the .partial name would receive the file.
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0 && errno == ELOOP)
      throw InputError(tmp + ": a symbolic link, which shaker does not write through; remove it");
    if (fd < 0) throw std::runtime_error("cannot write " + tmp + " (" + std::strerror(errno) + ")");
    __gnu_cxx::stdio_filebuf<char> buffer(fd, std::ios::out | std::ios::binary);  // closes fd at the end
    std::ostream out(&buffer);
    writer(out);
    out.flush();
    if (!out) {
      // A full disk, most often: the half-written file goes, the previous complete one (a checkpoint) stays.
      const std::string why = std::strerror(errno);
      buffer.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(
          "error while writing " + path + " (" + why + "); " +
          (std::filesystem::exists(path) ? "its previous complete version is kept"
                                         : "nothing of it was left") +
          "; a run directory with a checkpoint continues with shaker resume once there is room");
    }
  }
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  sync_path(tmp, false);
  sync_path(dir, true);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  sync_path(dir, true);
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace shaker
