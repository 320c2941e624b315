#include "core/directory_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace shaker {

DirectoryLock::DirectoryLock(const std::string& dir, const std::string& option) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(option + " " + dir + ": cannot create the directory (" + error.message() + ")");
  const std::string path = dir + "/" + file_name;
  // Never through a link: one planted here would have the PID written into whatever it points at.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0 && errno == ELOOP)
    throw InputError(
        option + " " + dir + ": " + file_name +
        " is a symbolic link, which shaker does not follow; remove it or choose another directory");
  if (fd_ < 0)
    throw InputError(option + " " + dir + ": cannot write in the directory (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {0};
    const ssize_t got = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_), fd_ = -1;
    std::string pid = got > 0 ? std::string(holder, static_cast<size_t>(got)) : "unknown";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    throw InputError(option + " " + dir + ": in use by another shaker process (pid " + pid +
                     "); wait for it or choose another directory");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  // Only a second process's message needs the PID; the lock holds without it.
  [[maybe_unused]] const bool written =
      ::ftruncate(fd_, 0) == 0 &&
      ::pwrite(fd_, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock; the file stays (unlinking it would race)
}

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_, other.fd_ = -1;
  }
  return *this;
}

}  // namespace shaker
