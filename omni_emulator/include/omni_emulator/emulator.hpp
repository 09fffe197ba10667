/// @file emulator.hpp
/// @brief The master microcontroller, emulated on a pseudo-terminal: the
///        robot's firmware core (firmware/core) on the simulated board, over
///        the Bullet plant (omni::sim::Sitl), with its UART on the pty at an
///        emulated line rate, and fault injection. The protocol session, the
///        wheel loops, the watchdog and the clamp are the firmware's, so this
///        backend behaves as SimRobot does. Its own component (omni_emulator),
///        not in omni_sim or omni_serial: neither the simulator's users nor the
///        host's serial driver need a pty.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "omni_emulator/fault_injection.hpp"
#include "omni_emulator/options.hpp"
#include "omni_emulator/pty_port.hpp"
#include "omni_emulator/truth_writer.hpp"
#include "omni_emulator/uart_line.hpp"
#include "omni_sim/sim_config.hpp"
#include "omni_sim/sitl.hpp"

namespace omni {
namespace sim {

class McuEmulator {
 public:
  /// Loads the robot and the plant and places it at --start. Throws
  /// std::runtime_error on a bad configuration (e.g. --start outside the arena).
  explicit McuEmulator(const EmulatorOptions& options);
  /// Writes the final truth line; closes the truth file, the pty and the link.
  ~McuEmulator();
  McuEmulator(const McuEmulator&) = delete;
  McuEmulator& operator=(const McuEmulator&) = delete;

  /// Creates the pty (and the --link symlink).
  void openPty();
  const std::string& ptyPath() const { return pty_.path(); }
  /// Runs until `stop` becomes true or --duration elapses. Returns 0.
  int run(const std::atomic<bool>& stop);
  /// Stops the wheels (set points 0 and the bridges cut at duty 0, without
  /// waiting for the watchdog) and runs the plant until it is seen at rest
  /// (wheels below kRestWheelRadS, chassis below 1 mm/s and 1 mrad/s; at most
  /// kStopTimeoutS of plant time), so that the final truth line is a robot
  /// standing still; logs which it was (still turning: at how many rad/s).
  void stopWheels();
  static constexpr double kStopTimeoutS = 2.0;     ///< plant time [s]
  static constexpr double kRestWheelRadS = 0.01;  ///< true wheel speed [rad/s]

 private:
  using Clock = std::chrono::steady_clock;

  void samplePeriod();
  void applyFaults();
  void resetMcu();
  void unplug();
  void replugIfDue(Clock::time_point now);
  /// Waits for host bytes until `wait` has passed, feeding them to the MCU.
  void listen(Clock::duration wait);
  void receive(const std::uint8_t* data, std::size_t n);
  std::uint32_t bootId(std::uint64_t boot) const;
  TruthRecord truthRecord() const;
  /// An event on stderr with --verbose, stamped with the plant time.
  template <class... A>
  void log(const char* fmt, A... a) const {
    if (!o_.verbose) return;
    std::fprintf(stderr, "[mcu %8.3f] ", plant_t_);
    std::fprintf(stderr, fmt, a...);
    std::fputc('\n', stderr);
  }

  EmulatorOptions o_;
  ByteFaults faults_;
  SimConfig cfg_;
  Sitl sitl_;
  EmulatedLine line_;
  double period_s_;
  FaultSchedule schedule_;
  PtyPort pty_;
  std::unique_ptr<TruthWriter> truth_;

  // Emulator-wide (survive MCU resets)
  std::uint64_t plant_tick_ = 0;
  double plant_t_ = 0.0, last_truth_t_ = -1.0;
  bool unplugged_ = false;
  Clock::time_point replug_at_{};
  std::uint64_t setpoints_before_reset_ = 0;
  unsigned total_watchdog_trips_ = 0, resets_ = 0;
  std::uint16_t last_trips_ = 0;
};

/// Runs the emulator until `stop` becomes true, duration_s elapses or a
/// fatal error, then stops the wheels. `on_ready(pty_path)` is called once
/// the pty exists. Returns a process exit code. Throws std::runtime_error on
/// a bad configuration.
int runMcuEmulator(const EmulatorOptions& options, const std::atomic<bool>& stop,
                   const std::function<void(const std::string&)>& on_ready);

}  // namespace sim
}  // namespace omni
