#pragma once
// The drive protocols a scene can name (`protocol = ...`), each a function that lays out the amplitude's
// envelope. Adding one is a function here and a line in the table of drive_protocols.cpp.
#include <string>
#include <vector>

#include "core/drive_envelope.hpp"

namespace shaker {

struct Scene;

struct DriveProtocolEntry {
  const char* name;
  const char* help;  // one line for `shaker keys`
  DriveEnvelope (*lay_out)(const Scene&);
};

const std::vector<DriveProtocolEntry>& drive_protocols();
// The entry named `name`, or nullptr.
const DriveProtocolEntry* find_drive_protocol(const std::string& name);
// "constant | ramp | ...", for messages and help.
std::string drive_protocol_names();

}  // namespace shaker
