#pragma once
// One shaker process per output directory: two runs into one --out would both exit 0 and both print
// "wrote summary.json", one result silently gone. The lock is an exclusive flock on DIR/.shaker.lock holding
// the holder's PID; the kernel drops it when the process ends, however it ends, so a killed run leaves no
// stale lock. On NFS, Linux maps flock to the server's byte-range locks (NFSv4, or v3 with lockd running):
// it holds across machines only where that lock service runs.
#include <string>

namespace shaker {

class DirectoryLock {
 public:
  DirectoryLock() = default;
  // Creates `dir` when missing and locks it; throws InputError naming the holder's PID when another process
  // holds it. `option` names the flag in the message.
  DirectoryLock(const std::string& dir, const std::string& option);
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  DirectoryLock& operator=(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  static constexpr const char* file_name = ".shaker.lock";

 private:
  int fd_ = -1;
};

}  // namespace shaker
