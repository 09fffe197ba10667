#include "omni_host/backend.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#ifdef OMNI_HOST_HAVE_SERIAL
#include "omni_serial/serial_robot.hpp"
#endif
#ifdef OMNI_HOST_HAVE_SIM
#include "omni_sim/sim_config.hpp"
#include "omni_sim/sim_robot.hpp"
#endif

namespace omni {
namespace host {

namespace {

#ifdef OMNI_HOST_HAVE_SIM
class SimRobotView final : public SimulationView {
 public:
  explicit SimRobotView(sim::SimRobot& robot) : robot_(robot) {}
  SimTruth groundTruth() const override {
    const sim::GroundTruth g = robot_.groundTruth();
    return SimTruth{g.sim_time_s, g.pose, g.twist_world, g.twist_body};
  }
  void resetPose(const Pose2& world_pose) override { robot_.resetPose(world_pose); }
  void setPacing(bool realtime) override { robot_.setPacing(realtime); }
  SimArena arena() const override {
    const sim::ArenaBounds a = robot_.arena();
    return SimArena{a.half_x_m, a.half_y_m};
  }
  double footprintRadiusM() const override { return sim::footprintRadiusM(robot_.config()); }
  SimSensorTruth sensorTruth() const override {
    return {};  // TODO(sim helper): filled from the plant's drawn terms
  }

 private:
  sim::SimRobot& robot_;
};
#endif

[[noreturn]] [[maybe_unused]] void notBuilt(const std::string& kind, const char* option) {
  throw std::runtime_error("omni: backend '" + kind +
                           "' is not part of this build (configured with " + option + "=OFF)");
}

}  // namespace

Backend openBackend(const BackendOptions& o) {
  Backend b;
  if (o.kind == "sim") {
#ifdef OMNI_HOST_HAVE_SIM
    const sim::SimConfig cfg = sim::loadSimConfig(o.robot_yaml, o.noise);
    auto robot = std::make_unique<sim::SimRobot>(cfg, o.seed);
    robot->setPacing(o.realtime);
    b.sim = std::make_unique<SimRobotView>(*robot);
    b.io = std::move(robot);
    return b;
#else
    notBuilt(o.kind, "OMNI_BUILD_OMNI_SIM");
#endif
  }
  if (o.kind == "serial") {
#ifdef OMNI_HOST_HAVE_SERIAL
    // The master microcontroller (or `omni mcu-emulator`) on a serial port:
    // omni_serial/serial_robot.hpp, docs/serial_protocol.md.
    if (o.port.empty())
      throw std::runtime_error("omni: backend 'serial' needs a port (--port DEV, ~serial/port)");
    serial::SerialOptions so;
    so.port = o.port;
    so.baud = o.baud;
    b.io = std::make_unique<serial::SerialRobot>(so);
    return b;
#else
    notBuilt(o.kind, "OMNI_BUILD_OMNI_SERIAL");
#endif
  }
  throw std::runtime_error("omni: unknown backend '" + o.kind + "' (expected sim or serial)");
}

}  // namespace host
}  // namespace omni
