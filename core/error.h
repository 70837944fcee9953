// Errors: every failure at a module boundary throws voxgrasp::Error with the values involved.
// Only tools/ catches, prints one line and exits non-zero.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace voxgrasp {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace voxgrasp

// VG_CHECK(cond, "conv3d: input has " << x.ndim() << " dims, expected 5 [B,C,D,H,W]");
// Always evaluated (boundary checks); message is a stream expression.
#define VG_CHECK(cond, msg)                        \
  do {                                             \
    if (!(cond)) {                                 \
      std::ostringstream vg_check_os_;             \
      vg_check_os_ << msg;                         \
      throw ::voxgrasp::Error(vg_check_os_.str()); \
    }                                              \
  } while (0)

#define VG_FAIL(msg)                             \
  do {                                           \
    std::ostringstream vg_check_os_;             \
    vg_check_os_ << msg;                         \
    throw ::voxgrasp::Error(vg_check_os_.str()); \
  } while (0)
