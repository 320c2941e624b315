#pragma once
// The gnuplot scripts of reproduce and phase-diagram live as templates in scripts/figures/, where users can
// edit them; C++ only fills in data paths and numbers. The folder is the source tree's, or
// $SHAKER_FIGURES_DIR when set.
#include <map>
#include <string>

namespace shaker {

// The template `name` (e.g. "fig2_temperatures.gp") with every {{key}} replaced by values[key]; lines that
// begin with "##" are notes for whoever edits the template and are dropped. Throws std::runtime_error when
// the template is missing or names a key that has no value.
std::string figure_script(const std::string& name, const std::map<std::string, std::string>& values);

}  // namespace shaker
