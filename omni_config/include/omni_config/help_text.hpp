/// @file help_text.hpp
/// @brief The one format of every command's --help (the `omni` commands and
///        the microcontroller emulator): the command's own text (usage line,
///        description, "options:" with units), then its exit codes from the
///        one table below, then the version. A new command writes its usage
///        text and names its codes:
///          if (printedHelp(a, kUsage, {kExitOk, kExitFailure, kExitUsage})) return 0;
#pragma once

#include <initializer_list>
#include <string>

namespace omni {
namespace config {

/// Every exit code a program of the project returns, once.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;       ///< runtime failure, an output not written
inline constexpr int kExitUsage = 2;         ///< bad option, argument or input file
inline constexpr int kExitNotReached = 3;    ///< omni run: a waypoint was not reached
inline constexpr int kExitNoDevice = 4;      ///< omni probe
inline constexpr int kExitNoAnswer = 5;      ///< omni probe
inline constexpr int kExitWrongVersion = 6;  ///< omni probe
inline constexpr int kExitUnhealthy = 7;     ///< omni probe
inline constexpr int kExitSigint = 130;      ///< 128 + SIGINT, the shell's convention
inline constexpr int kExitSigterm = 143;     ///< 128 + SIGTERM

/// What exit code `code` means (the table's text), "" if it is not in the table.
const char* exitCodeMeaning(int code);

/// Every code of the table, in order: what `omni --help` lists.
std::initializer_list<int> allExitCodes();

/// "exit codes:\n  0    success\n  ..." for `codes`, one line each.
std::string exitCodesText(std::initializer_list<int> codes);

/// `usage` (ending in a newline), a blank line, exitCodesText(codes), and
/// "version: " versionString(): the whole --help of a command.
std::string helpText(const std::string& usage, std::initializer_list<int> codes);

}  // namespace config
}  // namespace omni
