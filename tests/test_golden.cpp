// Golden outputs: every shipped scene on both backends, the laws, a sweep of each kind, a phase diagram and
// `reproduce --quick`, compared byte for byte with the files under tests/golden/; a failure names the file
// and shows its first differing lines. A refactor must leave them
// alone; a change meant to move numbers regenerates them (scripts/update_golden) and says why in its commit.
//
// What legitimately differs between two runs is normalised away before comparing: wall-clock times, the
// command line, the build block, summary.json's speed, a CSV's wall_seconds column, and the temporary
// directory's name. Files over 24 KiB are compared by 64-bit FNV-1a digests of 16-line blocks and their size,
// so that the repository holds no megabytes of coordinates.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct GoldenCase {
  std::string name;
  std::string args;              // {OUT} is the case's output directory, {SCENES} the shipped scenes folder
  bool skip_point_dirs = false;  // the sweeps' point directories are checked by the sweep cases
  bool sort_stdout = false;      // progress lines of parallel units arrive in completion order
};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

void strip_volatile_keys(nlohmann::json& j) {
  if (j.is_object()) {
    for (const char* key : {"wall_seconds", "speed", "command", "build"}) j.erase(key);
    for (auto& [key, value] : j.items()) strip_volatile_keys(value);
  } else if (j.is_array()) {
    for (auto& value : j) strip_volatile_keys(value);
  }
}

// Wall times appear in text as "(14 s", "[5 s]" or on lines that name the wall clock.
std::string normalise_text(const std::string& text, const std::string& out_dir) {
  static const std::regex seconds(R"(([\[(])[0-9][0-9.eE+-]* s\b)");
  std::istringstream in(replace_all(replace_all(text, out_dir, "OUT"), SHAKER_SOURCE_DIR, "SRC"));
  std::string result;
  for (std::string line; std::getline(in, line);) {
    // Wall times, and the plain progress lines a slow build prints every --progress-every seconds.
    if (line.rfind("wall", 0) == 0 || line.find("wall seconds") != std::string::npos ||
        line.rfind("progress: ", 0) == 0)
      continue;
    result += std::regex_replace(line, seconds, "$1T s") + "\n";
  }
  return result;
}

// A CSV's wall_seconds column, dropped from rows that have the header's field count.
std::string without_wall_column(const std::string& csv) {
  auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    for (std::string f; std::getline(in, f, ',');) out.push_back(f);
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
  };
  std::istringstream in(csv);
  std::string header, result;
  std::getline(in, header);
  const auto names = fields(header);
  const auto wall = std::find(names.begin(), names.end(), "wall_seconds");
  if (wall == names.end()) return csv;
  const size_t drop = wall - names.begin();
  for (std::string line = header;;) {
    auto row = fields(line);
    if (row.size() == names.size()) row.erase(row.begin() + drop);
    std::string joined;
    for (size_t k = 0; k < row.size(); ++k) joined += (k ? "," : "") + row[k];
    result += (row.size() + 1 == names.size() ? joined : line) + "\n";
    if (!std::getline(in, line)) break;
  }
  return result;
}

