#pragma once
// The gnuplot scripts of reproduce and phase-diagram live as templates in scripts/figures/, where users can
// edit them; C++ only fills in data paths and numbers. The folder is $SHAKER_FIGURES_DIR when set, else an
// install's PREFIX/share/shaker/figures beside PREFIX/bin/shaker, else the source tree's.
#include <map>
#include <string>

namespace shaker {

// Where the templates are read from (see above).
std::string figures_dir();
// The template `name` (e.g. "fig2_temperatures.gp") with every {{key}} replaced by values[key]; lines that
// begin with "##" are notes for whoever edits the template and are dropped. Values land inside gnuplot's
// single-quoted strings, so a quote in them is doubled. Throws std::runtime_error when the template is
// missing or names a key that has no value.
std::string figure_script(const std::string& name, const std::map<std::string, std::string>& values);

// A path as figure_script's values want it: absolute, so that gnuplot never reads one beginning with '<'
// (which it would run as a shell command). A gnuplot script is read line by line and its single-quoted
// strings have no escapes: a control character (a newline above all) would end the string and start a
// command, so a path with one is refused (InputError naming `option`).
std::string gnuplot_path(const std::string& path, const std::string& option = "a path");
// "name = 'path'\n" for scripts written in C++: the path as gnuplot_path gives it, its quotes doubled.
std::string gnuplot_assignment(const std::string& name, const std::string& path);
// `path`, once it is known that a figure can reach it safely (see gnuplot_path): for output options, refused
// before any work.
std::string plottable_path(const std::string& option, const std::string& path);

// Runs gnuplot on `script` with its stderr to `log`: no shell, the paths are arguments (nothing in them is
// interpreted). True when gnuplot ran and succeeded.
bool run_gnuplot(const std::string& script, const std::string& log);

}  // namespace shaker
