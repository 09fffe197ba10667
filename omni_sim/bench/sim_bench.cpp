/// @file sim_bench.cpp
/// @brief omni_sim_bench: real-time factor and per-step cost of the full
///        simulated robot (Bullet step, four motor models, the firmware core's PID loops,
///        encoders, IMU) at the configured physics rate, and resident memory
///        over a long run.
///
///   omni_sim_bench [--minutes M] [--profile NAME] [--robot PATH]
///
/// The robot drives a repeating route (circle, spin, strafe) inside the arena
/// through SimRobot::waitForSample with pacing off, on one thread. Wall time
/// is measured with std::chrono::steady_clock around whole simulated minutes;
/// RSS is read from /proc/self/status after each minute.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"
#include "omni_sim/sim_robot.hpp"

namespace {

long rssKiB() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  int minutes = 10;
  std::string profile = "realistic";
  std::string robot_yaml = std::string(OMNI_SIM_DEFAULT_CONFIG_DIR) + "/robot.yaml";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--minutes") == 0 && i + 1 < argc)
      minutes = static_cast<int>(std::strtol(argv[++i], nullptr, 10));
    else if (std::strcmp(argv[i], "--profile") == 0 && i + 1 < argc)
      profile = argv[++i];
    else if (std::strcmp(argv[i], "--robot") == 0 && i + 1 < argc)
      robot_yaml = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--minutes M] [--profile NAME] [--robot PATH]\n", argv[0]);
      return 2;
    }
  }
  try {
    const omni::sim::SimConfig cfg = omni::sim::loadSimConfig(robot_yaml, profile);
    const omni::OmniKinematics<4> kin(
        omni::presets::paperXBase(cfg.wheels.radius_m, cfg.wheels.distance_m));
    omni::sim::SimRobot robot(cfg, 1);
    robot.resetPose(omni::Pose2{0.0, -0.5, 0.0});
    const omni::Twist2 route[] = {
        {0.3, 0.0, 0.6}, {0.0, 0.0, -1.5}, {0.0, 0.2, 0.0}, {0.0, -0.2, 0.0}};
    const double period = robot.info().sample_period_s;
    const int samples_per_minute = static_cast<int>(std::lround(60.0 / period));
    const int steps_per_sample =
        static_cast<int>(std::lround(period * cfg.simulation.physics_rate_hz));
    std::printf(
        "omni_sim_bench: profile %s, physics %.0f Hz, control %.0f Hz, sample %.0f ms, %d min\n",
        profile.c_str(), cfg.simulation.physics_rate_hz, cfg.simulation.control_rate_hz,
        period * 1e3, minutes);
    const long rss0 = rssKiB();
    omni::SensorSample s;
    double total_wall = 0.0;
    long rss1 = 0;
    for (int m = 0; m < minutes; ++m) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int n = 0; n < samples_per_minute; ++n) {
        // A new leg every 2.5 s (the legs cancel out); the set point every
        // sample, as a host sends it (the firmware's watchdog).
        const auto w = kin.inverse(route[(n / 250) % 4]);
        robot.setWheelSpeeds({w(0), w(1), w(2), w(3)});
        robot.waitForSample(s, 1.0);
      }
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      total_wall += wall;
      const long rss = rssKiB();
      if (m == 0) rss1 = rss;
      std::printf("minute %2d: RTF %6.1f x, %.2f us/step, RSS %ld KiB\n", m + 1, 60.0 / wall,
                  wall * 1e6 / (samples_per_minute * steps_per_sample), rss);
    }
    const double steps = static_cast<double>(minutes) * samples_per_minute * steps_per_sample;
    const omni::sim::GroundTruth g = robot.groundTruth();
    std::printf("total: %.0f s simulated in %.2f s wall: RTF %.1f x, %.2f us per physics step\n",
                g.sim_time_s, total_wall, g.sim_time_s / total_wall, total_wall * 1e6 / steps);
    std::printf(
        "RSS: start %ld KiB, after minute 1 %ld KiB, end %ld KiB (growth after minute 1: %ld "
        "KiB)\n",
        rss0, rss1, rssKiB(), rssKiB() - rss1);
    std::printf("final pose (%.3f, %.3f, %.3f rad)\n", g.pose.x_m, g.pose.y_m, g.pose.yaw_rad);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
