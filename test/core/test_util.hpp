// Small helpers shared by the core tests.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace omni_test {

/// Expects f() to throw std::invalid_argument whose message contains
/// `needle` (constructors name the bad parameter in their message).
template <typename F>
void expectInvalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace omni_test
