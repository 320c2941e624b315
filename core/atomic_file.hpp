#pragma once
// Files are written under a temporary name and renamed into place, so an interrupted run never leaves a
// truncated file that looks complete.
#include <functional>
#include <iosfwd>
#include <string>

namespace shaker {

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer);

}  // namespace shaker
