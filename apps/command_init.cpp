// shaker init: the seeded initial layer as extended XYZ, to start both backends from one state.
#include <filesystem>
#include <iostream>

#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "core/initial_state.hpp"
#include "core/xyz_io.hpp"

namespace po = boost::program_options;

namespace shaker {

int command_init(const std::vector<std::string>& args) {
  po::options_description desc("shaker init options");
  add_scene_options(desc);
  // -o/--out names what a subcommand writes, in every subcommand (--output is the older spelling).
  desc.add_options()("out,o", po::value<std::string>(), "extended-XYZ file to write")(
      "output", po::value<std::string>(), "the same as --out");
  auto p = parse(args, desc, "usage: shaker init SCENE -o FILE [--set KEY=VALUE ...]");
  if (p.help) return 0;
  if (p.vm.count("out") == p.vm.count("output"))
    throw InputError("init: give the file to write once, with -o FILE (or --out FILE)");
  const std::string output =
      output_path("--out", p.vm[p.vm.count("out") ? "out" : "output"].as<std::string>());
  if (std::filesystem::is_directory(output))  // before OUTPUT.partial is made beside it
    throw InputError("-o " + output + ": is a directory; give a file name (e.g. " + output + "/initial.xyz)");
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  State s = initial_state(scene);
  write_xyz_file(output, s);
  std::cout << "wrote " << s.size() << " spheres to " << output << "\n";
  return 0;
}

}  // namespace shaker
