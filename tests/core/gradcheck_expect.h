// EXPECT_GRADCHECK(report): a gradcheck report (core/gradcheck.h) that passed and checked at
// least one element, for the Gradcheck.<Op> tests.
#pragma once

#include <gtest/gtest.h>

#include "core/gradcheck.h"

#define EXPECT_GRADCHECK(report)          \
  do {                                    \
    const GradcheckReport r_ = (report);  \
    EXPECT_TRUE(r_.ok) << r_.str();       \
    EXPECT_GT(r_.checked, 0) << r_.str(); \
  } while (0)
