#pragma once
// Errors a user can cause. The driver prints what() on one line and exits with status 2.
#include <stdexcept>
#include <string>

namespace shaker {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// A run that can no longer be trusted (NaN, overlap beyond bound, collapse that no remedy resolves).
class IntegrityError : public std::runtime_error {
 public:
  explicit IntegrityError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace shaker
