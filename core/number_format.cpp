#include "core/number_format.hpp"

#include <cmath>
#include <cstdio>

namespace shaker {

std::string with_error(double value, double error) {
  char text[96];
  // An error below a double's precision of the value (an exact mean, say) has no digit to round to either.
  if (!(error > 1e-12 * std::abs(value)) || !std::isfinite(error) || !std::isfinite(value)) {
    std::snprintf(text, sizeof text, "%.4g +- %.2g", value, error);
    return text;
  }
  // Decimals that keep two significant digits of the error; rounding 0.0996 to 0.10 needs one fewer.
  int decimals = 1 - static_cast<int>(std::floor(std::log10(error)));
  if (std::round(error * std::pow(10.0, decimals)) >= 100) --decimals;
  const double magnitude = std::max(std::abs(value), error);
  if (decimals <= 8 && magnitude < 1e8) {
    if (decimals >= 0) {
      std::snprintf(text, sizeof text, "%.*f +- %.*f", decimals, value, decimals, error);
    } else {  // errors of 100 and more: whole numbers rounded to the error's second digit
      const double unit = std::pow(10.0, -decimals);
      std::snprintf(text, sizeof text, "%.0f +- %.0f", std::round(value / unit) * unit,
                    std::round(error / unit) * unit);
    }
    return text;
  }
  const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  const double scale = std::pow(10.0, exponent);
  const int shown = std::max(0, decimals + exponent);
  std::snprintf(text, sizeof text, "(%.*f +- %.*f)e%+03d", shown, value / scale, shown, error / scale,
                exponent);
  return text;
}

}  // namespace shaker
