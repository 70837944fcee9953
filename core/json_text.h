// Small helpers for writing JSON by hand (the command line's --json output, benchmark.json).
#pragma once

#include <string>

namespace voxgrasp {

// A number with `precision` significant digits; NaN and infinities become null.
std::string json_number(double v, int precision = 8);
// A quoted string with ", \ and control characters escaped.
std::string json_string(const std::string& s);

}  // namespace voxgrasp
