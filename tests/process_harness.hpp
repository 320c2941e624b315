#pragma once
// What the process-driving tests share: the shaker command run through a shell or forked, and the files it
// leaves, read back whole.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace shaker::test {

struct Result {
  int status;
  std::string output;
};
// A shell line (its stderr with its stdout).
inline Result shell_line(const std::string& line) {
  std::string cmd = "(" + line + ") 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}
inline Result shell(const std::string& args) {
  std::string line = SHAKER_BINARY;
  line.append(" ").append(args);  // not operator+: GCC 12 warns falsely (-Warray-bounds) once it is inlined
  return shell_line(line);
}

// shaker with these arguments, forked, its output discarded.
inline pid_t spawn(const std::vector<std::string>& args) {
  pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string binary = SHAKER_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1), dup2(devnull, 2);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}
// Its exit status, or 128 + the signal that ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A fresh path in the temporary directory, owned by this test process.
inline std::string temp(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("shaker_test_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// args with one more argument at the end (an --out's directory).
inline std::vector<std::string> with_arg(std::vector<std::string> args, const std::string& last) {
  args.push_back(last);
  return args;
}

// summary.json without the lines that legitimately differ (wall time, the rates of "speed", command line).
inline std::string comparable_summary(const std::string& dir) {
  std::istringstream in(read_file(dir + "/summary.json"));
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("wall_seconds") == std::string::npos && line.find("_per_second") == std::string::npos &&
        line.find("\"command\"") == std::string::npos)
      out += line + "\n";
  return out;
}

}  // namespace shaker::test
