// Paths as an attacker would choose them: shell and gnuplot metacharacters, control characters, planted
// links, devices and FIFOs where files belong.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/build_info.hpp"
#include "helpers.hpp"
#include "process_harness.hpp"

using namespace shaker::test;

TEST_CASE("paths reach no shell: an --out with quotes and semicolons runs nothing and still gets its map",
          "[cli]") {
  // Before, gnuplot ran through std::system with the path in single quotes (and the map's script called
  // system() on it): this name ran `touch INJECTED`, and an ordinary "bob's runs" lost its figures.
  const std::string here = temp("injection");
  std::filesystem::create_directories(here);
  const bool have_gnuplot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  for (const std::string name : {"o'; touch INJECTED; echo '", "bob's runs", "<touch INJECTED"}) {
    INFO("--out " << name);
    const std::string cmd =
        "cd '" + here + "' && " + SHAKER_BINARY + " phase-diagram " + SHAKER_SOURCE_DIR +
        "/scenes/tiny.ini --rho 0.3 --nu 70 --seeds 1 --gammas 2,1.6,1.3,1.1,1,0.9 --jobs 1 --out \"" + name +
        "\" >/dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    CHECK(WEXITSTATUS(status) == 0);
    CHECK_FALSE(std::filesystem::exists(std::filesystem::path(here) / "INJECTED"));
    CHECK(std::filesystem::exists(std::filesystem::path(here) / name / "phase_diagram.csv"));
    if (have_gnuplot)
      CHECK(std::filesystem::exists(std::filesystem::path(here) / name / "phase_diagram.png"));
  }
  std::filesystem::remove_all(here);
}

TEST_CASE("a control character in a plotting command's --out or --docs is refused before any work", "[cli]") {
  // A newline ends a gnuplot single-quoted string and starts a command: this name ran `touch INJECTED`.
  // Every control character is refused by phase-diagram and reproduce alike, with nothing written.
  const std::string here = temp("control");
  std::filesystem::create_directories(here);
  for (int code = 1; code < 32; ++code) {
    std::string name = "nl";
    name.push_back(static_cast<char>(code));
    name.append("system \"touch INJECTED\"");
    INFO("code " << code);
    auto run = [&](const std::string& command, const std::string& option) {
      const std::string script = here + "/args";
      std::ofstream(script) << name;  // the name through a file: no shell quoting can alter it
      return shell_line("cd '" + here + "' && " + SHAKER_BINARY + " " + command + " " + option +
                        " \"$(cat args)\"");
    };
    const Result pd = run("phase-diagram tiny --rho 0.3 --nu 70 --seeds 1 --gammas 2,0.8 --jobs 1", "--out");
    CHECK(pd.status == 2);
    CHECK(pd.output.find("control character") != std::string::npos);
    CHECK(run("reproduce --quick --set N=64", "--docs").status == 2);
    CHECK_FALSE(std::filesystem::exists(std::filesystem::path(here) / "INJECTED"));
  }
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(here)) entries += e.path().filename() != "args";
  CHECK(entries == 0);  // no output directory was made
  std::filesystem::remove_all(here);
}

TEST_CASE("an output path the JSON records or the file system cannot hold is refused before any work",
          "[cli]") {
  // Invalid UTF-8 in --out failed only after the whole run, with the JSON library's message and a .partial
  // left behind; a 300-byte component gave exit 1 and "filesystem error".
  const std::string here = temp("output_paths");
  std::filesystem::create_directories(here);
  const std::string too_long(300, 'a');
  for (const std::string& name :
       {std::string("bad\xff"), std::string("over\xc0\xaflong"), std::string("surrogate\xed\xa0\x80"),
        std::string("cut\xe2\x82"), too_long}) {
    std::ofstream(here + "/args") << name;  // through a file: no shell quoting can alter it
    for (const std::string command :
         {"run tiny --quiet --out", "sweep tiny --gammas 1 --out", "compare tiny --out", "init tiny --out",
          "phase-diagram tiny --rho 0.3 --nu 70 --seeds 1 --gammas 1 --out", "reproduce --quick --out",
          "reproduce --quick --out ok --docs"}) {
      INFO(command << " [" << name.size() << " bytes]");
      const Result r =
          shell_line("cd '" + here + "' && " + SHAKER_BINARY + " " + command + " \"$(cat args)\"");
      CHECK(r.status == 2);
      CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
      CHECK((r.output.find("UTF-8") != std::string::npos || r.output.find("255") != std::string::npos));
    }
  }
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(here)) entries += e.path().filename() != "args";
  CHECK(entries == 0);  // nothing was made
  // A valid UTF-8 name works.
  CHECK(shell_line("cd '" + here + "' && " + SHAKER_BINARY + " run tiny --quiet --out 'résumé Γ'").status ==
        0);
  CHECK(std::filesystem::exists(here + "/résumé Γ/summary.json"));
  std::filesystem::remove_all(here);
}

TEST_CASE("links planted in an output directory are not followed: the lock and the files written whole",
          "[cli]") {
  // Before, the lock got the PID and a linked summary.json.partial the summary, in whatever file they named.
  const std::string here = temp("links");
  // The tables written line by line while a run or a sweep goes followed links too.
  for (const std::string planted :
       {".shaker.lock", "summary.json.partial", "observables.csv.partial", "seed_1/sweep.csv.partial"}) {
    INFO(planted);
    const bool sweep = planted.rfind("seed_1/", 0) == 0;
    std::filesystem::remove_all(here);
    std::filesystem::create_directories(here + (sweep ? "/out/seed_1" : "/out"));
    std::ofstream(here + "/victim") << "VICTIM\n";
    std::filesystem::create_symlink(here + "/victim", here + "/out/" + planted);
    const Result r = shell(std::string(sweep ? "sweep tiny --gammas 1" : "run tiny --quiet") + " --out '" +
                           here + "/out'");
    CHECK(r.status == (sweep ? 3 : 2));  // a sweep reports it as its seed's failure
    CHECK(r.output.find("symbolic link") != std::string::npos);
    CHECK(read_file(here + "/victim") == "VICTIM\n");
  }
  std::filesystem::remove_all(here);
}

TEST_CASE("a scene path that names no regular file is refused: directory, FIFO, device", "[cli]") {
  // A directory used to read as an empty scene and run the defaults with exit 0; /dev/zero was read whole
  // before the size check.
  const std::string dir = temp("scene_dir"), fifo = temp("scene_fifo"), out = temp("scene_out");
  std::filesystem::create_directories(dir);
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  for (const std::string& path : {dir, dir + "/", fifo, std::string("/dev/zero")}) {
    INFO(path);
    Result r = shell("run '" + path + "' --set N=200 --quiet --out " + out);
    CHECK(r.status == 2);
    CHECK(r.output.find("not a regular file") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  std::filesystem::remove_all(dir), std::filesystem::remove(fifo);
}

TEST_CASE("a state file or checkpoint that is a device is refused, not read without end", "[cli]") {
  // --initial /dev/zero read until the memory ran out; a /dev/zero checkpoint gave std::bad_alloc.
  CHECK(shell("run default --initial /dev/zero --quiet").status == 2);
  const std::string dir = temp("device_checkpoint");
  std::filesystem::create_directories(dir);
  std::filesystem::create_symlink("/dev/zero", dir + "/checkpoint.bin");
  Result r = shell("resume " + dir);
  CHECK(r.status == 2);
  CHECK(r.output.find("not a regular file") != std::string::npos);
  std::filesystem::remove_all(dir);
}
