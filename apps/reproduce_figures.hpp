#pragma once
// The paper's Figs. 1-6 inside shaker reproduce: the data files gnuplot reads, the scripts filled in from the
// templates in scripts/figures, and what each figure shows.
#include <string>
#include <utility>
#include <vector>

#include "core/scene.hpp"
#include "core/sweep.hpp"

namespace shaker {

// dir/TAG_sweep.dat (temperatures in cm^2/s^2, kurtosis, T_H/T_V, P_0) and the velocity histograms at
// Gamma = 6, 0.8 and 0.6, and at the sweep point nearest `matched_gamma` (TAG_vx_matched.dat).
void write_plot_data(const std::string& dir, const std::string& tag, const SweepResult& r,
                     double matched_gamma);

// What the figure templates are filled in with, from the two main sweeps (seed 1).
struct FigureInputs {
  std::string data, figures;  // gnuplot_path'd directories
  CriticalFit soft_fit, ed_fit;
  double soft_matched_gamma = 0, ed_matched_gamma = 0;  // the points of TAG_vx_matched.dat
};
std::string paper_figures_script(const FigureInputs& in);

// Fig. 1 of one backend: instantaneous and accumulated positions at Gamma = 1.0 and 0.6.
std::string positions_script(const std::string& data, const std::string& figures, const std::string& tag,
                             const Scene& scene);
// The Fig. 1 inputs of a sweep at 1.0 and 0.6: its final states copied to flat names, and from its traced
// positions the layer by cluster membership and the traces by displacement.
void collect_positions(const std::string& sweep_dir, const std::string& data, const std::string& tag,
                       const Scene& scene);

// (file name, caption) of every paper figure, in order; the Gammas of TAG_vx_matched.dat for Fig. 4.
std::vector<std::pair<std::string, std::string>> figure_captions(const Scene& scene, double soft_matched,
                                                                 double ed_matched);

}  // namespace shaker
