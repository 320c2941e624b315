#include "apps/report_text.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/number_format.hpp"

namespace shaker {

std::string plus_minus(double value, double error) {
  if (!std::isfinite(value)) return "—";
  // One window or one block has no spread to estimate an error from; an exact zero needs none.
  if (error == 0) return value == 0 ? "0" : significant(value, 3) + " (no error estimate)";
  std::string s = with_error(value, error);
  const auto at = s.find("+-");
  if (at != std::string::npos) s.replace(at, 2, "±");
  return s;
}

std::string significant(double value, int digits) {
  if (!std::isfinite(value)) return "—";
  std::ostringstream s;
  s << std::setprecision(digits) << value;
  return s.str();
}

std::string exact_number(double value) {
  std::ostringstream s;
  s << std::setprecision(12) << value;
  return s.str();
}

std::string fixed_decimals(double value, int decimals) {
  if (!std::isfinite(value)) return "—";
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << value;
  return s.str();
}

}  // namespace shaker
