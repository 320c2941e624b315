#include "core/run.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/drive.hpp"
#include "core/progress.hpp"
#include "core/spring_dashpot.hpp"
#include "core/xyz_io.hpp"

#ifndef SHAKER_GIT_REVISION
#define SHAKER_GIT_REVISION "unknown"
#endif
#ifndef SHAKER_BUILD_TYPE
#define SHAKER_BUILD_TYPE "unknown"
#endif

namespace shaker {

namespace {

struct CycleRow {
  double cycle, time, gamma, t_h, t_v, kurtosis, z_max;
  bool averaging;
};

nlohmann::json histogram_json(const Histogram& h) { return {{"centres", h.centres}, {"density", h.density}}; }

void write_outputs(const std::string& dir, Backend& backend, const Scene& scene,
                   const RunSummary& r, const VelocityObserver& obs, const std::vector<CycleRow>& rows,
                   const RunOptions& options) {
  write_atomically(dir + "/observables.csv", [&](std::ostream& out) {
    out << "cycle,time_s,Gamma,T_H_m2s2,T_V_m2s2,kurtosis,z_max_m,window\n" << std::setprecision(10);
    for (const auto& row : rows)
      out << row.cycle << "," << row.time << "," << row.gamma << "," << row.t_h << "," << row.t_v << ","
          << row.kurtosis << "," << row.z_max << "," << (row.averaging ? "average" : "equilibrate") << "\n";
  });
  write_atomically(dir + "/histograms.csv", [&](std::ostream& out) {
    Histogram hx = obs.vx_histogram(), hz = obs.vz_histogram();
    out << "vx_over_vrms,density_vx,vz_m_s,density_vz\n" << std::setprecision(10);
    for (size_t k = 0; k < hx.centres.size(); ++k)
      out << hx.centres[k] << "," << hx.density[k] << "," << hz.centres[k] << "," << hz.density[k] << "\n";
  });
  write_xyz_file(dir + "/final.xyz", backend.state());

  nlohmann::json j;
  j["backend"] = backend.name();
  j["gamma"] = r.gamma;
  j["T_H"] = r.T_H.value;
  j["T_H_err"] = r.T_H.error;
  j["T_V"] = r.T_V.value;
  j["T_V_err"] = r.T_V.error;
  j["T_H_over_T_V"] = r.T_V.value > 0 ? r.T_H.value / r.T_V.value : 0.0;
  j["kurtosis"] = r.kurtosis.value;
  j["kurtosis_err"] = r.kurtosis.error;
  j["max_height_m"] = r.max_height;
  j["P0_with_plate"] = r.with_plate.value;
  j["P0_with_plate_err"] = r.with_plate.error;
  j["gas_fraction"] = 1 - r.with_plate.value;
  j["immobile_fraction"] = r.immobile.value;
  j["hexagonal_fraction"] = r.hexagonal.value;
  j["gas_vertical_energy"] = r.gas_vertical_energy.value;
  j["gas_vertical_energy_err"] = r.gas_vertical_energy.error;
  j["E1"] = r.single_ball_energy;
  j["wall_seconds"] = r.wall_seconds;
  j["simulated_seconds"] = r.simulated_seconds;
  j["samples"] = r.samples;
  for (auto& [k, v] : r.counters) j[k] = v;
  j["counters"] = r.counters;
  j["seed"] = scene.seed;
  j["N"] = scene.N;
  j["scene"] = scene.raw;
  j["resolved"] = {{"R", scene.R},         {"m", scene.m},
                   {"g", scene.g},         {"Y", scene.Y},
                   {"gamma_n", scene.gamma_n}, {"gamma_s", scene.gamma_s},
                   {"nu", scene.nu},       {"Gamma", scene.Gamma},
                   {"A", scene.amplitude()}, {"rho", scene.rho},
                   {"L", scene.box_side()}, {"dt", time_step(scene)},
                   {"samples_per_cycle", scene.samples_per_cycle}};
  j["build"] = {{"revision", SHAKER_GIT_REVISION}, {"type", SHAKER_BUILD_TYPE}, {"compiler", __VERSION__}};
  j["command"] = options.command_line;
  j["histogram_vx_over_vrms"] = histogram_json(obs.vx_histogram());
  j["histogram_vz"] = histogram_json(obs.vz_histogram());
  // summary.json last: its presence marks a complete run directory.
  write_atomically(dir + "/summary.json", [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

}  // namespace

RunSummary run_scene(Backend& backend, const Scene& scene, const RunOptions& options) {
  auto wall_start = std::chrono::steady_clock::now();
  Drive drive(scene);
  const int K = scene.samples_per_cycle;
  const double period = 1.0 / scene.nu, t0 = backend.time();
  const long eq_cycles = std::lround(scene.equilibrate_cycles), avg_cycles = std::lround(scene.average_cycles);
  const long total_cycles = eq_cycles + avg_cycles;
  const double t_end = t0 + total_cycles * period;
  if (!options.out_dir.empty()) std::filesystem::create_directories(options.out_dir);

  VelocityObserver obs(static_cast<int>(K * avg_cycles));
  LayerObserver layer(scene, static_cast<int>(K * avg_cycles));
  std::ofstream trace;
  std::string trace_path = options.out_dir + "/positions.csv";
  if (options.trace_positions && !options.out_dir.empty()) {
    trace.open(trace_path + ".partial");
    trace << "cycle,x_m,y_m\n" << std::setprecision(8);
  }
  std::vector<CycleRow> rows;
  rows.reserve(total_cycles);
  ProgressLine progress(!options.quiet, period, backend.work_unit());
  auto work = [&] {
    auto c = backend.counters();
    auto it = c.find(backend.work_unit());
    return it == c.end() ? 0.0 : it->second;
  };
  RunSummary r;
  for (long c = 0; c < total_cycles; ++c) {
    const bool averaging = c >= eq_cycles;
    double th = 0, tv = 0, s2 = 0, s4 = 0, zmax = -1e300;
    for (int k = 0; k < K; ++k) {
      double t = t0 + (c + static_cast<double>(k) / K) * period;
      backend.advance_to(t);
      const State& s = backend.state();
      double h2 = (s.vx.square() + s.vy.square()).sum();
      th += h2 / s.size();
      tv += 2 * s.vz.square().sum() / s.size();
      s2 += h2;
      s4 += (s.vx.square().square() + s.vy.square().square()).sum();
      zmax = std::max(zmax, s.z.maxCoeff());
      if (averaging) {
        obs.sample(s, drive.plate_velocity(t));
        layer.sample(s, drive.plate_height(t), drive.plate_velocity(t), k == 0);
        if (trace.is_open() && k == 0)
          for (int i = 0; i < s.size(); ++i) trace << c << "," << s.x[i] << "," << s.y[i] << "\n";
      }
    }
    double n2 = 2.0 * K * scene.N;
    double kurt = s2 > 0 ? (s4 / n2) / ((s2 / n2) * (s2 / n2)) : 0.0;
    rows.push_back({double(c), t0 + c * period, drive.gamma(t0 + c * period), th / K, tv / K, kurt, zmax, averaging});
    if (c == eq_cycles) r.gamma = drive.gamma(t0 + (eq_cycles + 0.5 * avg_cycles) * period);
    if (!options.out_dir.empty() && options.snapshot_every_cycles > 0 &&
        (c + 1) % std::max(1L, std::lround(options.snapshot_every_cycles)) == 0) {
      std::ostringstream name;
      name << options.out_dir << "/snapshot_" << std::setw(7) << std::setfill('0') << (c + 1) << ".xyz";
      write_xyz_file(name.str(), backend.state());
    }
    progress.update(backend.time(), t_end, drive.gamma(backend.time()), work());
  }
  backend.advance_to(t_end);
  progress.finish();
  r.T_H = obs.horizontal_temperature();
  r.T_V = obs.vertical_temperature();
  r.kurtosis = obs.kurtosis();
  r.max_height = obs.max_height();
  r.with_plate = layer.with_plate_fraction();
  r.immobile = layer.immobile_fraction();
  r.hexagonal = layer.hexagonal_fraction();
  r.gas_vertical_energy = layer.gas_vertical_energy();
  r.single_ball_energy = layer.single_ball_energy();
  r.vx_histogram = obs.vx_histogram();
  r.vz_histogram = obs.vz_histogram();
  if (trace.is_open()) {
    trace.close();
    std::filesystem::rename(trace_path + ".partial", trace_path);
  }
  r.samples = obs.samples();
  r.counters = backend.counters();
  r.simulated_seconds = t_end - t0;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (!options.out_dir.empty()) write_outputs(options.out_dir, backend, scene, r, obs, rows, options);
  return r;
}

}  // namespace shaker
