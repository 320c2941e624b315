// The peer, side by side: the same scene and contact law in LAMMPS (pair_style gran/hooke with
// fix wall/gran hooke ... wiggle) and in shaker's soft backend, from one warm state, alternated in one
// invocation. Reports particle-steps per second of each, their ratio, and T_H, T_V of both with errors.
//   shaker_bench_lammps_peer [--gammas 6,2,1] [--repeats 3] [--equilibrate 20] [--average 40] [--lmp lmp]
//                            [--set KEY=VALUE ...]
//
// Mapping of the paper's law (forces per unit mass of one sphere, m = 1) to LAMMPS, whose dampings act on the
// reduced mass m_eff (m/2 for a pair, m for a sphere on the wall):
//   kn = Y m;  pair: gamma_n = 2 gamma_n(paper), gamma_t = 2 gamma_s;  wall: gamma_n = gamma_n(paper),
//   gamma_t = gamma_s; xmu = mu (--set mu=...: the same cap on |F_t| at xmu times the normal force, dashpot
//   included), else 1e4 (the paper has no Coulomb limit); dampflag = 1, kt unused by gran/hooke.
// LAMMPS' wall moves as A sin(omega t) from its start, shaker's plate as A cos(omega t). The warm state is
// therefore taken three quarters into a cycle, where shaker's plate is at 0 rising at A omega as LAMMPS' wall
// starts, and shaker goes on from there: both plates then move alike for the whole run. (Handed over at a
// cycle's start, as before, LAMMPS' wall started A below the layer resting on shaker's plate, and moving:
// below Gamma_c, where a resting sphere stays at rest and a bouncing one keeps bouncing, that history halved
// LAMMPS' T_V.) --handoff cycle_start restores the old hand-off. The top of the box is shrink-wrapped
// (boundary p p fm), as a LAMMPS user would set it: a fixed tall box would fill LAMMPS' neighbour bins with
// empty space. Nothing is installed here: without LAMMPS the program says how and skips.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/backend_registry.hpp"
#include "bench/bench_common.hpp"
#include "core/initial_state.hpp"
#include "core/observers.hpp"
#include "core/run.hpp"
#include "core/spring_dashpot.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;

