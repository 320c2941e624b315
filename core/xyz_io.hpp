#pragma once
// Extended XYZ (OVITO, ASE): the one state format for initial states, snapshots and hand-over.
//   N
//   Lattice="L 0 0 0 L 0 0 0 H" Properties=species:S:1:id:I:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3
//   Time=t pbc="T T F" [Cycle=c plate_height=z_p]
//   X id x y z R vx vy vz wx wy wz
// Numbers are written with 17 significant digits so that a state round-trips bit-exactly. H frames the
// layer (there is no ceiling). Files without the id column (before it was added) are read too.
#include <iosfwd>
#include <string>

#include "core/state.hpp"

namespace shaker {

void write_xyz(std::ostream& out, const State& state, const std::string& extra_comment = "");
// Writes to path atomically (temporary file, then rename).
void write_xyz_file(const std::string& path, const State& state, const std::string& extra_comment = "");
// Throws InputError with file and line on any malformed input.
State read_xyz_file(const std::string& path);
State read_xyz(std::istream& in, const std::string& name);

}  // namespace shaker
