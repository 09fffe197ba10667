// Test helper: the omni_mcu_emulator process (OMNI_MCU_EMULATOR_PATH, set by
// the suite's CMakeLists.txt) on its pty, run to its exit, and its
// --truth-out file.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "omni_test/process.hpp"
#include "omni_test/pty_process.hpp"

namespace omni_test {

/// A line of the emulator's --truth-out file.
struct TruthLine {
  char kind = 0;
  double t = 0, x = 0, y = 0, yaw = 0, vx = 0, vy = 0, wz = 0;
  unsigned watchdog_trips = 0;
  unsigned long setpoints_rx = 0;
  unsigned resets = 0;
};

inline std::vector<TruthLine> readTruth(const std::string& file) {
  std::vector<TruthLine> out;
  std::ifstream f(file);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    TruthLine t;
    is >> t.kind >> t.t >> t.x >> t.y >> t.yaw >> t.vx >> t.vy >> t.wz >> t.watchdog_trips >>
        t.setpoints_rx >> t.resets;
    if (is) out.push_back(t);
  }
  return out;
}

/// omni_mcu_emulator ARGS, serving its pty until stop().
class EmulatorProcess : public PtyProcess {
 public:
  explicit EmulatorProcess(const std::vector<std::string>& args)
      : PtyProcess(withProgram(args), "emulator", 20.0) {}

  /// Runs the emulator binary to completion with `args` and returns its exit
  /// code; its stderr goes to `err` if given (its stdout is dropped).
  static int runToExit(const std::vector<std::string>& args, std::string* err = nullptr) {
    std::string cmd = q(OMNI_MCU_EMULATOR_PATH);
    for (const auto& a : args) cmd += " " + q(a);
    CommandResult r = run(cmd + " 2>&1 >/dev/null");
    if (err != nullptr) *err += r.output;
    return r.exit_code;
  }

 private:
  static std::vector<std::string> withProgram(const std::vector<std::string>& args) {
    std::vector<std::string> argv{OMNI_MCU_EMULATOR_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
};

}  // namespace omni_test
