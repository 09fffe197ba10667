#include "omni_emulator/mcu_emulator.hpp"

#include <cstdio>
#include <exception>
#include <string>

#include "omni_config/terminal_text.hpp"
#include "omni_emulator/pil_emulator.hpp"
#include "omni_emulator/signals.hpp"

namespace omni {
namespace sim {

int runMcuEmulatorCli(int argc, char** argv) {
  EmulatorOptions o;
  const int r = parseEmulatorArgs(argc, argv, o);
  if (r == 1) return 0;
  if (r != 0) return r;
  installStopSignals();
  try {
    const auto on_ready = [](const std::string& path) {
      std::printf("%s\n", path.c_str());
      std::fflush(stdout);
    };
    // --firmware: the real image in QEMU (processor in the loop).
    const int code = o.firmware.empty() ? runMcuEmulator(o, stopRequested(), on_ready)
                                        : runPilEmulator(o, stopRequested(), on_ready);
    // Stopped by a signal: the shell's convention, 128 + signal number
    // (130 SIGINT, 143 SIGTERM).
    if (stopSignal() != 0) return 128 + stopSignal();
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omni mcu-emulator: %s\n", config::escapeForTerminal(e.what()).c_str());
    return 2;
  }
}

}  // namespace sim
}  // namespace omni
