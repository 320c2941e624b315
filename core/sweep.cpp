#include "core/sweep.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/run_fields.hpp"

namespace shaker {

std::vector<double> default_sweep_gammas() {
  return {6,    5,    4,   3,    2.5,  2,    1.7,  1.4, 1.2,  1.1, 1.0,  0.95, 0.9,
          0.86, 0.83, 0.8, 0.78, 0.76, 0.74, 0.72, 0.7, 0.65, 0.6, 0.55, 0.5};
}

std::vector<double> quick_sweep_gammas() {
  return {6, 3, 2, 1.4, 1.1, 1.0, 0.9, 0.85, 0.8, 0.76, 0.72, 0.65, 0.6};
}

namespace {
std::string point_dir(const std::string& out, int index, double gamma) {
  if (out.empty()) return "";
  std::ostringstream name;
  name << out << "/point_" << std::setw(2) << std::setfill('0') << index << "_Gamma_" << std::fixed
       << std::setprecision(3) << gamma;
  return name.str();
}
bool traced(const SweepOptions& o, double gamma) {
  for (double g : o.trace_gammas)
    if (std::abs(g - gamma) < 1e-9) return true;
  return false;
}
}  // namespace

SweepResult run_sweep(const BackendFactory& make, const Scene& base, const State& initial,
                      const SweepOptions& o) {
  auto start = std::chrono::steady_clock::now();
  SweepResult result;
  State state = initial;
  // Begin at a quarter cycle, where the plate height is zero whatever the amplitude.
  state.time = (std::floor(state.time * base.nu) + 0.25) / base.nu;
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);
  // The table grows point by point while the sweep goes (sweep.csv.partial); write_sweep writes it whole.
  std::ofstream live_table;
  if (!o.out_dir.empty()) {
    live_table.open(o.out_dir + "/sweep.csv.partial", std::ios::trunc);
    live_table << sweep_csv_header() << std::flush;
  }
  auto add_point = [&](double gamma, const RunSummary& summary) {
    result.points.push_back({gamma, summary});
    if (live_table.is_open()) live_table << sweep_csv_row(gamma, summary) << std::flush;
  };
  if (o.mode == SweepMode::quasistatic) {
    int index = 0;
    for (double gamma : o.gammas) {
      const Scene scene = with_keys(base, {"Gamma=" + exact_value(gamma), "protocol=constant"});
      auto backend = make(scene, state);
      RunOptions run;
      run.quiet = o.quiet;
      run.out_dir = point_dir(o.out_dir, index++, gamma);
      run.trace_positions = traced(o, gamma);
      RunSummary summary = run_scene(*backend, scene, run);
      add_point(gamma, summary);
      state = backend->state();
      if (!o.quiet)
        std::fprintf(stderr, "  Gamma = %.3f  T_H = %.4g cm^2/s^2\n", gamma, summary.T_H.value * 1e4);
    }
  } else {
    const Scene scene = with_keys(
        base, {"protocol=ramp", "ramp_hold_cycles=" + exact_value((std::floor(state.time * base.nu) - 0.25) +
                                                                  base.equilibrate_cycles)});
    auto backend = make(scene, state);
    Drive drive(scene);
    int index = 0;
    bool first = true;
    while (drive.gamma(backend->time()) > o.gamma_min) {
      const Scene window =
          with_keys(scene, {"equilibrate_cycles=" + exact_value(first ? base.equilibrate_cycles : 0)});
      RunOptions run;
      run.quiet = o.quiet;
      double gamma_mid =
          drive.gamma(backend->time() + (window.equilibrate_cycles + 0.5 * window.average_cycles) / scene.nu);
      run.out_dir = point_dir(o.out_dir, index++, gamma_mid);
      RunSummary summary = run_scene(*backend, window, run);
      add_point(summary.gamma, summary);
      first = false;
    }
  }
  std::vector<double> g, th, err;
  for (const auto& p : result.points)
    g.push_back(p.gamma), th.push_back(p.run.T_H.value), err.push_back(p.run.T_H.error);
  result.fit = fit_critical_point(g, th, err);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void write_sweep(const std::string& dir, const std::string& backend, const Scene& scene,
                 const SweepResult& r) {
  std::filesystem::create_directories(dir);
  write_atomically(dir + "/sweep.csv", [&](std::ostream& out) {
    out << sweep_csv_header();
    for (const auto& p : r.points) out << sweep_csv_row(p.gamma, p.run);
  });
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
  write_atomically(dir + "/fit.json", [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

SweepResult read_fit_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read " + path);
  SweepResult r;
  try {
    auto j = nlohmann::json::parse(in);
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
  } catch (const std::exception& e) {
    throw InputError(path + ": not a fit.json of shaker (" + std::string(e.what()) + ")");
  }
  return r;
}

}  // namespace shaker
