// Shared test helper: expects `fn` to throw voxgrasp::Error whose message contains `needle`.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace voxgrasp::test {

template <typename Fn>
void expect_error(Fn fn, const std::string& needle) {
  try {
    fn();
    ADD_FAILURE() << "expected an error containing '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
  }
}

}  // namespace voxgrasp::test
