/// @file test_motor.cpp
/// @brief Wheel speed loops: the Ziegler-Nichols procedure on the simulated
///        motor reproduces the gains in robot.yaml; with them a 150 rpm step
///        settles to within 1 rpm; set points 110..200 rpm are held on average
///        to 0.5 rpm (the paper's Table II experiment).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "omni_core/units.hpp"
#include "omni_sim/tuning.hpp"
#include "sim_test_util.hpp"

namespace omni {
namespace sim {
namespace test {
namespace {

// Re-running the ultimate-gain search must give the gains committed to
// robot.yaml (they were produced by it). 5 % covers the bisection resolution
// and the period measurement (1 ms steps on a ~15 ms period).
TEST(SimMotor, ZieglerNicholsOnTheSimulatedMotorGivesTheConfiguredGains) {
  const SimConfig cfg = load("ideal");
  const UltimateGain u = findUltimateGain(cfg, rpmToRadPerSec(100.0), 0.5, 200.0, 20);
  const PidIdealGains g = zieglerNicholsPid(u);
  std::printf("Ku = %.3f V/(rad/s), Pu = %.4f s -> Kp %.3f V/(rad/s), Ti %.4f s, Td %.4f s\n",
              u.ku_v_per_rad_s, u.pu_s, g.kp, g.ti_s, g.td_s);
  EXPECT_NEAR(g.kp, cfg.wheel_pid.kp_v_per_rad_s, 0.05 * cfg.wheel_pid.kp_v_per_rad_s);
  EXPECT_NEAR(g.ti_s, cfg.wheel_pid.ti_s, 0.05 * cfg.wheel_pid.ti_s);
  EXPECT_NEAR(g.td_s, cfg.wheel_pid.td_s, 0.05 * cfg.wheel_pid.td_s);
  // Sanity of the criterion: 0.8 Ku decays, 1.25 Ku keeps oscillating.
  const double dt = 1.0 / cfg.simulation.physics_rate_hz;
  const double sp = rpmToRadPerSec(100.0);
  const auto below =
      analyseOscillation(pOnlyResponse(cfg, 0.8 * u.ku_v_per_rad_s, sp, 1.0), dt, 0.1, 0.5, 1.0);
  const auto above =
      analyseOscillation(pOnlyResponse(cfg, 1.25 * u.ku_v_per_rad_s, sp, 1.0), dt, 0.1, 0.5, 1.0);
  EXPECT_FALSE(below.sustained(0.9, 0.05 * sp));
  EXPECT_TRUE(above.sustained(0.9, 0.05 * sp));
}

// 150 rpm step on all four wheels (the robot spins in place on the floor),
// with the robot.yaml (ZN) gains. "Settled": after 0.3 s every 1 ms true wheel
// speed stays within 2 rpm (quantization of the 10 ms speed window is
// 0.16 rpm, the limit cycle of the integral with it a little more), and the
// 1 s steady-state mean of both the true and the measured speed is within
// 1 rpm (the accuracy docs/results.md holds the speed loop to, beside Table II).
TEST(SimMotor, StepTo150RpmSettlesWithin1RpmWithZieglerNicholsGains) {
  const SimConfig cfg = load("ideal");
  SimRobot robot(cfg, 1);
  const double sp = rpmToRadPerSec(150.0);
  robot.setWheelSpeeds({sp, sp, sp, sp});
  const int n = static_cast<int>(2.0 * cfg.simulation.physics_rate_hz);
  double peak = 0.0, worst_after = 0.0, t_settle = 0.0;
  std::array<double, 4> mean_true{};
  int n_mean = 0;
  for (int k = 1; k <= n; ++k) {
    robot.setWheelSpeeds({sp, sp, sp, sp});  // as a host does, for the firmware's watchdog
    robot.stepPhysics();
    const GroundTruth g = robot.groundTruth();
    peak = std::max(peak, g.wheel_speed_rad_s[0]);
    const double err_rpm = radPerSecToRpm(std::abs(g.wheel_speed_rad_s[0] - sp));
    if (err_rpm > 0.02 * 150.0) t_settle = g.sim_time_s;
    if (g.sim_time_s > 0.3) worst_after = std::max(worst_after, err_rpm);
    if (g.sim_time_s > 1.0) {
      for (int i = 0; i < 4; ++i) mean_true[i] += g.wheel_speed_rad_s[i];
      ++n_mean;
    }
  }
  std::printf("150 rpm step: overshoot %.1f %%, 2 %% settling %.3f s, worst after 0.3 s %.2f rpm\n",
              100.0 * (peak - sp) / sp, t_settle, worst_after);
  EXPECT_LT(t_settle, 0.3);
  EXPECT_LT(worst_after, 2.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(radPerSecToRpm(mean_true[i] / n_mean), 150.0, 1.0) << "wheel " << i + 1;
  }
  // Measured (what the host sees): 100 samples, 1 s.
  std::array<double, 4> mean_meas{};
  SensorSample s;
  for (int j = 0; j < 100; ++j) {
    robot.setWheelSpeeds({sp, sp, sp, sp});
    robot.waitForSample(s, 1.0);
    for (int i = 0; i < 4; ++i) mean_meas[i] += s.wheel_speed_rad_s[i] / 100.0;
  }
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(radPerSecToRpm(mean_meas[i]), 150.0, 1.0) << "wheel " << i + 1;
}

// The paper's Table II: set points 110..200 rpm, mean of 100 samples per motor.
// Required later: within 0.5 rpm of the set point (the paper got 0.7 rpm).
TEST(SimMotor, SetPoints110To200RpmHeldOnAverageWithinHalfAnRpm) {
  const SimConfig cfg = load("realistic");
  SimRobot robot(cfg, 7);
  SensorSample s;
  for (int step = 0; step < 10; ++step) {
    const double rpm = 110.0 + 10.0 * step;
    const double sp = rpmToRadPerSec(rpm);
    for (int j = 0; j < 50; ++j) {  // 0.5 s to settle
      robot.setWheelSpeeds({sp, sp, sp, sp});
      robot.waitForSample(s, 1.0);
    }
    std::array<double, 4> mean{};
    for (int j = 0; j < 100; ++j) {
      robot.setWheelSpeeds({sp, sp, sp, sp});
      robot.waitForSample(s, 1.0);
      for (int i = 0; i < 4; ++i) mean[i] += s.wheel_speed_rad_s[i] / 100.0;
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(radPerSecToRpm(mean[i]), rpm, 0.5) << "set point " << rpm << " wheel " << i + 1;
    }
  }
}

}  // namespace
}  // namespace test
}  // namespace sim
}  // namespace omni
