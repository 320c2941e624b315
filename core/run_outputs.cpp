#include "core/run_outputs.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/json_records.hpp"
#include "core/xyz_io.hpp"

namespace shaker {

// observables.csv, one row per cycle: written whole at the end, and grown cycle by cycle while the run goes
// (observables.csv.partial), so that a batch job's progress can be read and plotted.
void write_observables_header(std::ostream& out) {
  out << "cycle,time_s,Gamma,T_H,T_V,kurtosis,P0_with_plate,max_height_m,window\n" << std::setprecision(10);
}
void write_observables_row(std::ostream& out, const CycleRow& row) {
  out << row.cycle << "," << row.time << "," << row.gamma << "," << row.t_h << "," << row.t_v << ","
      << row.kurtosis << "," << row.with_plate << "," << row.z_max << ","
      << (row.averaging ? "average" : "equilibrate") << "\n";
}

std::string frame_comment(const Drive& drive, double nu, double t) {
  std::ostringstream text;
  text << std::setprecision(17) << "Cycle=" << std::llround(t * nu)
       << " plate_height=" << drive.plate_height(t);
  return text.str();
}

std::ofstream open_trajectory(const std::string& path, long frames, int n) {
  if (frames == 0) return std::ofstream(path, std::ios::binary | std::ios::trunc);
  std::ifstream in(path, std::ios::binary);
  const long long lines = static_cast<long long>(frames) * (n + 2);
  std::string line;
  long long kept = 0;
  for (long long k = 0; k < lines && std::getline(in, line); ++k)
    kept += static_cast<long long>(line.size()) + 1;
  in.close();
  if (std::filesystem::exists(path)) std::filesystem::resize_file(path, static_cast<std::uintmax_t>(kept));
  return std::ofstream(path, std::ios::binary | std::ios::app);
}

void write_outputs(const std::string& dir, Backend& backend, const Scene& scene, const RunSummary& r,
                   const VelocityObserver& obs, const PhaseProfile& phases, const std::vector<CycleRow>& rows,
                   const RunOptions& options) {
  write_atomically(dir + "/observables.csv", [&](std::ostream& out) {
    write_observables_header(out);
    for (const auto& row : rows) write_observables_row(out, row);
  });
  write_atomically(dir + "/histograms.csv", [&](std::ostream& out) {
    Histogram hx = obs.vx_histogram(), hz = obs.vz_histogram();
    out << "vx_over_vrms,density_vx,vz_m_s,density_vz\n" << std::setprecision(10);
    for (size_t k = 0; k < hx.centres.size(); ++k)
      out << hx.centres[k] << "," << hx.density[k] << "," << hz.centres[k] << "," << hz.density[k] << "\n";
  });
  write_atomically(dir + "/phase_resolved.csv", [&](std::ostream& out) { phases.write_csv(out); });
  write_atomically(dir + "/msd.csv", [&](std::ostream& out) {
    out << "lag_s,msd_m2,msd_err_m2\n" << std::setprecision(10);
    for (const MsdPoint& p : r.msd) out << p.lag_s << "," << p.msd_m2 << "," << p.error_m2 << "\n";
  });
  write_atomically(dir + "/cluster_sizes.csv", [&](std::ostream& out) {
    out << "size,clusters_per_window\n" << std::setprecision(10);
    for (size_t k = 0; k < r.cluster_sizes.size(); ++k)
      if (r.cluster_sizes[k] > 0)
        out << k << "," << r.cluster_sizes[k] / std::max(1, r.cluster_windows) << "\n";
  });
  write_xyz_file(dir + "/final.xyz", backend.state(), frame_comment(Drive(scene), scene.nu, backend.time()));

  // summary.json last: its presence marks a complete run directory.
  const std::string summary =
      summary_json(backend.name(), scene, r, obs.vx_histogram(), obs.vz_histogram(), options.command_line);
  write_atomically(dir + "/summary.json", [&](std::ostream& out) { out << summary << "\n"; });
}

}  // namespace shaker
