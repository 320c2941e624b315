#pragma once
// How a measured value is printed: its error rounded to two significant digits and the value to the same
// decimal place ("53.70 +- 0.23"; scientific, "(1.000 +- 0.030)e-09", where fixed notation would need more
// than 8 decimals or 8 digits).
#include <string>

namespace shaker {

std::string with_error(double value, double error);

}  // namespace shaker
