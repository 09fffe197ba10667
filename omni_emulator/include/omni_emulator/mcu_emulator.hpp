/// @file mcu_emulator.hpp
/// @brief The emulator as a program: `omni mcu-emulator [flags]` and the
///        standalone `omni_mcu_emulator` both call runMcuEmulatorCli(). The
///        first line on stdout is the pty path (flushed). The pieces: flags
///        (options.hpp), the loop (emulator.hpp), the pty (pty_port.hpp), the
///        line and its faults (uart_line.hpp, fault_injection.hpp), the truth
///        trace (truth_writer.hpp), the stop signals (signals.hpp).
#pragma once

#include "omni_emulator/emulator.hpp"
#include "omni_emulator/options.hpp"

namespace omni {
namespace sim {

/// Flags, SIGINT/SIGTERM handling, pty path on stdout. On SIGINT/SIGTERM the
/// wheels are stopped, the pty, link and truth file closed, and the exit
/// code is 130/143. Exit 0 after --duration, 2 bad flags or configuration
/// (e.g. --start outside the arena).
int runMcuEmulatorCli(int argc, char** argv);

}  // namespace sim
}  // namespace omni
