/// @file stop_signals.hpp
/// @brief SIGINT / SIGTERM turned into a flag the drive loop polls, so that
///        Ctrl-C stops the wheels through the DriveSupervisor, flushes the
///        outputs and exits 130 / 143, instead of killing the process with
///        the robot still moving (the MCU watchdog would stop it only ~0.5 s
///        later).
#pragma once

#include <csignal>

namespace omni {
namespace host {

/// While an instance lives, SIGINT and SIGTERM set a process-wide flag
/// instead of terminating (no SA_RESTART: blocking calls return EINTR).
/// The destructor restores the previous handlers. Instances may nest.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// The first signal received (SIGINT or SIGTERM), 0 if none; any thread may ask.
  static int pending();
  /// The shell convention for "ended by signal N": 128 + N (130, 143).
  static int exitCode() { return 128 + pending(); }
  /// Forgets a received signal (tests).
  static void clear();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace host
}  // namespace omni
