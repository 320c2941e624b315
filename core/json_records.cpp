#include "core/json_records.hpp"

#include <cmath>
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

// summary.json's "speed": the rates of core/run_fields over the run's wall time.
// summary.json's layout; raised when a key is renamed or removed (adding one keeps it).
constexpr int kSummarySchemaVersion = 1;

// Counts as integers, measures as numbers (run_fields.hpp's is_count).
nlohmann::json counters_json(const Counters& counters) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : counters)
    if (is_count(name) && value == std::floor(value) && std::abs(value) < 0x1p53)
      j[name] = static_cast<long long>(value);
    else
      j[name] = value;
  return j;
}

nlohmann::json speed_json(const RunSummary& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [rate, value] : measured_rates(r.counters, r.wall_seconds)) j[rate.json] = value;
  return j;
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
  const nlohmann::json counters = counters_json(r.counters);
  for (auto& [k, v] : counters.items()) j[k] = v;
  j["counters"] = counters;
  j["speed"] = speed_json(r);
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
  for (auto& [k, v] : r.counters) j[k] = v;
  for (const auto& [rate, value] : measured_rates(r.counters, r.wall_seconds)) j["speed"][rate.json] = value;
  return j.dump(2);
}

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

}  // namespace shaker
