#pragma once
// What built this binary, for summary.json and the checkpoint format.
namespace shaker {

// The git revision at build time (cmake/revision.cmake runs at every build), "-dirty" with uncommitted
// changes, "unknown" outside a git checkout.
const char* git_revision();

}  // namespace shaker
