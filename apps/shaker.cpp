// The shaker command line: subcommands parse, wire and report; the work is in core/ and the backends.
#include <unistd.h>

#include <boost/program_options.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.hpp"
#include "apps/figure_templates.hpp"
#include "apps/world.hpp"
#include "core/build_info.hpp"
#include "core/error.hpp"
#include "core/run.hpp"

namespace {

void print_usage() {
  std::cout << R"(shaker - vibrated granular monolayers, soft-sphere MD and event-driven hard spheres

usage: shaker SUBCOMMAND [options]     (shaker SUBCOMMAND --help or shaker help SUBCOMMAND for its options)
       shaker --version

subcommands:
  run SCENE      run one scene: equilibrate, average T_H, T_V, kurtosis, histograms; write a run directory
  resume DIR     continue a run from DIR/checkpoint.bin (written by --checkpoint-every or on SIGINT/SIGTERM)
  init SCENE     write the seeded initial state of a scene as extended XYZ
  laws SCENE     print the contact law's analytic restitution, contact durations and time step
  keys           list every scene key with its meaning and default
  phase-diagram SCENE --rho LIST --nu LIST
                 a Gamma sweep at every (rho, nu), Gamma_c there, a table and a map: the full phase diagram
  sweep SCENE    lower Gamma from 6 to 0.5 (quasi-static or the paper's ramp), fit Gamma_c; seeds in parallel
  compare SCENE  run both backends from the same initial state and print the differences with their errors
  reproduce      the paper's figures and numbers for both backends, the robustness table: docs/RESULTS.md

SCENE is an INI scene file (see scenes/paper.ini) or 'default' for the built-in paper monolayer.
Any key can be overridden with --set KEY=VALUE. Errors in input exit with status 2.
sweep, phase-diagram and reproduce spread their independent sweeps over MPI ranks (mpirun -np K shaker ...)
and over each process's cores (--jobs N).
)";
}

}  // namespace

namespace {

int dispatch(const std::string& command, const std::vector<std::string>& rest,
             const std::string& command_line) {
  const bool distributed = command == "sweep" || command == "phase-diagram" || command == "reproduce";
  const bool many = shaker::world::launched_ranks() > 1;
  if (many && !distributed)
    throw shaker::InputError(command +
                             " is a single run: start it without mpirun (sweep, phase-diagram and "
                             "reproduce are the subcommands that use MPI ranks)");
  if (many && !shaker::world::built_with_mpi())
    throw shaker::InputError("this shaker was built without MPI, so every rank would run the whole " +
                             command +
                             ": run it without mpirun (it uses --jobs cores), or install libopenmpi-dev and "
                             "rebuild");
  if (command == "run") return shaker::command_run(rest, command_line);
  if (command == "init") return shaker::command_init(rest);
  if (command == "laws") return shaker::command_laws(rest);
  if (command == "keys") return shaker::command_keys(rest);
  if (command == "sweep") return shaker::command_sweep(rest);
  if (command == "phase-diagram") return shaker::command_phase_diagram(rest);
  if (command == "resume") return shaker::command_resume(rest);
  if (command == "compare") return shaker::command_compare(rest);
  if (command == "reproduce") return shaker::command_reproduce(rest);
  throw shaker::InputError("unknown subcommand '" + command + "' (shaker --help lists them)");
}

// Every rank parses the same arguments and fails the same way; one message is enough.
std::ostream& errors() {
  static std::ostream null(nullptr);
  return shaker::world::rank() == 0 ? std::cerr : null;
}

}  // namespace

int main(int argc, char** argv) {
  shaker::world::init(argc, argv);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "--version" || args[0] == "-V")) {
    if (shaker::world::rank() == 0)
      std::cout << "shaker " << shaker::program_version() << " (" << shaker::git_revision() << ")\n"
                << "figure templates: " << shaker::figures_dir() << "\n";
    shaker::world::finalize();
    return 0;
  }
  if (args.size() >= 2 && args[0] == "help")
    args = {args[1], "--help"};  // shaker help SUB = shaker SUB --help
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    if (shaker::world::rank() == 0) print_usage();
    shaker::world::finalize();
    return args.empty() ? 2 : 0;
  }
  std::string command = args[0];
  std::vector<std::string> rest(args.begin() + 1, args.end());
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  // SIGINT, SIGTERM and SIGHUP (a closed terminal, a batch system's warning) stop a run at the end of the
  // current sample slot (a twentieth of a cycle by default), after a checkpoint.
  std::signal(SIGINT, shaker::request_stop);
  std::signal(SIGTERM, shaker::request_stop);
  std::signal(SIGHUP, shaker::request_stop);
  int status = 0;
  try {
    status = dispatch(command, rest, command_line);
  } catch (const shaker::InputError& err) {
    errors() << "shaker: " << err.what() << "\n";
    status = 2;
  } catch (const boost::program_options::error& err) {
    errors() << "shaker " << command << ": " << err.what() << " (shaker " << command << " --help)\n";
    status = 2;
  } catch (const shaker::RunInterrupted& err) {
    errors() << "\nshaker: " << err.what() << "\n";
    status = 128 + shaker::stop_signal();
  } catch (const shaker::IntegrityError& err) {
    std::cerr << "shaker: run stopped: " << err.what() << "\n";
    status = 3;
  } catch (const std::exception& err) {
    std::cerr << "shaker: error: " << err.what() << "\n";
    // A rank failing outside the independent units would leave the others waiting for it.
    if (shaker::world::size() > 1) shaker::world::abort(1);
    status = 1;
  }
  shaker::world::finalize();
  return status;
}
