#include "apps/reproduce_figures.hpp"

#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "apps/figure_templates.hpp"
#include "apps/report_text.hpp"
#include "core/atomic_file.hpp"
#include "core/layer_observer.hpp"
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
                                             {"slow_speed", number(LayerObserver(scene).slow_speed())}});
}

void collect_positions(const std::string& sweep_dir, const std::string& data, const std::string& tag) {
  namespace fs = std::filesystem;
  if (!fs::exists(sweep_dir)) return;
  for (const auto& entry : fs::directory_iterator(sweep_dir)) {
    std::string name = entry.path().filename().string();
    for (const char* gamma : {"1.000", "0.600"})
      if (name.size() > 6 && name.substr(name.size() - 5) == gamma && name.rfind("point_", 0) == 0) {
        fs::copy_file(entry.path() / "final.xyz", data + "/" + tag + "_point_" + gamma + ".xyz",
                      fs::copy_options::overwrite_existing);
        if (fs::exists(entry.path() / "positions.csv"))
          fs::copy_file(entry.path() / "positions.csv", data + "/" + tag + "_point_" + gamma + ".csv",
                        fs::copy_options::overwrite_existing);
      }
  }
}

std::vector<std::pair<std::string, std::string>> figure_captions(const Scene& scene, double soft_matched,
                                                                 double ed_matched) {
  const std::string cycles = std::to_string(static_cast<long long>(scene.average_cycles));
  const std::string fig1 =
      ": the layer at Γ = 1.0 (top) and 0.6 (bottom). Left, the last state: every sphere a disc of radius R "
      "in the axes' units, coloured by its horizontal speed on a log scale, blue below the slow threshold "
      "(5% of √(2E₁)), orange above. Right, as in the paper's Fig. 1: every sphere's position once a cycle "
      "over the " +
      cycles +
      " averaged cycles. Read off: at 1.0 the gas fills the box and its traces smear; at 0.6, whether the "
      "slow spheres gather into islands, and whether their traces stay dots (a slow sphere is not "
      "necessarily an immobile one: summary.json's immobile_fraction and clusters count displacements).";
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
