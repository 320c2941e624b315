#include "apps/cli_options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "apps/backend_registry.hpp"
#include "apps/shipped_scenes.hpp"
#include "apps/sweep_jobs.hpp"
#include "apps/world.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/scene_warnings.hpp"
#include "core/xyz_io.hpp"

namespace po = boost::program_options;

namespace shaker {

namespace {
Scene scene_named(const std::string& path, const std::vector<std::string>& overrides) {
  if (path == "default") return default_scene(overrides);
  // A shipped scene's name, unless a file of that name is here.
  if (!std::filesystem::exists(path))
    for (const auto& shipped : shipped_scenes())
      if (path == shipped.name) return scene_from_text(shipped.text, path + ".ini (shipped)", overrides);
  return load_scene(path, overrides);
}
}  // namespace

Scene scene_from_argument(const std::string& path, const std::vector<std::string>& overrides) {
  Scene scene = scene_named(path, overrides);
  if (world::rank() == 0)
    for (const std::string& warning : scene_warnings(scene))
      std::cerr << "shaker: warning: " << warning << "\n";
  return scene;
}

void warn_if_plate_too_fast(const std::string& backend, const Scene& scene, double gamma_max) {
  if (world::rank() != 0) return;
  if (const auto warning = drive_warning(backend, scene, gamma_max))
    std::cerr << "shaker: warning: " << *warning << "\n";
}

double sweep_gamma_max(const Scene& scene, const SweepOptions& options) {
  if (options.mode != SweepMode::quasistatic || options.gammas.empty()) return scene.Gamma;
  return *std::max_element(options.gammas.begin(), options.gammas.end());
}

std::string shipped_scene_names() {
  std::string names = "default";
  for (const auto& shipped : shipped_scenes()) names += std::string(", ") + shipped.name;
  return names;
}

Parsed parse(const std::vector<std::string>& args, po::options_description& desc, const std::string& usage) {
  po::positional_options_description pos;
  pos.add("scene", 1);
  Parsed p;
  po::store(po::command_line_parser(args).options(desc).positional(pos).run(), p.vm);
  if (p.vm.count("help")) {
    if (world::rank() == 0) std::cout << usage << "\n" << desc << "\n";
    p.help = true;
    return p;
  }
  po::notify(p.vm);
  return p;
}

void add_scene_options(po::options_description& desc) {
  desc.add_options()("help,h", "show this help")(
      "scene", po::value<std::string>()->default_value("default"),
      ("scene file, or a shipped scene's name: " + shipped_scene_names() + " (default: the paper's)")
          .c_str())("set", po::value<std::vector<std::string>>()->composing(),
                    "override a scene key: --set KEY=VALUE");
}

std::vector<std::string> overrides_of(const po::variables_map& vm) {
  return vm.count("set") ? vm["set"].as<std::vector<std::string>>() : std::vector<std::string>{};
}

namespace {
// The offset of the first byte that breaks UTF-8 (overlong forms and surrogates included), or npos.
size_t invalid_utf8_at(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    const int more = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
    if (more < 0 || i + more > s.size() - 1) return i;  // unknown lead byte, or cut off at the end
    unsigned code = more == 0 ? c : c & (0x3f >> more);
    for (int k = 1; k <= more; ++k) {
      const unsigned char t = s[i + k];
      if ((t >> 6) != 0x2) return i;
      code = (code << 6) | (t & 0x3f);
    }
    const unsigned least[] = {0, 0x80, 0x800, 0x10000};
    if (code < least[more] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return i;
    i += 1 + more;
  }
  return std::string::npos;
}
}  // namespace

std::string output_path(const std::string& option, const std::string& path) {
  if (path.empty()) return path;  // no output asked for
  if (const size_t at = invalid_utf8_at(path); at != std::string::npos) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(path[at]));
    throw InputError(option + ": not valid UTF-8 (byte " + byte + " at offset " + std::to_string(at) +
                     "), which the JSON records cannot hold; allowed: UTF-8 paths");
  }
  for (const auto& part : std::filesystem::path(path))
    if (part.string().size() > 255)
      throw InputError(option + ": a path component of " + std::to_string(part.string().size()) +
                       " bytes; allowed: at most 255 (the file system's limit)");
  if (std::filesystem::absolute(path).string().size() > 4000)
    throw InputError(option + ": " + std::to_string(std::filesystem::absolute(path).string().size()) +
                     " bytes as an absolute path; allowed: at most 4000");
  return path;
}

void refuse_other_outputs(const std::string& out, const std::string& own) {
  namespace fs = std::filesystem;
  if (out.empty() || !fs::is_directory(out)) return;
  const std::pair<const char*, std::vector<const char*>> kinds[] = {
      {"run", {"summary.json", "checkpoint.bin"}},
      {"comparison", {"soft/summary.json", "ed/summary.json"}},
      {"sweep", {"sweeps.csv", "seed_1"}},
      {"phase diagram", {"phase_diagram.csv"}},
      {"reproduction", {"reproduce_complete.txt"}}};
  for (const auto& [kind, markers] : kinds) {
    if (own == kind) continue;
    for (const char* marker : markers)
      if (fs::exists(fs::path(out) / marker))
        throw InputError("--out " + out + ": holds a " + kind + " (" + marker + "), not a " + own +
                         "; choose another directory");
  }
}

