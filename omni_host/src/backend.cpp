#include "omni_host/backend.hpp"

#include <stdexcept>

#include "omni_serial/serial_robot.hpp"
#include "omni_sim/sim_config.hpp"
#include "omni_sim/sim_robot.hpp"

namespace omni {
namespace host {

std::unique_ptr<RobotIO> openBackend(const BackendOptions& o, sim::SimRobot** sim_out) {
  if (sim_out != nullptr) *sim_out = nullptr;
  if (o.kind == "sim") {
    const sim::SimConfig cfg = sim::loadSimConfig(o.robot_yaml, o.noise);
    auto robot = std::make_unique<sim::SimRobot>(cfg, o.seed);
    robot->setPacing(o.realtime);
    if (sim_out != nullptr) *sim_out = robot.get();
    return robot;
  }
  if (o.kind == "serial") {
    // The master microcontroller (or `omni mcu-emulator`) on a serial port:
    // omni_serial/serial_robot.hpp, docs/serial_protocol.md.
    if (o.port.empty()) throw std::runtime_error("omni: backend 'serial' needs a port (--port DEV, ~serial/port)");
    serial::SerialOptions so;
    so.port = o.port;
    so.baud = o.baud;
    return std::make_unique<serial::SerialRobot>(so);
  }
  throw std::runtime_error("omni: unknown backend '" + o.kind + "' (expected sim or serial)");
}

}  // namespace host
}  // namespace omni
