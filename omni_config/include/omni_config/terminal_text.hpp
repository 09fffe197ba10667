/// @file terminal_text.hpp
/// @brief Text from input files (route names, file names, YAML strings, the
///        values quoted in error messages) on a terminal: control characters
///        are shown, never sent, so a name cannot clear the screen, move the
///        cursor or retitle the window.
#pragma once

#include <string>
#include <string_view>

namespace omni {
namespace config {

/// `text` with every control character written out: C0 controls and DEL as
/// \xHH (\n, \r, \t as such), C1 controls in UTF-8 (U+0080..U+009F) as
/// \u00HH, a backslash as \\. Other bytes (printable ASCII, UTF-8) are kept.
std::string escapeForTerminal(std::string_view text);

}  // namespace config
}  // namespace omni
