#pragma once
// Errors a user can cause. The driver prints what() on one line and exits with status 2.
#include <stdexcept>
#include <string>

namespace shaker {

// What the user gave is quoted in messages; a control character in it (a newline in --set, a damaged file's
// bytes) is shown escaped, so that the message stays one line.
inline std::string printable(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : text)
    if (c < 0x20 || c == 0x7f)
      out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
    else
      out += static_cast<char>(c);
  return out;
}

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(printable(what)) {}
};

// A run that can no longer be trusted (NaN, overlap beyond bound, collapse that no remedy resolves).
class IntegrityError : public std::runtime_error {
 public:
  explicit IntegrityError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace shaker
