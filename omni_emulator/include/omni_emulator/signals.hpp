/// @file signals.hpp
/// @brief How the emulator process is stopped: SIGINT and SIGTERM set a stop
///        flag the emulator loop watches (it then stops the wheels and closes
///        its outputs), and SIGPIPE is ignored (a host that goes away must not
///        kill the emulator).
#pragma once

#include <atomic>

namespace omni {
namespace sim {

/// Installs the handlers (once per process).
void installStopSignals();
/// Becomes true at the first SIGINT or SIGTERM.
const std::atomic<bool>& stopRequested();
/// The signal that asked to stop; 0 if none did.
int stopSignal();

}  // namespace sim
}  // namespace omni
