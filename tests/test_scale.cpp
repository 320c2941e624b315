// Scale: --jobs and mpirun spread independent sweeps and must write exactly the serial command's output;
// the phase-diagram command on a tiny grid; a failed unit is reported and the others survive.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string out;
};
Result shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}
std::string shaker(const std::string& args) {
  return std::string(SHAKER_BINARY) + " " + args;
}
std::string temp(const std::string& name) {
  auto p = fs::temp_directory_path() / ("shaker_scale_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(p);
  return p.string();
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Wall-clock times (and the rates made from them) are the only thing allowed to differ between two runs of
// the same work.
void drop_wall_times(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("wall_seconds"), j.erase("speed");
    for (auto& [k, v] : j.items()) drop_wall_times(v);
  } else if (j.is_array()) {
    for (auto& v : j) drop_wall_times(v);
  }
}
std::string without_column(const std::string& csv, const std::string& column) {
  std::istringstream in(csv);
  std::string line, out;
  int drop = -1;
  for (bool header = true; std::getline(in, line); header = false) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (header)
      for (size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == column) drop = static_cast<int>(k);
    for (size_t k = 0; k < cells.size(); ++k)
      if (static_cast<int>(k) != drop) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}
// Every file of a run tree, relative path -> content with wall times removed.
std::map<std::string, std::string> tree(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == ".shaker.lock") continue;  // holds the writer's PID
    std::string rel = fs::relative(e.path(), dir).string(), text = slurp(e.path());
    if (e.path().extension() == ".json") {
      auto j = nlohmann::json::parse(text);
      drop_wall_times(j);
      text = j.dump();
    } else if (e.path().extension() == ".csv") {
      text = without_column(text, "wall_seconds");
    }
    files[rel] = text;
  }
  return files;
}
std::string without_times(const std::string& stdout_text) {
  return std::regex_replace(stdout_text, std::regex(R"(\([0-9.e+-]+ s\))"), "(t s)");
}

void check_same_tree(const std::string& a, const std::string& b) {
  auto ta = tree(a), tb = tree(b);
  REQUIRE(ta.size() == tb.size());
  for (const auto& [name, text] : ta) {
    INFO(name);
    REQUIRE(tb.count(name));
    CHECK(tb[name] == text);
  }
}

const std::string sweep_args =
    std::string("sweep ") + SHAKER_SOURCE_DIR + "/scenes/tiny.ini --gammas 2,1,0.7 --seeds 1,2,3";

}  // namespace

TEST_CASE("sweep --jobs 2 writes the serial command's output, seed for seed bit for bit",
          "[scale][two_cores][threads]") {
  std::string serial = temp("serial"), parallel = temp("jobs2");
  Result a = shell(shaker(sweep_args + " --jobs 1 --out " + serial));
  Result b = shell(shaker(sweep_args + " --jobs 2 --out " + parallel));
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  CHECK(without_times(a.out) == without_times(b.out));
  CHECK(fs::exists(serial + "/sweeps.csv"));
  CHECK(fs::exists(serial + "/seed_3/point_02_Gamma_0.700/final.xyz"));
  check_same_tree(serial, parallel);
  fs::remove_all(serial);
  fs::remove_all(parallel);
}

