#include "core/json_records.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/build_info.hpp"
#include "core/error.hpp"
#include "core/run_fields.hpp"
#include "core/spring_dashpot.hpp"

#ifndef SHAKER_BUILD_TYPE
#define SHAKER_BUILD_TYPE "unknown"
#endif

namespace shaker {

namespace {

// summary.json's layout; raised when a key is renamed or removed (adding one keeps it). 2: the counters only
// under "counters" (1 repeated them at the top level); diagnostics and the backend's law in blocks apart.
constexpr int kSummarySchemaVersion = 2;

// The blocks summary.json, `run --json` and the Python run() share: counts as JSON integers, the measures as
// numbers, and the speed (core/run_fields' rates over the run's wall time).
void add_work(nlohmann::json& j, const RunSummary& r) {
  j["counters"] = nlohmann::json::object();
  for (const auto& [name, value] : r.counters) j["counters"][name] = value;
  j["diagnostics"] = nlohmann::json::object();
  for (const auto& [name, value] : r.diagnostics) j["diagnostics"][name] = value;
  j["law"] = nlohmann::json::object();
  for (const auto& [name, value] : r.law) j["law"][name] = value;
  j["speed"] = nlohmann::json::object();
  for (const auto& [rate, value] : measured_rates(r.counters, r.wall_seconds)) j["speed"][rate.json] = value;
}

nlohmann::json histogram_json(const Histogram& h) {
  return {{"centres", h.centres}, {"density", h.density}};
}

}  // namespace

std::string summary_json(const std::string& backend, const Scene& scene, const RunSummary& r,
                         const Histogram& vx_over_vrms, const Histogram& vz,
                         const std::string& command_line) {
  nlohmann::json j;
  j["schema_version"] = kSummarySchemaVersion;
  j["backend"] = backend;
  for (const RunField& f : run_fields())
    if (f.json) j[f.json] = f.value(r);
  j["samples"] = r.samples;
  add_work(j, r);
  j["seed"] = scene.seed;
  j["N"] = scene.N;
  j["scene"] = scene.raw;
  j["resolved"] = {{"R", scene.R},
                   {"m", scene.m},
                   {"g", scene.g},
                   {"Y", scene.Y},
                   {"gamma_n", scene.gamma_n},
                   {"gamma_s", scene.gamma_s},
                   {"nu", scene.nu},
                   {"Gamma", scene.Gamma},
                   {"A", scene.amplitude()},
                   {"rho", scene.rho},
                   {"L", scene.box_side()},
                   {"dt", time_step(scene)},
                   {"samples_per_cycle", scene.samples_per_cycle},
                   {"e", scene.e},
                   {"e_wall", scene.e_wall},
                   {"beta", scene.beta},
                   {"beta_wall", scene.beta_wall},
                   {"mu", std::isfinite(scene.mu) ? nlohmann::json(scene.mu) : nlohmann::json(nullptr)}};
  j["build"] = {{"version", program_version()},
                {"revision", git_revision()},
                {"type", SHAKER_BUILD_TYPE},
                {"compiler", __VERSION__}};
  j["command"] = command_line;
  j["histogram_vx_over_vrms"] = histogram_json(vx_over_vrms);
  j["histogram_vz"] = histogram_json(vz);
  return j.dump(2);
}

std::string run_summary_json(const RunSummary& r, const std::string& backend) {
  nlohmann::json j = {{"backend", backend}, {"samples", r.samples}};
  for (const RunField& f : run_fields())
    if (f.json) j[f.json] = f.value(r);
  add_work(j, r);
  return j.dump(2);
}

namespace {
// Gamma_c's systematic over the window family, the free-exponent fit and the collapse point (core/
// transition_markers.hpp); a marker that failed says so and has no numbers.
void add_markers(nlohmann::json& j, const TransitionMarkers& m) {
  const WindowSystematic& w = m.window;
  j["gamma_c_systematic"] = w.ok ? nlohmann::json(w.systematic) : nlohmann::json();
  j["window_family"] = {
      {"gamma_c_low", w.low}, {"gamma_c_high", w.high}, {"fits", w.fits}, {"windows", w.windows}};
  const PowerLawFit& p = m.power_law;
  j["power_law"] = {{"ok", p.ok}};
  if (p.ok)
    j["power_law"].update({{"gamma_c", p.gamma_c},
                           {"gamma_c_err", p.gamma_c_err},
                           {"exponent", p.exponent},
                           {"exponent_err", p.exponent_err},
                           {"amplitude", p.amplitude},
                           {"reduced_chi2", p.reduced_chi2},
                           {"points", p.points}});
  const FluctuationPeak& f = m.susceptibility_peak;
  j["susceptibility_peak"] = {{"ok", f.ok}};
  if (f.ok)
    j["susceptibility_peak"].update({{"gamma", f.gamma}, {"gamma_err", f.gamma_err}, {"height", f.height}});
  const CollapsePoint& c = m.collapse;
  j["collapse"] = {{"ok", c.ok}};
  if (c.ok)
    j["collapse"].update({{"gamma", c.gamma},
                          {"gamma_err", c.gamma_err},
                          {"p0_low", c.low_value},
                          {"p0_low_err", c.low_value_err}});
}
// add_markers' inverse; a fit.json from before the markers has none (each marker not ok).
void read_markers(const nlohmann::json& j, TransitionMarkers& m) {
  if (j.contains("gamma_c_systematic") && !j.at("gamma_c_systematic").is_null()) {
    m.window.ok = true, m.window.systematic = j.at("gamma_c_systematic").get<double>();
    const auto& f = j.at("window_family");
    m.window.low = f.at("gamma_c_low").get<double>(), m.window.high = f.at("gamma_c_high").get<double>();
    m.window.fits = f.at("fits").get<int>(), m.window.windows = f.at("windows").get<int>();
  }
  if (j.contains("power_law") && j.at("power_law").at("ok").get<bool>()) {
    const auto& p = j.at("power_law");
    PowerLawFit& f = m.power_law;
    f.ok = true, f.gamma_c = p.at("gamma_c").get<double>(), f.gamma_c_err = p.at("gamma_c_err").get<double>();
    f.exponent = p.at("exponent").get<double>(), f.exponent_err = p.at("exponent_err").get<double>();
    f.amplitude = p.at("amplitude").get<double>(), f.reduced_chi2 = p.at("reduced_chi2").get<double>();
    f.points = p.at("points").get<int>();
  }
  if (j.contains("susceptibility_peak") && j.at("susceptibility_peak").at("ok").get<bool>()) {
    const auto& f = j.at("susceptibility_peak");
    FluctuationPeak& p = m.susceptibility_peak;
    p.ok = true, p.gamma = f.at("gamma").get<double>(), p.gamma_err = f.at("gamma_err").get<double>();
    p.height = f.at("height").get<double>();
  }
  if (j.contains("collapse") && j.at("collapse").at("ok").get<bool>()) {
    const auto& c = j.at("collapse");
    CollapsePoint& p = m.collapse;
    p.ok = true, p.gamma = c.at("gamma").get<double>(), p.gamma_err = c.at("gamma_err").get<double>();
    p.low_value = c.at("p0_low").get<double>(), p.low_value_err = c.at("p0_low_err").get<double>();
  }
}
}  // namespace

std::string fit_json(const std::string& backend, const Scene& scene, const SweepResult& r) {
  nlohmann::json j = {{"backend", backend},
                      {"N", scene.N},
                      {"seed", scene.seed},
                      {"gamma_c", r.fit.gamma_c},
                      {"gamma_c_err", r.fit.gamma_c_err},
                      {"slope", r.fit.slope},
                      {"slope_err", r.fit.slope_err},
                      {"reduced_chi2", r.fit.reduced_chi2},
                      {"window", {r.fit.gamma_lo, r.fit.gamma_hi}},
                      {"fit_points", r.fit.points},
                      {"fit_ok", r.fit.ok},
                      {"wall_seconds", r.wall_seconds},
                      {"scene", scene.raw}};
  add_markers(j, r.markers);
  return j.dump(2);
}

namespace {
// A fit.json's document handed to `read`; any file that is not one is an InputError naming it.
template <class Read>
auto read_fit_file(const std::string& path, Read read) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read " + path);
  try {
    return read(nlohmann::json::parse(in));
  } catch (const std::exception& e) {
    throw InputError(path + ": not a fit.json of shaker (" + std::string(e.what()) + ")");
  }
}
}  // namespace

