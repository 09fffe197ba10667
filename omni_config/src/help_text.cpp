/// @file help_text.cpp
#include "omni_config/help_text.hpp"

#include <cstdio>

#include "omni_config/version.hpp"

namespace omni {
namespace config {
namespace {

struct ExitCodeRow {
  int code;
  const char* meaning;
};

constexpr ExitCodeRow kTable[] = {
    {kExitOk, "success"},
    {kExitFailure, "runtime failure (also: an output file could not be written)"},
    {kExitUsage, "bad input: an option, an argument or an input file (nothing was driven)"},
    {kExitNotReached, "omni run: the runs completed but some waypoint was not reached"},
    {kExitNoDevice, "omni probe: no device: the serial port cannot be opened"},
    {kExitNoAnswer, "omni probe: no answer to HELLO within 3 s"},
    {kExitWrongVersion, "omni probe: protocol version mismatch"},
    {kExitUnhealthy,
     "omni probe: unhealthy: no telemetry or no heartbeat echo, > 5 % of the telemetry lost, "
     "or an MCU fault"},
    {kExitSigint, "stopped by SIGINT (Ctrl-C): wheels stopped"},
    {kExitSigterm, "stopped by SIGTERM: wheels stopped"},
};

}  // namespace

const char* exitCodeMeaning(int code) {
  for (const ExitCodeRow& r : kTable) {
    if (r.code == code) return r.meaning;
  }
  return "";
}

std::initializer_list<int> allExitCodes() {
  static constexpr std::initializer_list<int> kAll = {
      kExitOk,       kExitFailure,      kExitUsage,     kExitNotReached, kExitNoDevice,
      kExitNoAnswer, kExitWrongVersion, kExitUnhealthy, kExitSigint,     kExitSigterm};
  return kAll;
}

std::string exitCodesText(std::initializer_list<int> codes) {
  std::string out = "exit codes:\n";
  char line[160];
  for (const int c : codes) {
    std::snprintf(line, sizeof line, "  %-5d%s\n", c, exitCodeMeaning(c));
    out += line;
  }
  return out;
}

std::string helpText(const std::string& usage, std::initializer_list<int> codes) {
  return usage + "\n" + exitCodesText(codes) + "\nversion: " + versionString() + "\n";
}

}  // namespace config
}  // namespace omni
