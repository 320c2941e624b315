#pragma once
// The subcommands, one file each (command_*.cpp, phase_diagram.cpp, reproduce.cpp); shaker.cpp dispatches.
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"

namespace shaker {

int command_run(const std::vector<std::string>& args, const std::string& command_line);
int command_resume(const std::vector<std::string>& args);
int command_init(const std::vector<std::string>& args);
int command_laws(const std::vector<std::string>& args);
int command_keys(const std::vector<std::string>& args);
int command_sweep(const std::vector<std::string>& args);
int command_compare(const std::vector<std::string>& args);
int command_phase_diagram(const std::vector<std::string>& args);
int command_reproduce(const std::vector<std::string>& args);

// What `laws --json` prints (with measure: also a pair collision and a plate impact integrated at dt).
std::string laws_json(const Scene& scene, bool measure);

// The printed (or --json) report of a finished run.
int report_run(const RunSummary& r, Backend& backend, const Scene& scene, const RunOptions& options,
               bool json);

}  // namespace shaker