std::string normalise(const fs::path& file, const std::string& content, const std::string& out_dir) {
  const std::string ext = file.extension().string();
  if (ext == ".csv") return without_wall_column(content);
  if (ext == ".json") {
    nlohmann::json j = nlohmann::json::parse(content);
    strip_volatile_keys(j);
    return normalise_text(j.dump(2), out_dir);
  }
  if (ext == ".md" || ext == ".gp" || file.filename() == "stdout.txt")
    return normalise_text(content, out_dir);
  return content;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A large file's digest: one line per block of kDigestBlock lines, so that a failure can say where the
// file first differs and show those lines.
constexpr size_t kDigestBlock = 16;
std::string digest(const std::string& text) {
  const auto lines = lines_of(text);
  std::string out;
  for (size_t first = 0; first < lines.size(); first += kDigestBlock) {
    const size_t last = std::min(lines.size(), first + kDigestBlock);
    unsigned long long h = 1469598103934665603ull;
    for (size_t k = first; k < last; ++k)
      for (unsigned char c : lines[k] + "\n") h = (h ^ c) * 1099511628211ull;
    char buf[96];
    std::snprintf(buf, sizeof buf, "lines %zu-%zu fnv1a64 %016llx\n", first + 1, last, h);
    out += buf;
  }
  return out + "size " + std::to_string(text.size()) + "\n";
}

// Where a produced file first departs from its golden copy, with the lines around it. For a digest, the
// golden lines are not stored: the block's range and the produced lines in it.
std::string first_difference(const std::string& expected, const std::string& produced,
                             const std::string* produced_text) {
  const auto want = lines_of(expected), got = lines_of(produced);
  size_t k = 0;
  while (k < want.size() && k < got.size() && want[k] == got[k]) ++k;
  auto line = [](const std::vector<std::string>& v, size_t at) {
    return at < v.size() ? v[at] : std::string("(end of file)");
  };
  std::ostringstream out;
  if (produced_text) {
    const auto text = lines_of(*produced_text);
    const size_t first = k * kDigestBlock, last = std::min(text.size(), first + kDigestBlock);
    out << "first differing block: lines " << first + 1 << "-" << last << " (golden " << line(want, k)
        << "); produced lines there:\n";
    for (size_t m = first; m < last; ++m) out << "  " << m + 1 << ": " << text[m] << "\n";
    return out.str();
  }
  out << "first difference at line " << k + 1 << "\n";
  for (size_t m = k >= 2 ? k - 2 : 0; m < k; ++m) out << "    " << m + 1 << ": " << want[m] << "\n";
  out << "  golden   " << k + 1 << ": " << line(want, k) << "\n";
  out << "  produced " << k + 1 << ": " << line(got, k) << "\n";
  return out.str();
}

struct Tree {
  std::map<std::string, std::string> files;  // relative path -> normalised text, or its digest
  std::map<std::string, std::string> large;  // digested files' normalised text, for the failure message
};

// Every comparable file under root, by relative path, normalised (large ones as digests).
Tree comparable_tree(const fs::path& root, bool skip_point_dirs) {
  Tree tree;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), root);
    const std::string ext = rel.extension().string();
    // Images, gnuplot's chatter, the directory lock (it holds the writer's PID), the extend file (it holds
    // the revision and the wall time; test_resume checks that extending from it equals the longer run) and
    // reproduce's completion marker (the wall time; test_cli_sweep checks what it does).
    if (ext == ".png" || rel.filename() == "gnuplot.log" || rel.filename() == ".shaker.lock" ||
        rel.filename() == "extend.bin" || rel.filename() == "reproduce_complete.txt")
      continue;
    if (skip_point_dirs && rel.string().find("point_") != std::string::npos) continue;
    std::string text = normalise(rel, read(entry.path()), root.string());
    if (text.size() > 24 * 1024) {
      tree.files[rel.string() + ".digest"] = digest(text);
      tree.large[rel.string() + ".digest"] = std::move(text);
    } else {
      tree.files[rel.string()] = std::move(text);
    }
  }
  return tree;
}

std::map<std::string, std::string> golden_tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  if (!fs::exists(root)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).string()] = read(entry.path());
  return files;
}

void check_golden(const GoldenCase& c) {
  INFO("golden case " << c.name << ": shaker " << c.args);
  const fs::path out =
      fs::temp_directory_path() / ("shaker_golden_" + std::to_string(getpid()) + "_" + c.name);
  fs::remove_all(out);
  fs::create_directories(out);
  std::string args = replace_all(replace_all(c.args, "{OUT}", out.string()), "{SCENES}",
                                 std::string(SHAKER_SOURCE_DIR) + "/scenes");
  std::string cmd = std::string(SHAKER_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe);
  std::string stdout_text;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) stdout_text.append(buf, n);
  const int status = pclose(pipe);
  INFO(stdout_text);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  if (c.sort_stdout) {
    std::istringstream in(normalise_text(stdout_text, out.string()));
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::sort(lines.begin(), lines.end());
    stdout_text.clear();
    for (const auto& line : lines) stdout_text += line + "\n";
  }
  write(out / "stdout.txt", stdout_text);

  const Tree tree = comparable_tree(out, c.skip_point_dirs);
  const auto& produced = tree.files;
  const fs::path golden_dir = fs::path(SHAKER_SOURCE_DIR) / "tests" / "golden" / c.name;
  if (const char* update = std::getenv("SHAKER_UPDATE_GOLDEN"); update && std::string(update) == "1") {
    fs::remove_all(golden_dir);
    for (const auto& [rel, text] : produced) write(golden_dir / rel, text);
  }
  const auto expected = golden_tree(golden_dir);
  REQUIRE_FALSE(expected.empty());
  std::set<std::string> names, golden_names;
  for (const auto& [rel, text] : produced) names.insert(rel);
  for (const auto& [rel, text] : expected) golden_names.insert(rel);
  CHECK(names == golden_names);
  for (const auto& [rel, text] : produced) {
    auto it = expected.find(rel);
    if (it == expected.end() || text == it->second) continue;
    auto large = tree.large.find(rel);
    FAIL_CHECK(
        "file " << rel << " differs from tests/golden/" << c.name << "/" << rel << "\n"
                << first_difference(it->second, text, large == tree.large.end() ? nullptr : &large->second));
  }
  fs::remove_all(out);
}

