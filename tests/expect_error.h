// Shared test helpers for bad-input tests: the message of the voxgrasp::Error that `fn` throws.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace voxgrasp::test {

// The message of the voxgrasp::Error `fn` throws, or "(no error)" when it returns normally.
template <typename Fn>
std::string error_message_of(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Expects `fn` to throw voxgrasp::Error whose message contains `needle`.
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
