#pragma once
// Input paths that name no regular file (a directory, FIFO or device) are refused before they are read: a
// directory read as an empty scene (the defaults), a FIFO never ends, /dev/zero filled the memory.
#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace shaker {

// Throws InputError "PATH: not a regular file; give WHAT" when PATH exists and is not a regular file (a
// missing path is left to the reader, which says it cannot open it).
inline void refuse_irregular_file(const std::string& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_regular_file(path, error))
    throw InputError(path + ": not a regular file; give " + what);
}

}  // namespace shaker
