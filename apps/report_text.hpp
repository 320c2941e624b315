#pragma once
// How the reproduction's report writes numbers: a measured value with its error as core/number_format
// rounds it, a plain value to a few significant digits, a key's value exactly, a fixed number of decimals.
// "—" stands for a number that is not there (NaN).
#include <string>

namespace shaker {

std::string plus_minus(double value, double error);  // "0.9040 ± 0.0064"
std::string significant(double value, int digits = 3);
std::string exact_number(double value);  // 12 significant digits: a scene key's value as given
std::string fixed_decimals(double value, int decimals);

}  // namespace shaker
