/// @file number_syntax.hpp
/// @brief The one spelling of numbers the project reads, on the command line
///        (args.hpp) and in YAML files (yaml_file.hpp): decimal only, so that
///        a value means the same wherever it is written.
///          number:  [+-] DIGITS [. [DIGITS]] [(e|E) [+-] DIGITS]
///                   [+-] . DIGITS [(e|E) [+-] DIGITS]
///                   [+-] (.inf | .Inf | .INF)   (YAML's infinity; callers
///                   that need a finite value refuse it by their range)
///          integer: [+-] DIGITS
///        Refused: hex ("0x10", "0x1p4"), "inf"/"nan"/".nan", spaces, "1_000",
///        trailing text, and values beyond a double (1e999) or a long long.
#pragma once

#include <optional>
#include <string_view>

namespace omni {
namespace config {

/// The value of `text` if it is a number of the syntax above, else nullopt.
std::optional<double> parseNumber(std::string_view text);

/// The value of `text` if it is an integer of the syntax above that fits a
/// long long, else nullopt.
std::optional<long long> parseInteger(std::string_view text);

}  // namespace config
}  // namespace omni
