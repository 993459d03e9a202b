#pragma once
// Checks that a call throws galm::Error of one kind (the kind decides galm's exit code).
#include <gtest/gtest.h>

#include <string>

#include "common/Error.h"

namespace galm::testing {

/// Runs f; expects a galm::Error of `kind` (any other outcome fails the test).
template <class F>
void expectErrorOfKind(F&& f, ErrorKind kind) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(nameOf(e.kind()), std::string(nameOf(kind))) << e.what();
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a galm::Error: " << e.what();
    return;
  }
  ADD_FAILURE() << "no error thrown";
}

}  // namespace galm::testing
