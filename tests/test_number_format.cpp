// Values with errors as printed: the error to two significant digits, the value to the same place (the
// expected strings are worked by hand from that rule).
#include <catch2/catch.hpp>

#include "core/number_format.hpp"

using shaker::with_error;

TEST_CASE("a value is printed to the decimal place of its error's second digit", "[format]") {
  CHECK(with_error(53.7, 0.2286) == "53.70 +- 0.23");
  CHECK(with_error(6.544, 0.07) == "6.544 +- 0.070");
  CHECK(with_error(-0.5, 0.012) == "-0.500 +- 0.012");
  CHECK(with_error(0.00537, 2.3e-5) == "0.005370 +- 0.000023");
  CHECK(with_error(390.2, 2.6) == "390.2 +- 2.6");
  // 0.0996 rounds to 0.10, which has its two digits one place higher.
  CHECK(with_error(1.2345, 0.0996) == "1.23 +- 0.10");
  // Errors of 100 and more: whole numbers rounded to the tens.
  CHECK(with_error(12344, 123) == "12340 +- 120");
  // Beyond 8 decimals or 8 digits: scientific, one exponent for both.
  CHECK(with_error(1e-9, 3e-11) == "(1.000 +- 0.030)e-09");
  CHECK(with_error(2.5e8, 1e6) == "(2.500 +- 0.010)e+08");
  // No error to round to: four significant digits.
  CHECK(with_error(3.0, 0.0) == "3 +- 0");
  // Nor an error below the value's last digits: asked for 150 decimals, it gave a line of zeros.
  CHECK(with_error(1.5, 1e-152) == "1.5 +- 1e-152");
}
