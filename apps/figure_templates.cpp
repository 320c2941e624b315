#include "apps/figure_templates.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"

namespace shaker {

namespace {
// Text for inside a gnuplot single-quoted string, where '' is the one escape.
std::string with_quotes_doubled(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out;
}
}  // namespace

std::string figures_dir() {
  if (const char* env = std::getenv("SHAKER_FIGURES_DIR"); env && *env) return env;
  // An installed shaker (PREFIX/bin/shaker) finds PREFIX/share/shaker/figures wherever the prefix was moved.
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "shaker" / "figures";
    if (std::filesystem::is_directory(installed, error)) return installed.string();
  }
  return SHAKER_FIGURES_DIR;  // the source tree's scripts/figures, for a build-tree shaker
}

std::string figure_script(const std::string& name, const std::map<std::string, std::string>& values) {
  const std::string path = figures_dir() + "/" + name;
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("figure template " + path +
                             " not found (set SHAKER_FIGURES_DIR to shaker's scripts/figures, or "
                             "PREFIX/share/shaker/figures of an install)");
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("##", 0) == 0) continue;
    for (size_t at = line.find("{{"); at != std::string::npos; at = line.find("{{", at)) {
      size_t end = line.find("}}", at);
      if (end == std::string::npos) break;
      const std::string key = line.substr(at + 2, end - at - 2);
      auto it = values.find(key);
      if (it == values.end()) throw std::runtime_error(path + ": no value for {{" + key + "}}");
      const std::string value = with_quotes_doubled(it->second);
      line.replace(at, end + 2 - at, value);
      at += value.size();
    }
    out += line + "\n";
  }
  return out;
}

std::string gnuplot_path(const std::string& path, const std::string& option) {
  const std::string absolute = std::filesystem::absolute(path).lexically_normal().string();
  for (unsigned char c : absolute)
    if (c < 0x20 || c == 0x7f)
      throw InputError(option + " " + path + ": contains a control character (code " + std::to_string(c) +
                       "), which a gnuplot script cannot hold; allowed: printable characters");
  return absolute;
}

std::string gnuplot_assignment(const std::string& name, const std::string& path) {
  return name + " = '" + with_quotes_doubled(gnuplot_path(path)) + "'\n";
}

std::string plottable_path(const std::string& option, const std::string& path) {
  gnuplot_path(path, option);
  return path;
}

bool run_gnuplot(const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // Absolute: gnuplot runs a script name that begins with '<' as a command.
  std::string program = "gnuplot", path = gnuplot_path(script);
  std::vector<char*> argv = {program.data(), path.data(), nullptr};
  pid_t pid;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace shaker
