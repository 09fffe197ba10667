// Test helper: numbers out of the JSON the project's commands print
// (`omni probe --json`, `omni calibrate --json`, `omni run --json`).
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>

namespace omni_test {

/// The number after the first `"key":` in `json`; NaN if the key is absent
/// (every comparison with it fails, so a missing key fails the test).
inline double jsonNumber(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\":";
  const auto k = json.find(quoted);
  if (k == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + k + quoted.size(), nullptr);
}

}  // namespace omni_test