std::string run_output_dir(const std::string& option, const std::string& given) {
  if (given.empty()) return given;
  const std::string out = output_path(option, given);
  refuse_other_outputs(out, "run");
  if (std::filesystem::exists(out + "/summary.json"))
    throw InputError(option + " " + out + ": holds a complete run already; choose another directory");
  if (std::filesystem::exists(out + "/checkpoint.bin"))
    throw InputError(option + " " + out + ": holds an unfinished run; continue it with shaker resume " + out +
                     " or choose another directory");
  return out;
}

std::string overrides_note(const po::variables_map& vm) {
  std::string keys;
  for (const std::string& kv : overrides_of(vm)) keys += (keys.empty() ? " except --set " : ", ") + kv;
  return keys;
}

State initial_from(const po::variables_map& vm, const Scene& scene) {
  if (!vm.count("initial")) return initial_state(scene);
  std::string file = vm["initial"].as<std::string>();
  State initial = read_xyz_file(file);
  validate_state(initial, scene, file);
  return initial;
}

std::vector<double> number_list(const std::string& text, const std::string& option) {
  // Each item as a scene file reads a number (decimal or exponent, an optional '+'; no hex, no inf, no nan),
  // with spaces around it ignored, so that "1, 0.8" and "1 ,0.8" are the same list.
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t first = item.find_first_not_of(' '), last = item.find_last_not_of(' ');
    const std::string trimmed = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    const char* begin = trimmed.data() + (trimmed.size() > 1 && trimmed[0] == '+' ? 1 : 0);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(begin, trimmed.data() + trimmed.size(), v);
    if (trimmed.empty() || ec != std::errc() || ptr != trimmed.data() + trimmed.size() || !std::isfinite(v))
      throw InputError(option + " " + text + ": '" + item +
                       "' is not a number (expected a comma-separated list of decimals such as 0.8 or 1e-3)");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(option + ": empty list");
  return out;
}

std::vector<long long> seed_list(const std::string& text) {
  std::vector<long long> seeds;
  for (double v : number_list(text, "--seeds")) {
    // The scene's range for seed (core/scene.cpp): GSL's mt19937 keeps 32 bits and takes 0 as 4357.
    if (v < 1 || v != std::floor(v) || v > 4294967295.0)
      throw InputError("--seeds " + text + ": " + exact_value(v) +
                       " is not a seed; allowed: integers from 1 to 4294967295");
    const long long seed = static_cast<long long>(v);
    // A repeated seed is the same run twice: it would shrink the error over seeds, and two jobs would
    // write one directory.
    if (std::find(seeds.begin(), seeds.end(), seed) != seeds.end())
      throw InputError("--seeds " + text + ": seed " + std::to_string(seed) + " is given twice");
    seeds.push_back(seed);
  }
  return seeds;
}

SweepOptions sweep_options_from(const boost::program_options::variables_map& vm) {
  SweepOptions o;
  std::string mode = vm["mode"].as<std::string>();
  if (mode == "ramp")
    o.mode = SweepMode::ramp;
  else if (mode == "up_ramp")
    o.mode = SweepMode::up_ramp;
  else if (mode != "quasistatic")
    throw InputError("--mode " + mode + ": allowed values: quasistatic, ramp, up_ramp");
  if (vm.count("ramp-low")) {
    o.gamma_min = vm["ramp-low"].as<double>();
    if (!(o.gamma_min >= 0 && o.gamma_min <= 100))
      throw InputError("--ramp-low " + exact_value(o.gamma_min) + ": allowed range [0, 100]");
  }
  o.gammas = vm.count("gammas") ? number_list(vm["gammas"].as<std::string>(), "--gammas")
                                : (vm.count("quick") ? quick_sweep_gammas() : default_sweep_gammas());
  for (double g : o.gammas)
    if (!(g >= 0 && g <= 100)) throw InputError("--gammas: Gamma " + exact_value(g) + " outside [0, 100]");
  // Not refused (a down-and-up list measures hysteresis), but said, since it is rarely meant.
  for (size_t k = 1; k < o.gammas.size(); ++k)
    if (o.gammas[k] >= o.gammas[k - 1] && world::rank() == 0) {
      std::cerr << "warning: --gammas does not fall at " << exact_value(o.gammas[k - 1]) << " -> "
                << exact_value(o.gammas[k])
                << ": each point starts from the previous one's state, so this part is measured going up\n";
      break;
    }
  return o;
}

void add_sweep_options(boost::program_options::options_description& desc,
                       const std::string& default_schedule) {
  desc.add_options()("backend,b", po::value<std::string>()->default_value("soft"), "soft or ed")(
      "mode", po::value<std::string>()->default_value("quasistatic"),
      "quasistatic (each Gamma from the previous state), ramp (the paper's A/A0 = 1 - t/tau) or up_ramp "
      "(Gamma rising from --ramp-low to the scene's Gamma at the rate Gamma/tau)")(
      "ramp-low", po::value<double>(),
      "the ramps' low end: the ramp stops below it, the up_ramp starts from it (0.5)")(
      "gammas", po::value<std::string>(),
      ("comma-separated Gamma schedule, descending (default: " + default_schedule + ")").c_str())(
      "quick", "the short schedule (13 points)")(
      "jobs,j", po::value<int>(),
      "parallel sweeps per process (default: all cores, shared among the MPI ranks on a node)");
}

int jobs_from(const boost::program_options::variables_map& vm) {
  int jobs = vm.count("jobs") ? vm["jobs"].as<int>() : default_threads_per_rank();
  if (jobs < 1 || jobs > 1024)
    throw InputError("--jobs " + std::to_string(jobs) + ": allowed range [1, 1024]");
  return jobs;
}

}  // namespace shaker
