#include "apps/reproduce_figures.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/figure_templates.hpp"
#include "apps/report_text.hpp"
#include "core/atomic_file.hpp"
#include "core/cell_grid.hpp"
#include "core/cluster_observer.hpp"
#include "core/run_fields.hpp"

namespace shaker {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
std::string three_digits(double v) {
  return significant(v, 3);
}

}  // namespace

void write_plot_data(const std::string& dir, const std::string& tag, const SweepResult& r,
                     double matched_gamma) {
  std::ostringstream sweep;
  sweep << "# Gamma T_H T_H_err T_V T_V_err kurtosis kurtosis_err T_H/T_V P0 P0_err\n"
        << std::setprecision(8);
  for (const auto& p : r.points)
    sweep << p.gamma << " " << p.run.T_H.value * 1e4 << " " << p.run.T_H.error * 1e4 << " "
          << p.run.T_V.value * 1e4 << " " << p.run.T_V.error * 1e4 << " " << p.run.kurtosis.value << " "
          << p.run.kurtosis.error << " " << temperature_ratio(p.run) << " " << p.run.with_plate.value << " "
          << p.run.with_plate.error << "\n";
  write_text_atomically(dir + "/" + tag + "_sweep.dat", sweep.str());
  auto histogram = [&](const Histogram& h, const std::string& name) {
    std::ostringstream out;
    out << std::setprecision(8);
    for (size_t k = 0; k < h.centres.size(); ++k) out << h.centres[k] << " " << h.density[k] << "\n";
    write_text_atomically(dir + "/" + tag + "_" + name + ".dat", out.str());
  };
  if (auto* p = nearest_point(r, 6)) histogram(p->run.vx_histogram, "vx_G6");
  if (auto* p = nearest_point(r, 0.8)) histogram(p->run.vx_histogram, "vx_G0.8");
  if (auto* p = nearest_point(r, matched_gamma)) histogram(p->run.vx_histogram, "vx_matched");
  if (auto* p = nearest_point(r, 0.6)) histogram(p->run.vz_histogram, "vz_G0.6");
}

std::string paper_figures_script(const FigureInputs& in) {
  const CriticalFit &fs = in.soft_fit, &fe = in.ed_fit;
  std::map<std::string, std::string> values = {{"data", in.data},
                                               {"figures", in.figures},
                                               {"soft_gamma_c", number(fs.gamma_c)},
                                               {"soft_gamma_hi", number(fs.gamma_hi)},
                                               {"soft_gamma_lo", number(fs.gamma_lo)},
                                               {"soft_slope_cm2_s2", number(fs.slope * 1e4)},
                                               {"soft_gamma_c_3", three_digits(fs.gamma_c)},
                                               {"ed_gamma_c", number(fe.gamma_c)},
                                               {"ed_gamma_hi", number(fe.gamma_hi)},
                                               {"ed_gamma_lo", number(fe.gamma_lo)},
                                               {"ed_slope_cm2_s2", number(fe.slope * 1e4)},
                                               {"ed_gamma_c_3", three_digits(fe.gamma_c)},
                                               {"soft_matched_gamma", three_digits(in.soft_matched_gamma)},
                                               {"ed_matched_gamma", three_digits(in.ed_matched_gamma)}};
  std::string script = figure_script("reproduce_header.gp", values);
  for (const char* name : {"fig2_temperatures.gp", "fig3_critical.gp", "fig4_vx_distribution.gp",
                           "fig5_vz_distribution.gp", "fig6_P0.gp"})
    script += figure_script(name, values);
  return script;
}

std::string positions_script(const std::string& data, const std::string& figures, const std::string& tag,
                             const Scene& scene) {
  return figure_script("fig1_positions.gp", {{"data", data},
                                             {"figures", figures},
                                             {"tag", tag},
                                             {"box", number(scene.box_side())},
                                             {"cycles", number(scene.average_cycles)},
                                             {"radius", number(scene.R)},
                                             {"window", number(scene.immobile_window_cycles)},
                                             {"threshold", number(scene.immobile_displacement)}});
}

namespace {

// Fig. 1's two views of one traced point, from its positions once a cycle (positions.csv, the averaging
// window): TAG_layer_G.dat, the last frame with each sphere's cluster membership over the last
// immobile_window_cycles (core/cluster_observer, fed the frames) and its net displacement over the trace in
// R; TAG_traces_G.dat, every frame's positions with that displacement. Unwrapped across the periodic box.
void write_layer_views(const std::string& csv, const std::string& prefix, const std::string& gamma,
                       const Scene& scene) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<std::pair<double, double>>> frames;
  long long current = -1;
  while (std::getline(in, line)) {
    long long cycle = 0;
    double x = 0, y = 0;
    if (std::sscanf(line.c_str(), "%lld,%lf,%lf", &cycle, &x, &y) != 3) continue;
    if (cycle != current) frames.emplace_back(), current = cycle;
    frames.back().push_back({x, y});
  }
  if (frames.empty()) return;
  const size_t n = frames.front().size();
  for (const auto& f : frames)
    if (f.size() != n) return;  // a truncated trace: no views
  Scene once = scene;
  once.samples_per_cycle = 1;
  ClusterObserver observer(once);
  State state;
  state.resize(static_cast<int>(n));
  state.box = scene.box_side(), state.radius = scene.R;
  std::vector<double> ux(n), uy(n), x0(n), y0(n);
  const std::vector<unsigned char> none(n, 0);
  for (size_t k = 0; k < frames.size(); ++k) {
    for (size_t i = 0; i < n; ++i) {
      state.x[i] = frames[k][i].first, state.y[i] = frames[k][i].second;
      if (k == 0) {
        ux[i] = x0[i] = state.x[i], uy[i] = y0[i] = state.y[i];
      } else {
        ux[i] += minimum_image(state.x[i] - ux[i], state.box),
            uy[i] += minimum_image(state.y[i] - uy[i], state.box);
      }
    }
    state.time = static_cast<double>(k) / scene.nu;
    observer.sample(state, true, none);
  }
  std::vector<double> moved(n);
  for (size_t i = 0; i < n; ++i) moved[i] = std::hypot(ux[i] - x0[i], uy[i] - y0[i]) / scene.R;
  const std::vector<unsigned char>& member = observer.last_membership();
  std::ostringstream layer, traces;
  layer << "# x_m y_m membership(0 mobile, 1 immobile, 2 in a cluster) displacement_R\n"
        << std::setprecision(7);
  traces << "# x_m y_m displacement_R (of the sphere over the whole trace)\n" << std::setprecision(7);
  for (size_t i = 0; i < n; ++i)
    layer << frames.back()[i].first << " " << frames.back()[i].second << " "
          << (member.empty() ? 0 : static_cast<int>(member[i])) << " " << moved[i] << "\n";
  for (const auto& f : frames)
    for (size_t i = 0; i < n; ++i) traces << f[i].first << " " << f[i].second << " " << moved[i] << "\n";
  write_text_atomically(prefix + "_layer_" + gamma + ".dat", layer.str());
  write_text_atomically(prefix + "_traces_" + gamma + ".dat", traces.str());
}

}  // namespace

