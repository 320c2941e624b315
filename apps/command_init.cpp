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
  desc.add_options()("output,o", po::value<std::string>()->required(), "extended-XYZ file to write");
  auto p = parse(args, desc, "usage: shaker init SCENE -o FILE [--set KEY=VALUE ...]");
  if (p.help) return 0;
  const std::string output = p.vm["output"].as<std::string>();
  if (std::filesystem::is_directory(output))  // it used to leave OUTPUT.partial behind
    throw InputError("-o " + output + ": is a directory; give a file name (e.g. " + output + "/initial.xyz)");
  Scene scene = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  State s = initial_state(scene);
  write_xyz_file(p.vm["output"].as<std::string>(), s);
  std::cout << "wrote " << s.size() << " spheres to " << p.vm["output"].as<std::string>() << "\n";
  return 0;
}

}  // namespace shaker
