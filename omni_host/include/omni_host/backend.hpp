/// @file backend.hpp
/// @brief Opens the robot I/O backend by name: the Bullet simulator ("sim")
///        or the serial link to the master microcontroller ("serial").
///
/// The factory returns the RobotIO and, for a simulator only, a
/// SimulationView: what evaluation and visualisation code may ask of a
/// simulator (ground truth, placing the robot, pacing, the arena), without
/// seeing the simulator's type. Front ends branch on `sim != nullptr` once,
/// for publishing truth; the drive loop never does.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "omni_core/se2.hpp"
#include "omni_io/robot_io.hpp"

namespace omni {
namespace host {

struct BackendOptions {
  std::string kind = "sim";         ///< "sim" or "serial"
  std::string robot_yaml;           ///< robot.yaml (sim: the whole model)
  std::string noise = "realistic";  ///< sim: profile name or file
  std::uint64_t seed = 1;           ///< sim: seed of every random source
  bool realtime = false;            ///< sim: pace to the wall clock
  std::string port;                 ///< serial: device path
  int baud = 115200;                ///< serial: line rate [baud]
};

/// The simulator's truth (evaluation only: estimators and controllers use
/// SensorSample).
struct SimTruth {
  double sim_time_s = 0.0;  ///< simulation clock [s]
  Pose2 pose{};             ///< base_link in the world frame (arena centre, z up)
  Twist2 twist_world{};     ///< vx, vy in world axes [m/s], wz [rad/s]
  Twist2 twist_body{};      ///< vx, vy in base_link axes [m/s], wz [rad/s]
};

/// Arena extent, world frame: x in [-half_x, half_x], y in [-half_y, half_y].
struct SimArena {
  double half_x_m = 1.2;
  double half_y_m = 1.2;
};

/// What a simulated backend offers beyond RobotIO. It refers to the
/// backend's RobotIO and must not outlive it.
class SimulationView {
 public:
  virtual ~SimulationView() = default;
  virtual SimTruth groundTruth() const = 0;
  /// Places the robot at `world_pose`, at rest (encoder counters keep counting).
  virtual void resetPose(const Pose2& world_pose) = 0;
  /// true: waitForSample() paced to the wall clock; false: as fast as possible.
  virtual void setPacing(bool realtime) = 0;
  virtual SimArena arena() const = 0;
  /// Radius of the circle about base_link that holds the chassis [m].
  virtual double footprintRadiusM() const = 0;
};

/// An opened backend. `sim` is declared after `io`, so it is destroyed first.
struct Backend {
  std::unique_ptr<RobotIO> io;
  std::unique_ptr<SimulationView> sim;  ///< nullptr unless kind == "sim"
};

/// Opens the backend. Throws std::runtime_error with a message naming the
/// bad option (also for a backend left out of this build).
Backend openBackend(const BackendOptions& options);

}  // namespace host
}  // namespace omni
