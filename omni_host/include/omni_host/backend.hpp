/// @file backend.hpp
/// @brief Opens the robot I/O backend by name: the Bullet simulator ("sim")
///        or the serial link to the master microcontroller ("serial").
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "omni_io/robot_io.hpp"

namespace omni {
namespace sim {
class SimRobot;
}
namespace host {

struct BackendOptions {
  std::string kind = "sim";          ///< "sim" or "serial"
  std::string robot_yaml;            ///< robot.yaml (sim: the whole model)
  std::string noise = "realistic";   ///< sim: profile name or file
  std::uint64_t seed = 1;            ///< sim: seed of every random source
  bool realtime = false;             ///< sim: pace to the wall clock
  std::string port;                  ///< serial: device path
  int baud = 115200;                 ///< serial: line rate [baud]
};

/// Opens the backend. Throws std::runtime_error with a message naming the
/// bad option. `sim_out` (optional) receives the simulator when kind == "sim",
/// for ground truth in evaluation code.
std::unique_ptr<RobotIO> openBackend(const BackendOptions& options,
                                     sim::SimRobot** sim_out = nullptr);

}  // namespace host
}  // namespace omni