#ifdef SHAKER_MPIEXEC
// As root, Open MPI refuses to start without the first two variables. The third makes a waiting rank yield
// its core: beside another suite on the same two cores (a mutation run) busy-polling ranks took 20 minutes.
const std::string mpirun = std::string(
                               "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                               "OMPI_MCA_mpi_yield_when_idle=1 ") +
                           SHAKER_MPIEXEC + " -np 2 ";

TEST_CASE("mpirun -np 2 sweep: rank 0 writes the serial command's output", "[scale][mpi][two_cores]") {
  std::string serial = temp("mpi_serial"), ranks = temp("mpi_ranks");
  Result a = shell(shaker(sweep_args + " --jobs 1 --out " + serial));
  Result b = shell(mpirun + shaker(sweep_args + " --jobs 1 --out " + ranks));
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  CHECK(without_times(a.out) == without_times(b.out));  // printed once, by rank 0
  check_same_tree(serial, ranks);
  // Without a distributing subcommand, several ranks would run one simulation twice: refused.
  CHECK(shell(mpirun + shaker("run default")).status == 2);
  fs::remove_all(serial);
  fs::remove_all(ranks);
}

TEST_CASE("mpirun -np 2: a refusal on one rank stops every rank before any work", "[scale][mpi][two_cores]") {
  // Rank 0 alone takes the directory's lock. Held by another process, rank 0 refused and left while rank 1
  // ran its seeds into the locked directory and then waited for rank 0 forever; the same when rank 1 alone
  // refused (a seed's checkpoint that rank 0 had already written, on a loaded machine).
  const std::string dir = temp("mpi_refused");
  fs::create_directories(dir);
  for (const std::string& command :
       {sweep_args, std::string("phase-diagram ") + SHAKER_SOURCE_DIR +
                        "/scenes/tiny.ini --rho 0.3 --nu 70 --seeds 1,2 --gammas 1"}) {
    INFO(command);
    // The lock held for 6 s from outside; the command has 25 s (the old code waited until killed: 124).
    Result r =
        shell("exec 2>&1; flock " + dir + "/.shaker.lock sleep 6 >/dev/null 2>&1 & sleep 1; timeout 25 env " +
              mpirun + shaker(command + " --jobs 1 --out " + dir) + "; exit $?");
    CHECK(r.status == 2);
    CHECK(r.out.find("in use by another shaker process") != std::string::npos);
    for (const auto& entry : fs::directory_iterator(dir))  // nothing but the lock file
      CHECK(entry.path().filename() == ".shaker.lock");
  }
  fs::remove_all(dir);
}

TEST_CASE("mpirun -np 2 phase-diagram equals the serial one", "[scale][mpi][two_cores]") {
  std::string grid = std::string("phase-diagram ") + SHAKER_SOURCE_DIR + "/scenes/tiny.ini " +
                     GENERATE(std::string("--rho 0.3,0.45 --nu 60,80"),
                              std::string("--vary gamma_n=150,300 --vary gamma_s=0,100")) +
                     " --seeds 1 --gammas 2,1,0.8,0.6";
  INFO(grid);
  std::string serial = temp("pd_serial"), ranks = temp("pd_ranks");
  REQUIRE(shell(shaker(grid + " --jobs 1 --out " + serial)).status == 0);
  REQUIRE(shell(mpirun + shaker(grid + " --jobs 1 --out " + ranks)).status == 0);
  fs::remove(serial + "/phase_diagram.png");  // the figure's bytes carry no numbers of their own
  fs::remove(ranks + "/phase_diagram.png");
  fs::remove(serial + "/phase_diagram.gp");  // names its own directory
  fs::remove(ranks + "/phase_diagram.gp");
  check_same_tree(serial, ranks);
  fs::remove_all(serial);
  fs::remove_all(ranks);
}
#endif

TEST_CASE("phase-diagram on a tiny grid writes its table, JSON and map", "[scale][two_cores]") {
  std::string out = temp("pd");
  Result r = shell(shaker(std::string("phase-diagram ") + SHAKER_SOURCE_DIR +
                          "/scenes/tiny.ini --rho 0.3,0.6 --nu 50,70 --seeds 1,2 --gammas 2,1.2,1,0.8,0.6 "
                          "--out " +
                          out));
  REQUIRE(r.status == 0);
  std::ifstream csv(out + "/phase_diagram.csv");
  std::string line;
  std::getline(csv, line);
  CHECK(line == "rho,nu,Gamma_c,Gamma_c_err,seeds_fitted,seeds_failed,below_schedule");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    double rho, nu, gc, err;
    int fitted, failed, below;
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%d,%d,%d", &rho, &nu, &gc, &err, &fitted, &failed,
                        &below) == 7);
    CHECK(below == (gc < 0.6 ? 1 : 0));  // flagged when the intercept lies below the last Gamma swept
    CHECK((rho == 0.3 || rho == 0.6));
    CHECK((nu == 50 || nu == 70));
    // The 64-sphere layer's gas dies between Gamma = 1.2 and 0.6 at these points; its fit lands below.
    CHECK(gc > 0.2);
    CHECK(gc < 1.2);
    CHECK(err > 0);
    CHECK(fitted == 2);
    CHECK(failed == 0);
  }
  CHECK(rows == 4);
  auto j = nlohmann::json::parse(slurp(out + "/phase_diagram.json"));
  CHECK(j["points"].size() == 4);
  std::string png = slurp(out + "/phase_diagram.png");
  REQUIRE(png.size() > 1000);
  CHECK(png.substr(1, 3) == "PNG");
  // Seeds are fitted separately: 8 sweeps.
  std::ifstream sweeps(out + "/sweeps.csv");
  rows = -1;
  while (std::getline(sweeps, line)) ++rows;
  CHECK(rows == 8);
  // A second run into the same directory would overwrite a finished diagram: refused.
  CHECK(shell(shaker("phase-diagram default --out " + out)).status == 2);
  fs::remove_all(out);
}

