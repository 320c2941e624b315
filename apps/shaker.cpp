// The shaker command line: subcommands parse, wire and report; the work is in core/ and the backends.
#include <unistd.h>

#include <boost/program_options.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/commands.hpp"
#include "core/error.hpp"
#include "core/run.hpp"

namespace {

void print_usage() {
  std::cout << R"(shaker - vibrated granular monolayers, soft-sphere MD and event-driven hard spheres

usage: shaker SUBCOMMAND [options]     (shaker SUBCOMMAND --help for its options)

subcommands:
  run SCENE      run one scene: equilibrate, average T_H, T_V, kurtosis, histograms; write a run directory
  resume DIR     continue a run from DIR/checkpoint.bin (written by --checkpoint-every or on SIGINT/SIGTERM)
  init SCENE     write the seeded initial state of a scene as extended XYZ
  laws SCENE     print the contact law's analytic restitution, contact durations and time step
  keys           list every scene key with its meaning and default
  sweep SCENE    lower Gamma from 6 to 0.5 (quasi-static or the paper's ramp), fit Gamma_c; seeds in parallel
  compare SCENE  run both backends from the same initial state and print the differences with their errors
  reproduce      the paper's figures and numbers for both backends, the robustness table: docs/RESULTS.md

SCENE is an INI scene file (see scenes/paper.ini) or 'default' for the built-in paper monolayer.
Any key can be overridden with --set KEY=VALUE. Errors in input exit with status 2.
)";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage();
    return args.empty() ? 2 : 0;
  }
  std::string command = args[0];
  std::vector<std::string> rest(args.begin() + 1, args.end());
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  // SIGINT and SIGTERM stop a run at the end of its cycle, after a checkpoint.
  std::signal(SIGINT, shaker::request_stop);
  std::signal(SIGTERM, shaker::request_stop);
  try {
    if (command == "run") return shaker::command_run(rest, command_line);
    if (command == "init") return shaker::command_init(rest);
    if (command == "laws") return shaker::command_laws(rest);
    if (command == "keys") return shaker::command_keys(rest);
    if (command == "sweep") return shaker::command_sweep(rest);
    if (command == "resume") return shaker::command_resume(rest);
    if (command == "compare") return shaker::command_compare(rest);
    if (command == "reproduce") return shaker::command_reproduce(rest);
    std::cerr << "shaker: unknown subcommand '" << command << "' (shaker --help lists them)\n";
    return 2;
  } catch (const shaker::InputError& err) {
    std::cerr << "shaker: " << err.what() << "\n";
    return 2;
  } catch (const boost::program_options::error& err) {
    std::cerr << "shaker " << command << ": " << err.what() << " (shaker " << command << " --help)\n";
    return 2;
  } catch (const shaker::RunInterrupted& err) {
    std::cerr << "\nshaker: " << err.what() << "\n";
    return 128 + shaker::stop_signal();
  } catch (const shaker::IntegrityError& err) {
    std::cerr << "shaker: run stopped: " << err.what() << "\n";
    return 3;
  } catch (const std::exception& err) {
    std::cerr << "shaker: error: " << err.what() << "\n";
    return 1;
  }
}
