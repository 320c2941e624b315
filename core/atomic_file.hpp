#pragma once
// Files are written under a temporary name and renamed into place, so an interrupted run never leaves a
// truncated file that looks complete. The file is synced before the rename and its directory before and after
// it, so that a crash of the machine (not only of the process) cannot leave a renamed but empty file.
#include <functional>
#include <iosfwd>
#include <string>

namespace shaker {

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer);
// The same for a whole text at once.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace shaker