TEST_CASE("a failing grid point is reported with its parameters and the others keep their results",
          "[scale][two_cores]") {
  // At 5 Hz, Gamma = 6 means 6 cm amplitude: impacts too fast for Y = 1e7, the overlap watchdog stops it.
  std::string out = temp("pd_fail");
  Result r =
      shell(shaker(std::string("phase-diagram ") + SHAKER_SOURCE_DIR +
                   "/scenes/tiny.ini --rho 0.4 --nu 5,70 --seeds 1 --gammas 6,1,0.8,0.6 --out " + out));
  CHECK(r.status == 3);
  std::string sweeps = slurp(out + "/sweeps.csv");
  CHECK(sweeps.find("soft rho 0.4 nu 5 seed 1,soft,0.4,5,1,failed") != std::string::npos);
  CHECK(sweeps.find("watchdog") != std::string::npos);
  CHECK(sweeps.find("soft rho 0.4 nu 70 seed 1,soft,0.4,70,1,ok") != std::string::npos);
  CHECK(fs::exists(out + "/rho_0.4_nu_70/seed_1/fit.json"));
  CHECK(fs::exists(out + "/phase_diagram.png"));
  fs::remove_all(out);
}

TEST_CASE("phase-diagram --vary: a map over any two keys, each point the sweep with its keys set",
          "[scale][two_cores]") {
  const std::string tiny = std::string(SHAKER_SOURCE_DIR) + "/scenes/tiny.ini",
                    gammas = " --seeds 1 --gammas 2,1.2,1,0.8,0.6 --jobs 1";
  std::string out = temp("pd_vary"), single = temp("pd_single");
  REQUIRE(shell(shaker("phase-diagram " + tiny + " --vary gamma_n=100,300 --vary gamma_s=0,100" + gammas +
                       " --out " + out))
              .status == 0);
  std::istringstream csv(slurp(out + "/phase_diagram.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line == "gamma_n,gamma_s,Gamma_c,Gamma_c_err,seeds_fitted,seeds_failed,below_schedule");
  // The first key runs fastest.
  for (const char* point : {"100,0,", "300,0,", "100,100,", "300,100,"}) {
    REQUIRE(std::getline(csv, line));
    CHECK(line.rfind(point, 0) == 0);
  }
  CHECK_FALSE(std::getline(csv, line));
  auto j = nlohmann::json::parse(slurp(out + "/phase_diagram.json"));
  CHECK(j["keys"] == nlohmann::json({"gamma_n", "gamma_s"}));
  CHECK(j["points"][1]["gamma_n"] == 300);
  CHECK(j["points"][1]["gamma_s"] == 0);
  CHECK(slurp(out + "/sweeps.csv").rfind("label,backend,gamma_n,gamma_s,seed,status,", 0) == 0);
  CHECK(slurp(out + "/phase_diagram.png").substr(1, 3) == "PNG");
  // A grid point is exactly the sweep of a scene with those keys set: the keys really reach the scene.
  REQUIRE(shell(shaker("sweep " + tiny + " --set gamma_n=300 --set gamma_s=0" + gammas + " --out " + single))
              .status == 0);
  check_same_tree(single + "/seed_1", out + "/gamma_n_300_gamma_s_0/seed_1");
  fs::remove_all(out), fs::remove_all(single);

  // One key: a curve, one key column.
  REQUIRE(
      shell(shaker("phase-diagram " + tiny + " --backend ed --vary e=0.8,0.95" + gammas + " --out " + out))
          .status == 0);
  std::istringstream curve(slurp(out + "/phase_diagram.csv"));
  std::getline(curve, line);
  CHECK(line == "e,Gamma_c,Gamma_c_err,seeds_fitted,seeds_failed,below_schedule");
  int rows = 0;
  while (std::getline(curve, line)) ++rows;
  CHECK(rows == 2);
  CHECK(fs::exists(out + "/e_0.8/seed_1/fit.json"));
  CHECK(slurp(out + "/phase_diagram.png").substr(1, 3) == "PNG");
  fs::remove_all(out);
}

// Starts `command` in the background; its process id.
pid_t start_background(const std::string& command, const std::string& pid_file) {
  REQUIRE(std::system((command + " >/dev/null 2>&1 & echo $! > " + pid_file).c_str()) == 0);
  std::ifstream in(pid_file);
  pid_t pid = 0;
  in >> pid;
  REQUIRE(pid > 0);
  return pid;
}
bool running(pid_t pid) {
  return kill(pid, 0) == 0;
}

// A unit's sweep.csv and fit.json are on disk when it finishes, not when the whole command does: a rank or
// process killed later keeps what it finished. The quick unit (N = 64) ends long before the slow one (N =
// 600: about a second here, ten times that under the sanitizers).
void check_units_written_as_they_finish(const std::string& launcher, const std::string& jobs) {
  const std::string out = temp("as_they_finish"), pid_file = out + ".pid";
  const std::string command =
      launcher + shaker(std::string("phase-diagram ") + SHAKER_SOURCE_DIR +
                        "/scenes/tiny.ini --vary N=600,64 --seeds 1 --gammas 2,1,0.8,0.6 "
                        "--set equilibrate_cycles=20 --set average_cycles=30 " +
                        jobs + " --out " + out);
  const pid_t pid = start_background(command, pid_file);
  const std::string quick = out + "/N_64/seed_1/fit.json", slow = out + "/N_600/seed_1/fit.json";
  for (int k = 0; k < 60000 && !fs::exists(quick) && running(pid); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  CHECK(fs::exists(quick));
  CHECK_FALSE(fs::exists(slow));  // still running
  CHECK(running(pid));
  CHECK(nlohmann::json::parse(slurp(quick)).contains("gamma_c"));
  for (int k = 0; k < 6000 && running(pid); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  CHECK(fs::exists(out + "/phase_diagram.csv"));
  fs::remove_all(out), fs::remove(pid_file);
}

TEST_CASE("each sweep's results are on disk as soon as it finishes (two threads)",
          "[scale][two_cores][threads]") {
  check_units_written_as_they_finish("", "--jobs 2");
}
#ifdef SHAKER_MPIEXEC
TEST_CASE("each rank writes its sweeps as they finish (mpirun -np 2)", "[scale][mpi][two_cores]") {
  check_units_written_as_they_finish(mpirun, "--jobs 1");
}
#endif

TEST_CASE("a job array's parts and --collect give the single command's phase diagram", "[scale][two_cores]") {
  const std::string grid = std::string("phase-diagram ") + SHAKER_SOURCE_DIR +
                           "/scenes/tiny.ini --rho 0.3,0.45 --nu 60,80 --seeds 1,2 --gammas 2,1,0.8,0.6";
  std::string whole = temp("array_whole"), parts = temp("array_parts");
  REQUIRE(shell(shaker(grid + " --jobs 1 --out " + whole)).status == 0);
  for (int k = 0; k < 3; ++k)
    REQUIRE(shell(shaker(grid + " --part " + std::to_string(k) + "/3 --jobs 1 --out " + parts)).status == 0);
  CHECK_FALSE(fs::exists(parts + "/phase_diagram.csv"));  // parts write their sweeps only
  REQUIRE(shell(shaker(grid + " --collect --out " + parts)).status == 0);
  CHECK(slurp(whole + "/phase_diagram.csv") == slurp(parts + "/phase_diagram.csv"));
  CHECK(slurp(whole + "/sweeps.csv") == slurp(parts + "/sweeps.csv"));
  // A part that has not run leaves its sweeps missing: collected as failures, named, exit 3.
  fs::remove_all(parts + "/rho_0.3_nu_80/seed_2");
  Result r = shell(shaker(grid + " --collect --out " + parts));
  CHECK(r.status == 3);
  CHECK(slurp(parts + "/sweeps.csv").find("soft rho 0.3 nu 80 seed 2,soft,0.3,80,2,failed") !=
        std::string::npos);
  CHECK(shell(shaker(grid + " --part 3/3 --out " + parts)).status == 2);
  fs::remove_all(whole);
  fs::remove_all(parts);
}

TEST_CASE("a job array over --vary keys collects to the single command's map", "[scale][two_cores]") {
  const std::string grid =
      std::string("phase-diagram ") + SHAKER_SOURCE_DIR +
      "/scenes/tiny.ini --vary gamma_s=0,100 --vary nu=60,80 --seeds 1 --gammas 2,1,0.8,0.6";
  std::string whole = temp("vary_whole"), parts = temp("vary_parts");
  REQUIRE(shell(shaker(grid + " --jobs 1 --out " + whole)).status == 0);
  for (int k = 0; k < 2; ++k)
    REQUIRE(shell(shaker(grid + " --part " + std::to_string(k) + "/2 --jobs 1 --out " + parts)).status == 0);
  REQUIRE(shell(shaker(grid + " --collect --out " + parts)).status == 0);
  CHECK(slurp(whole + "/phase_diagram.csv") == slurp(parts + "/phase_diagram.csv"));
  CHECK(slurp(whole + "/sweeps.csv") == slurp(parts + "/sweeps.csv"));
  CHECK(fs::exists(parts + "/gamma_s_100_nu_80/seed_1/fit.json"));
  fs::remove_all(whole);
  fs::remove_all(parts);
}

TEST_CASE("collecting refuses parts of another backend or scene, and a missing directory", "[scale]") {
  const std::string grid = std::string("phase-diagram ") + SHAKER_SOURCE_DIR +
                           "/scenes/tiny.ini --rho 0.3 --nu 60 --seeds 1 --gammas 2,1,0.8,0.6";
  const std::string parts = temp("collect_foreign");
  REQUIRE(shell(shaker(grid + " --part 0/1 --jobs 1 --out " + parts)).status == 0);
  // The soft fit is not collected as an event-driven one (it was labelled "ed"), nor with another N.
  auto with_errors = [](const std::string& command) { return shell("(" + command + " 2>&1)"); };
  Result r = with_errors(shaker(grid + " --backend ed --collect --out " + parts));
  CHECK(r.status == 3);
  CHECK(r.out.find("is a sweep of backend soft (not ed)") != std::string::npos);
  CHECK(slurp(parts + "/sweeps.csv").find("ed rho 0.3 nu 60 seed 1,ed,0.3,60,1,failed") != std::string::npos);
  r = with_errors(shaker(grid + " --set N=50 --collect --out " + parts));
  CHECK(r.status == 3);
  CHECK(r.out.find("is a sweep of another scene") != std::string::npos);
  // Nothing to draw: said so, and no empty figure is left.
  CHECK(r.out.find("no grid point has a Gamma_c, so no figure") != std::string::npos);
  CHECK_FALSE(fs::exists(parts + "/phase_diagram.png"));
  r = with_errors(shaker(grid + " --collect --out " + parts + "_absent"));
  CHECK(r.status == 2);
  CHECK(r.out.find("is not a directory") != std::string::npos);
  CHECK_FALSE(fs::exists(parts + "_absent"));
  fs::remove_all(parts);
}
