// omni_driver: thin main. All behaviour is in OmniDriver (omni_driver.hpp and its parts).
#include <ros/ros.h>

#include <csignal>
#include <exception>
#include <iostream>

#include "omni_ros/driver_params.hpp"
#include "omni_ros/omni_driver.hpp"

namespace {

// SIGTERM (kill, systemd, roslaunch's escalation) ends the node like
// roscpp's own SIGINT handler: ros::ok() turns false, run() returns and the
// driver sends zero set points before the backend is closed. Without it the
// process died with the wheels at their last set point until the MCU's
// watchdog stopped them. ros::requestShutdown only sets a flag.
extern "C" void onSigterm(int) { ros::requestShutdown(); }

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "omni_driver");
  std::signal(SIGTERM, onSigterm);
  try {
    omni::ros_driver::OmniDriver driver(ros::NodeHandle(), ros::NodeHandle("~"));
    driver.run();
  } catch (const omni::ros_driver::ParameterError& e) {
    // stderr directly as well: the process exits before rosconsole/rosout flush.
    std::cerr << "[FATAL] omni_driver: " << e.what() << std::endl;
    ROS_FATAL("omni_driver: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "[FATAL] omni_driver: " << e.what() << std::endl;
    ROS_FATAL("omni_driver: %s", e.what());
    return 1;
  }
  return 0;
}