SweepResult read_fit_json(const std::string& path) {
  return read_fit_file(path, [](const nlohmann::json& j) {
    SweepResult r;
    CriticalFit& f = r.fit;
    f.ok = j.at("fit_ok").get<bool>();
    f.points = j.at("fit_points").get<int>();
    if (f.ok) {
      f.gamma_c = j.at("gamma_c").get<double>(), f.gamma_c_err = j.at("gamma_c_err").get<double>();
      f.slope = j.at("slope").get<double>(), f.slope_err = j.at("slope_err").get<double>();
      f.reduced_chi2 = j.at("reduced_chi2").get<double>();
      f.gamma_lo = j.at("window").at(0).get<double>(), f.gamma_hi = j.at("window").at(1).get<double>();
    }
    r.wall_seconds = j.at("wall_seconds").get<double>();
    read_markers(j, r.markers);
    return r;
  });
}

FitOrigin read_fit_origin(const std::string& path) {
  return read_fit_file(path, [](const nlohmann::json& j) {
    FitOrigin origin;
    for (const auto& [key, value] : j.at("scene").items())
      origin.scene_keys.push_back(key + "=" + value.get<std::string>());
    origin.backend = j.at("backend").get<std::string>();
    return origin;
  });
}

namespace {
// One point's RunSummary from its summary.json: every stored field by its JSON name (null: NaN), the
// samples and the two histograms; what the report does not read (counters, MSD, cluster sizes) stays empty.
RunSummary read_point_summary(const std::string& path, std::string& scene_gamma) {
  return read_fit_file(path, [&](const nlohmann::json& j) {
    RunSummary r;
    for (const RunField& f : run_fields())
      if (f.json && f.storage) {
        const nlohmann::json& v = j.at(f.json);
        *f.storage(r) = v.is_null() ? NAN : v.get<double>();
      }
    r.samples = j.at("samples").get<int>();
    for (auto [key, h] :
         {std::pair{"histogram_vx_over_vrms", &r.vx_histogram}, {"histogram_vz", &r.vz_histogram}}) {
      h->centres = j.at(key).at("centres").get<std::vector<double>>();
      h->density = j.at(key).at("density").get<std::vector<double>>();
    }
    scene_gamma = j.at("scene").contains("Gamma") ? j.at("scene").at("Gamma").get<std::string>() : "";
    return r;
  });
}
}  // namespace

SweepResult read_finished_sweep(const std::string& dir, SweepMode mode) {
  namespace fs = std::filesystem;
  std::vector<std::string> points;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string().rfind("point_", 0) == 0)
      points.push_back(e.path().string());
  std::sort(points.begin(), points.end());  // point_NN_...: the sweep's order
  SweepResult result;
  for (const std::string& p : points) {
    std::string scene_gamma;
    RunSummary run = read_point_summary(p + "/summary.json", scene_gamma);
    double gamma = run.gamma;
    if (mode == SweepMode::quasistatic) {
      if (scene_gamma.empty()) throw InputError(p + "/summary.json: a quasi-static point without its Gamma");
      gamma = std::stod(scene_gamma);  // the schedule's value as the scene key gave it, to the bit
    }
    result.points.push_back({gamma, std::move(run)});
  }
  if (result.points.empty()) throw InputError(dir + ": no point_* directory to read a sweep from");
  result.wall_seconds = read_fit_json(dir + "/fit.json").wall_seconds;
  analyse_sweep(result);
  return result;
}

}  // namespace shaker
