#pragma once
// What the soft engine's overlap watchdog says when it stops a run: which contact, how deep, and what to
// change; on the plate, the drive's speed too: a strongly driven gas at a low frequency is the usual
// cause of it.
#include <string>

#include "core/drive.hpp"

namespace shaker {

// overlap_R: the deepest overlap in R; partner < 0 for the plate; limit_R: the watchdog's limit in R.
std::string overlap_watchdog_message(double overlap_R, int particle, int partner, double t, double limit_R,
                                     const Drive& drive);

}  // namespace shaker
