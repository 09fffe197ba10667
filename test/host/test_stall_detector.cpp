// StallDetector (wheels turning, body still) on hand-made readings, then
// inside DriveSupervisor on the fake robot held against a wall. Defaults:
// turning above 1 rad/s, still below 0.03 m/s and 0.05 rad/s, for > 0.5 s.
#include <gtest/gtest.h>

#include <stdexcept>

#include "fake_robot.hpp"
#include "omni_host/drive_supervisor.hpp"
#include "omni_host/stall_detector.hpp"

using omni::Twist2;
using omni::host::DriveSupervisor;
using omni::host::StallConfig;
using omni::host::StallDetector;
using omni::host::SupervisorConfig;
using omni_host_test::FakeRobot;
using omni_host_test::hostConfig;

namespace {

constexpr std::array<double, 4> kSix{6.0, -6.0, 6.0, -6.0};

/// Feeds `n` samples 10 ms apart from t0_s; returns whether any started a stall.
bool feed(StallDetector& d, double t0_s, int n, const std::array<double, 4>& wheels,
          const Twist2& body, double rate_rad_s) {
  bool started = false;
  for (int i = 0; i < n; ++i)
    started = d.update(t0_s + 0.01 * i, wheels, body, rate_rad_s) || started;
  return started;
}

}  // namespace

TEST(StallDetector, WheelsAtSixRadPerSecondBodyStillForSixTenthsIsAStall) {
  StallDetector d;
  // Samples at 0.00 .. 0.60 s: the stretch starts at 0 and passes 0.5 s at 0.51 s.
  EXPECT_TRUE(feed(d, 0.0, 61, kSix, Twist2{}, 0.0));
  EXPECT_TRUE(d.stalled());
  EXPECT_NEAR(d.stillForS(), 0.60, 1e-9);
  EXPECT_DOUBLE_EQ(d.wheelSpeedRadS(), 6.0);
  EXPECT_EQ(d.stalls(), 1);
  EXPECT_NEAR(d.firstStallS(), 0.51, 1e-9);
  EXPECT_NEAR(d.stalledTotalS(), 0.60, 1e-9);
}

TEST(StallDetector, FourTenthsOfASecondIsNot) {
  StallDetector d;
  EXPECT_FALSE(feed(d, 0.0, 41, kSix, Twist2{}, 0.0));  // 0.00 .. 0.40 s
  EXPECT_FALSE(d.stalled());
  EXPECT_NEAR(d.stillForS(), 0.40, 1e-9);
  // The body moves (0.3 m/s): the stretch ends and starts again from zero.
  EXPECT_FALSE(feed(d, 0.41, 1, kSix, Twist2{0.3, 0.0, 0.0}, 0.0));
  EXPECT_DOUBLE_EQ(d.stillForS(), 0.0);
  EXPECT_FALSE(feed(d, 0.42, 41, kSix, Twist2{}, 0.0));
  EXPECT_FALSE(d.everStalled());
}

TEST(StallDetector, MovingTurningOrStillWheelsAreNot) {
  StallDetector moving, turning, still_wheels, nan_body;
  EXPECT_FALSE(feed(moving, 0.0, 200, kSix, Twist2{0.0, 0.3, 0.0}, 0.0));  // strafing
  EXPECT_FALSE(feed(turning, 0.0, 200, kSix, Twist2{}, 1.25));             // spinning (gyro)
  EXPECT_FALSE(feed(still_wheels, 0.0, 200, {0.9, 0.9, 0.9, 0.9}, Twist2{}, 0.0));  // <= 1 rad/s
  EXPECT_FALSE(feed(nan_body, 0.0, 200, kSix, Twist2{std::nan(""), 0.0, 0.0}, 0.0));
  EXPECT_FALSE(moving.everStalled() || turning.everStalled() || still_wheels.everStalled() ||
               nan_body.everStalled());
}

TEST(StallDetector, RefusesBadSettingsNamingThem) {
  StallConfig c;
  c.hold_s = 0.0;
  try {
    StallDetector d(c);
    FAIL() << "hold_s = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stall.hold_s"), std::string::npos) << e.what();
  }
  SupervisorConfig sc;
  sc.stall.wheel_speed_rad_s = -1.0;
  EXPECT_THROW(omni::host::validateSupervisorConfig(sc), std::invalid_argument);
}

namespace {

/// The supervisor on the fake robot, the robot's clock as its own, the
/// command repeated every sample (as a teleop does).
struct Drive {
  omni::host::HostConfig cfg = hostConfig();
  FakeRobot robot{cfg};
  double clock_s = 0.0;
  DriveSupervisor sup{cfg, robot, SupervisorConfig{}, [this] { return clock_s; }};

  Drive() {
    for (int i = 0; i < 1000 && !sup.lastStep().events.calibration_done; ++i) tick();
  }
  void tick() {
    clock_s += robot.info().sample_period_s;
    sup.step(0.1);
  }
  /// Spins at 1.25 rad/s (every wheel 1.25 * 0.24 / 0.05 = 6 rad/s) for n
  /// samples; returns how many raised stall_started.
  int spin(int n) {
    int started = 0;
    for (int i = 0; i < n; ++i) {
      sup.velocity(Twist2{0.0, 0.0, 1.25});
      tick();
      started += sup.lastStep().events.stall_started ? 1 : 0;
    }
    return started;
  }
};

}  // namespace

TEST(StallDetector, SupervisorReportsARobotSpinningIntoAnObstacle) {
  Drive d;
  ASSERT_TRUE(d.sup.calibrated());
  // Free spin: the ramp (6 rad/s^2) reaches 1.25 rad/s in 0.21 s; 1 s in all.
  EXPECT_EQ(d.spin(100), 0);
  EXPECT_NEAR(d.sup.stall().wheelSpeedRadS(), 6.0, 1e-9);
  EXPECT_FALSE(d.sup.stall().stalled());
  // Held: the wheels keep turning at 6 rad/s, the followers and the gyro
  // (0.01 rad/s bias less the calibration's 0.01) read zero. The stretch
  // starts at the first held sample and passes 0.5 s at the 52nd: 60 samples
  // (0.59 s) are a stall, raised once.
  d.robot.blocked = true;
  EXPECT_EQ(d.spin(60), 1);
  EXPECT_TRUE(d.sup.stall().stalled());
  EXPECT_NEAR(d.sup.stall().stillForS(), 0.59, 1e-6);
  // Released: it moves again, the stall ends (the record of it stays).
  d.robot.blocked = false;
  d.spin(1);
  EXPECT_FALSE(d.sup.stall().stalled());
  EXPECT_EQ(d.sup.stall().stalls(), 1);
}

TEST(StallDetector, SupervisorSaysNothingWhenHeldBrieflyOrMoving) {
  Drive d;
  d.spin(100);
  d.robot.blocked = true;
  EXPECT_EQ(d.spin(40), 0);  // 0.39 s held
  EXPECT_FALSE(d.sup.stall().stalled());
  EXPECT_NEAR(d.sup.stall().stillForS(), 0.39, 1e-6);
  d.robot.blocked = false;
  EXPECT_EQ(d.spin(200), 0);  // turning freely again for 2 s
  EXPECT_FALSE(d.sup.stall().everStalled());
}