void collect_positions(const std::string& sweep_dir, const std::string& data, const std::string& tag,
                       const Scene& scene) {
  namespace fs = std::filesystem;
  if (!fs::exists(sweep_dir)) return;
  for (const auto& entry : fs::directory_iterator(sweep_dir)) {
    std::string name = entry.path().filename().string();
    for (const char* gamma : {"1.000", "0.600"})
      if (name.size() > 6 && name.substr(name.size() - 5) == gamma && name.rfind("point_", 0) == 0) {
        fs::copy_file(entry.path() / "final.xyz", data + "/" + tag + "_point_" + gamma + ".xyz",
                      fs::copy_options::overwrite_existing);
        if (fs::exists(entry.path() / "positions.csv"))
          write_layer_views((entry.path() / "positions.csv").string(), data + "/" + tag, gamma, scene);
      }
  }
}

std::vector<std::pair<std::string, std::string>> figure_captions(const Scene& scene, double soft_matched,
                                                                 double ed_matched) {
  const std::string cycles = std::to_string(static_cast<long long>(scene.average_cycles));
  const std::string window = std::to_string(static_cast<long long>(scene.immobile_window_cycles));
  const std::string fig1 =
      ": the layer at Γ = 1.0 (top) and 0.6 (bottom), from its positions once a cycle over the " + cycles +
      " averaged cycles. Left, the last of them: every sphere a disc of radius R in the axes' units, dark "
      "blue "
      "in a cluster (at least 7 immobile spheres in contact), light blue immobile alone, orange mobile, "
      "immobile meaning within " +
      significant(scene.immobile_displacement, 3) + " R over the last " + window +
      " cycles. Right, as in the paper's Fig. 1: every position once a cycle, coloured by how far that "
      "sphere moved over the whole trace (log scale, in R).";
  return {
      {"fig1_positions_soft", "Fig. 1, soft spheres" + fig1},
      {"fig1_positions_ed", "Fig. 1, hard spheres (event-driven)" + fig1},
      {"fig2_temperatures",
       "Fig. 2: the horizontal and vertical temperatures T_H and T_V against Γ, both backends, log scale; "
       "dashed lines mark each backend's linear Γ_c, dotted ones the paper's 0.763 and the experiment's "
       "0.77. Read off: both fall steadily down to Γ_c, then T_H drops by "
       "orders of magnitude while T_V, carried by the gas bouncing with the plate, does not."},
      {"fig3_critical",
       "Fig. 3: T_H near Γ_c on a linear scale with the fit T_H = B(Γ − Γ_c) in the default window (filled "
       "points). Read off: where the line meets zero is the linear Γ_c; how far the points bend away from "
       "it (T_H steepens towards Γ_c; χ²_red is in the first table) is why that Γ_c carries a window "
       "systematic."},
      {"fig4_vx_distribution",
       "Fig. 4: the distribution of v_x / v_rms, log scale, at Γ = 6, at 0.8 and at 1.05 Γ_c of each "
       "backend (Γ = " +
           three_digits(soft_matched) + " soft, " + three_digits(ed_matched) +
           " hard, the sweep points nearest; the paper's 0.8 is 1.05 times its 0.763), against the "
           "Gaussian (κ = 3) and the unit-variance exponential e^{−√2|x|}/√2 (κ = 6); inset: the kurtosis "
           "κ against T_H/T_V. Read off: Gaussian in the strongly driven gas; near Γ_c, how far the tails "
           "go towards the exponential."},
      {"fig5_vz_distribution",
       "Fig. 5: the distribution of v_z at Γ = 0.6, from states sampled at a dithered phase within each of "
       "the "
       "cycle's slots (fixed phases would alias a gas that bounces in step with the plate). "
       "Read off: a narrow peak from the spheres moving with the plate and a broad part from the gas "
       "bouncing in step with it."},
      {"fig6_P0",
       "Fig. 6: the fraction P_0 of spheres moving with the plate against Γ; dashed lines mark Γ_c. Read "
       "off: P_0 vanishes in the strongly driven gas and grows as Γ falls towards Γ_c."}};
}

}  // namespace shaker
