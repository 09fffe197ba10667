// Shared by the config fuzzers: the shipped file a target keeps fixed, and
// the rule that a reader may only fail with its own error type.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace omni {
namespace fuzz {

inline std::string shipped(const char* relative) {
  std::ifstream in(std::string(OMNI_FUZZ_CONFIG_DIR) + "/" + relative);
  if (!in) {
    std::fprintf(stderr, "fuzz: cannot read %s/%s\n", OMNI_FUZZ_CONFIG_DIR, relative);
    std::abort();
  }
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Any exception other than the reader's documented one is a finding.
[[noreturn]] inline void unexpected(const char* what) {
  std::fprintf(stderr, "fuzz: unexpected exception: %s\n", what);
  std::abort();
}

inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: invariant violated: %s\n", what);
    std::abort();
  }
}

}  // namespace fuzz
}  // namespace omni
