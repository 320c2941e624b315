#include "core/build_info.hpp"

#include "shaker_revision.hpp"  // generated into the build tree at every build

namespace shaker {

const char* git_revision() {
  return SHAKER_GIT_REVISION;
}

const char* program_version() {
  return SHAKER_VERSION;
}

}  // namespace shaker
