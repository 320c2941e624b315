#include "core/scene_warnings.hpp"

#include <sstream>

namespace shaker {

std::vector<std::string> scene_warnings(const Scene& s) {
  std::vector<std::string> out;
  // Vibrated-bead experiments use spheres of a millimetre or so; 5 cm is past any the model is meant for.
  if (s.R > 0.05) {
    std::ostringstream w;
    w << "R = " << s.R << " m: spheres " << 2 * s.R << " m across, shaken by a plate amplitude of "
      << s.amplitude() << " m; R is in metres (the paper's: R = 0.595e-3)";
    out.push_back(w.str());
  }
  // A box of a few diameters is mostly a sphere's own periodic images (the paper's holds 92 diameters).
  if (s.N >= 2 && 2 * s.R > s.box_side() / 10) {
    std::ostringstream w;
    w << "the box is " << s.box_side() << " m, " << s.box_side() / (2 * s.R)
      << " diameters across (N = " << s.N << ", rho = " << s.rho
      << "): below 10 a layer is mostly its spheres' periodic images";
    out.push_back(w.str());
  }
  if (s.protocol == "ramp") {
    const double zero = s.ramp_hold_cycles / s.nu + s.tau, averaging = s.equilibrate_cycles / s.nu;
    if (zero <= averaging) {
      std::ostringstream w;
      w << "the ramp reaches Gamma = 0 at t = " << zero << " s (ramp_hold_cycles / nu + tau), before the "
        << "averaging starts at t = " << averaging << " s (equilibrate_cycles / nu): the averages are of a "
        << "layer on a still plate";
      out.push_back(w.str());
    }
  }
  return out;
}

}  // namespace shaker