// Only what differs: paper.ini is the built-in default field for field (test_scene), paper_e095 places the
// default's layer, and every scene but paper_e095 keeps the default's contact law and time step.
const std::vector<std::string> kRunScenes = {"default",     "paper_e095", "ramp",
                                             "single_ball", "tiny",       "cluster"};
const std::vector<std::string> kLayerScenes = {"default", "ramp", "single_ball", "tiny", "cluster"};
const std::vector<std::string> kLawScenes = {"default", "paper_e095"};

std::string scene_path(const std::string& scene) {
  return scene == "default" ? "default" : "{SCENES}/" + scene + ".ini";
}

}  // namespace

TEST_CASE("golden: a short run of every shipped scene on both backends", "[golden]") {
  for (const std::string& scene : kRunScenes)
    for (const char* backend : {"soft", "ed"}) {
      // N = 200 keeps the files small; single_ball keeps its one sphere; tiny also writes snapshots.
      std::string n = scene == "single_ball" ? "" : " --set N=200";
      std::string snapshots = scene == "tiny" ? " --snapshot-every 5" : "";
      check_golden({"run_" + scene + "_" + backend,
                    "run " + scene_path(scene) + " --backend " + backend + n +
                        " --set equilibrate_cycles=5 --set average_cycles=10 --quiet --out {OUT}/run" +
                        snapshots});
    }
}

TEST_CASE("golden: initial states and contact laws of every shipped scene", "[golden]") {
  for (const std::string& scene : kLayerScenes) {
    std::string n = scene == "single_ball" ? "" : " --set N=200";
    check_golden({"init_" + scene, "init " + scene_path(scene) + n + " -o {OUT}/initial.xyz"});
  }
  for (const std::string& scene : kLawScenes) {
    check_golden({"laws_" + scene, "laws " + scene_path(scene) + " --json --measure"});
    check_golden({"laws_text_" + scene, "laws " + scene_path(scene)});
  }
}

TEST_CASE("golden: quasi-static and ramp sweeps on both backends", "[golden]") {
  for (const char* backend : {"soft", "ed"}) {
    check_golden({std::string("sweep_quasistatic_") + backend,
                  std::string("sweep {SCENES}/tiny.ini --backend ") + backend +
                      " --gammas 2,1.5,1,0.8,0.6 --seeds 1,2 --jobs 1 --out {OUT}/sweep"});
    check_golden({std::string("sweep_ramp_") + backend, std::string("sweep {SCENES}/ramp.ini --backend ") +
                                                            backend +
                                                            " --mode ramp --set N=200 --seeds 1 --jobs 1"
                                                            " --out {OUT}/sweep"});
  }
}

TEST_CASE("golden: compare and a small phase diagram", "[golden]") {
  check_golden({"compare_tiny", "compare {SCENES}/tiny.ini --out {OUT}/compare"});
  check_golden({"phase_diagram_tiny",
                "phase-diagram {SCENES}/tiny.ini --rho 0.3,0.463 --nu 50,70 --seeds 1"
                " --gammas 2,1,0.8,0.6 --jobs 1 --out {OUT}/pd",
                true});
}

TEST_CASE("golden: reproduce --quick (N = 400)", "[golden][long][two_cores]") {
  check_golden({"reproduce_quick", "reproduce --quick --jobs 2 --set N=400 --out {OUT}/rq", true, true});
}