namespace {
void write_lammps(const std::string& dir, const Scene& s, const State& st, double dt, long steps, int every) {
  std::ofstream data(dir + "/layer.data");
  data.precision(17);
  const double density = s.m / (4.0 / 3.0 * M_PI * s.R * s.R * s.R);
  data << "shaker warm state\n\n"
       << st.size() << " atoms\n1 atom types\n\n0 " << st.box << " xlo xhi\n0 " << st.box
       << " ylo yhi\n-0.005 " << std::max(0.02, st.z.maxCoeff() + 0.01) << " zlo zhi\n\nAtoms # sphere\n\n";
  for (int i = 0; i < st.size(); ++i)
    data << i + 1 << " 1 " << 2 * s.R << " " << density << " " << st.x[i] << " " << st.y[i] << " " << st.z[i]
         << "\n";
  data << "\nVelocities\n\n";
  for (int i = 0; i < st.size(); ++i)
    data << i + 1 << " " << st.vx[i] << " " << st.vy[i] << " " << st.vz[i] << " " << st.wx[i] << " "
         << st.wy[i] << " " << st.wz[i] << "\n";
  std::ofstream in(dir + "/in.shaker");
  in.precision(17);
  const double xmu = std::isfinite(s.mu) ? s.mu : 1e4;
  in << "units si\natom_style sphere\nboundary p p fm\ncomm_modify vel yes\nread_data " << dir
     << "/layer.data\n"
     << "pair_style gran/hooke " << s.Y * s.m << " 0 " << 2 * s.gamma_n << " " << 2 * s.gamma_s << " " << xmu
     << " 1\n"
     << "pair_coeff * *\nneighbor " << s.skin * s.R << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "fix integrate all nve/sphere\nfix down all gravity " << s.g << " vector 0 0 -1\n"
     << "fix plate all wall/gran hooke " << s.Y * s.m << " 0 " << s.gamma_n << " " << s.gamma_s << " " << xmu
     << " 1 zplane 0.0 NULL wiggle z " << s.amplitude() << " " << 1 / s.nu << "\n"
     << "variable h atom vx*vx+vy*vy\nvariable v atom 2*vz*vz\ncompute th all reduce ave v_h\ncompute tv all "
        "reduce ave v_v\n"
     << "fix samples all ave/time " << every << " 1 " << every << " c_th c_tv file " << dir
     << "/samples.txt\n"
     << "thermo_modify lost ignore\nthermo 1000000\ntimestep " << dt << "\nrun " << steps << "\n";
}

struct Result {
  double rate, t_h, t_h_err, t_v, t_v_err;
};

Result run_lammps(const std::string& lmp, const std::string& dir, long average_from_sample) {
  std::string cmd = lmp + " -in " + dir + "/in.shaker -log " + dir + "/log.lammps -screen none";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("LAMMPS failed; see " + dir + "/log.lammps");
  std::ifstream log(dir + "/log.lammps");
  Result r{};
  for (std::string line; std::getline(log, line);) {
    double seconds;
    long steps, atoms;
    int procs;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %ld steps with %ld atoms", &seconds,
                    &procs, &steps, &atoms) == 4)
      r.rate = double(steps) * atoms / seconds;
  }
  std::ifstream samples(dir + "/samples.txt");
  std::vector<double> th, tv;
  long k = 0;
  for (std::string line; std::getline(samples, line);) {
    if (line.empty() || line[0] == '#') continue;
    double step, a, b;
    if (std::sscanf(line.c_str(), "%lf %lf %lf", &step, &a, &b) == 3 && k++ >= average_from_sample)
      th.push_back(a), tv.push_back(b);
  }
  Estimate eh = block_average(th, 10), ev = block_average(tv, 10);
  r.t_h = eh.value, r.t_h_err = eh.error, r.t_v = ev.value, r.t_v_err = ev.error;
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<double> gammas = {6, 2, 1};
  int repeats = 3;
  double equilibrate = 20, average = 40;
  std::string lmp = "lmp";
  std::vector<std::string> extra;  // --set KEY=VALUE for both codes (e.g. dt_fraction=200)
  bool matched_phase = true;       // hand over where shaker's plate moves as LAMMPS' wall starts
  for (int k = 1; k < argc; ++k) {
    auto is = [&](const char* name) { return std::strcmp(argv[k], name) == 0 && k + 1 < argc; };
    if (is("--gammas"))
      gammas = bench::number_list(argv[++k]);
    else if (is("--repeats"))
      repeats = std::atoi(argv[++k]);
    else if (is("--equilibrate"))
      equilibrate = std::atof(argv[++k]);
    else if (is("--average"))
      average = std::atof(argv[++k]);
    else if (is("--lmp"))
      lmp = argv[++k];
    else if (is("--set"))
      extra.push_back(argv[++k]);
    else if (is("--handoff"))
      matched_phase = std::strcmp(argv[++k], "cycle_start") != 0;
    else {
      std::fprintf(stderr,
                   "usage: %s [--gammas 6,2,1] [--repeats 3] [--equilibrate 20] [--average 40] [--lmp lmp] "
                   "[--set KEY=VALUE] [--handoff matched|cycle_start]\n",
                   argv[0]);
      return 2;
    }
  }
  if (std::system(("command -v " + lmp + " >/dev/null 2>&1").c_str()) != 0) {
    std::printf("LAMMPS (%s) not found: install it with `apt-get install lammps` and run again. Skipped.\n",
                lmp.c_str());
    return 0;
  }
  std::printf(
      "| Gamma | shaker particle-steps/s | LAMMPS particle-steps/s | ratio | T_H shaker | T_H LAMMPS | T_V "
      "shaker | T_V LAMMPS |\n"
      "|---|---|---|---|---|---|---|---|\n");
  for (double gamma : gammas) {
    std::vector<std::string> overrides = {"Gamma=" + std::to_string(gamma),
                                          "equilibrate_cycles=" + std::to_string(equilibrate),
                                          "average_cycles=" + std::to_string(average)};
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    Scene s = default_scene(overrides);
    State warm;
    {
      SoftSphereBackend b(s, initial_state(s));
      b.advance_to((matched_phase ? 20.75 : 20) / s.nu);
      warm = b.state();
      if (!matched_phase) warm.time = 0;
    }
    const double dt = SoftSphereBackend::fitted_time_step(s);
    const int every = static_cast<int>(std::lround(1 / (s.nu * s.samples_per_cycle) / dt));
    const long steps = std::lround((equilibrate + average) / s.nu / dt);
    std::string dir =
        (std::filesystem::temp_directory_path() / ("shaker_lammps_" + std::to_string(getpid()))).string();
    std::filesystem::create_directories(dir);
    write_lammps(dir, s, warm, dt, steps, every);
    std::vector<double> ours, theirs, ratios;
    RunSummary mine;
    Result peer{};
    for (int r = 0; r < repeats; ++r) {
      SoftSphereBackend b(s, warm);
      RunOptions o;
      o.quiet = true;
      auto start = std::chrono::steady_clock::now();
      mine = run_scene(b, s, o);
      double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ours.push_back(b.counters()["particle_steps"] / seconds);
      peer = run_lammps(lmp, dir, std::lround(equilibrate * s.samples_per_cycle));
      theirs.push_back(peer.rate);
      ratios.push_back(ours.back() / theirs.back());
    }
    std::printf("| %.1f | %.3g | %.3g | %.2f | %.4g ± %.2g | %.4g ± %.2g | %.4g ± %.2g | %.4g ± %.2g |\n",
                gamma, bench::median(ours), bench::median(theirs), bench::median(ratios),
                mine.T_H.value * 1e4, mine.T_H.error * 1e4, peer.t_h * 1e4, peer.t_h_err * 1e4,
                mine.T_V.value * 1e4, mine.T_V.error * 1e4, peer.t_v * 1e4, peer.t_v_err * 1e4);
    std::fflush(stdout);
  }
  std::printf("(temperatures in cm^2/s^2; rates: medians of %d alternated runs on one core)\n", repeats);
  return 0;
}
