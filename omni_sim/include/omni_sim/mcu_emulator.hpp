/// @file mcu_emulator.hpp
/// @brief The master microcontroller, emulated on a pseudo-terminal: the
///        robot's firmware core (firmware/core) on the simulated board, over
///        the Bullet plant (omni::sim::Sitl), with its UART on the pty at an
///        emulated line rate, and fault injection. The protocol session, the
///        wheel loops, the watchdog and the clamp are the firmware's, so this
///        backend behaves as SimRobot does. Beside the simulator, not in
///        omni_serial: the host's serial driver does not link Bullet.
///
/// `omni mcu-emulator [flags]` and the standalone `omni_mcu_emulator` both call
/// runMcuEmulatorCli(). The first line on stdout is the pty path (flushed).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

namespace omni {
namespace sim {

struct EmulatorOptions {
  std::string robot_yaml;  ///< robot.yaml (default: the package's config/robot.yaml)
  /// robot.yaml of the robot the emulator simulates (plant and board), when it
  /// differs from the one the host believes; empty = robot_yaml.
  std::string plant_yaml;
  std::string noise = "realistic";  ///< noise profile or file
  std::uint64_t seed = 1;
  double start_x_m = 0.0, start_y_m = 0.0,
         start_yaw_rad = 0.0;  ///< world pose at boot; the robot must fit the arena
  int baud = 115200;           ///< emulated line rate, both directions' budget; 0 = unlimited
  double speed = 1.0;          ///< time scale: MCU/plant seconds per wall second
  int period_ms = 0;           ///< telemetry period; 0 = robot.yaml simulation.sample_period_s
  int watchdog_ms = 500;      ///< stop the motors when no set point for this long (MCU time); > the
                              ///< host's stale timeout
  double drop_rate = 0.0;     ///< fraction of bytes dropped
  double corrupt_rate = 0.0;  ///< fraction of bytes with one bit flipped
  std::string fault_dir = "both";  ///< where drop/corrupt apply: tx (MCU->host), rx, both
  double silence_at_s = -1.0;      ///< plant time at which the MCU stops transmitting
  int silence_ms = 0;              ///< for this long
  bool silence_rx = false;         ///< also ignore received bytes while silent
  double reset_at_s = -1.0;        ///< plant time of an emulated MCU reset
  double unplug_at_s = -1.0;       ///< plant time at which the pty is closed (device disappears)
  int unplug_ms = 0;               ///< and re-created after this long
  std::string link;                ///< symlink kept pointing at the current pty (for reconnects)
  std::string truth_out;           ///< ground-truth trace file (evaluation only)
  double duration_s = 0.0;         ///< exit after this plant time; 0 = until SIGINT/SIGTERM
  bool verbose = false;            ///< events on stderr
};

/// Parses flags (argv[0] is the command name). Returns 0 and fills `out`, 1
/// after printing --help (caller exits 0), or 2 after printing an error.
int parseEmulatorArgs(int argc, char** argv, EmulatorOptions& out);

/// Runs the emulator until `stop` becomes true, duration_s elapses or a
/// fatal error. `on_ready(pty_path)` is called once the pty exists. Returns a
/// process exit code. Throws std::runtime_error on a bad configuration.
int runMcuEmulator(const EmulatorOptions& options, const std::atomic<bool>& stop,
                   const std::function<void(const std::string&)>& on_ready);

/// The `omni mcu-emulator` entry point: flags, SIGINT/SIGTERM handling, pty
/// path on stdout. On SIGINT/SIGTERM the wheels are stopped, the pty, link
/// and truth file closed, and the exit code is 130/143. Exit 0 after
/// --duration, 2 bad flags or configuration (e.g. --start outside the arena).
int runMcuEmulatorCli(int argc, char** argv);

}  // namespace sim
}  // namespace omni
