/// @file config_error.hpp
/// @brief The one error type of the YAML readers, and its message format.
#pragma once

#include <stdexcept>
#include <string>

namespace omni {
namespace config {

/// A position in a file, 1-based; line 0 = unknown (the message then names
/// only the file).
struct Mark {
  int line = 0;
  int column = 0;
};

/// "FILE:LINE:COL" (or "FILE" when the position is unknown).
std::string where(const std::string& file, const Mark& mark);

/// Bad content in a configuration or waypoint file. what() is
/// "FILE:LINE:COL: key 'a.b' = VALUE: allowed RANGE" or
/// "FILE:LINE:COL: key 'a.b': what was expected".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace config
}  // namespace omni
