// Shared by the eval/ unit tests: expect a choreo::Error of a kind whose message names something.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/error.h"

namespace choreo::eval::testutil {

inline void ExpectError(const std::function<void()>& call, ErrorKind kind,
                        const std::string& named) {
  try {
    call();
    ADD_FAILURE() << "no error; expected one naming " << named;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
  }
}

}  // namespace choreo::eval::testutil
