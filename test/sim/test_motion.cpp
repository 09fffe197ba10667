/// @file test_motion.cpp
/// @brief Physical motion scenarios on the `ideal` profile: the robot follows
///        the inverse kinematics (within 3 % after settling: the simulator
///        must do what the kinematics say before anything is measured on it), drives
///        circles (not rectangles), stops at walls, and its motor-encoder
///        odometry matches ground truth.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <vector>

#include "omni_core/angles.hpp"
#include "sim_test_util.hpp"

namespace omni {
namespace sim {
namespace test {
namespace {

struct TwistCase {
  const char* name;
  Twist2 twist;
  Pose2 start;
};

/// Mean body twist from ground truth over `seconds` while commanding `twist`.
Twist2 meanBodyTwist(SimRobot& robot, const OmniKinematics<4>& k, const Twist2& twist,
                     double seconds) {
  Twist2 sum{};
  int n = 0;
  drive(robot, k, twist, seconds, [&](const SensorSample&) {
    const GroundTruth g = robot.groundTruth();
    sum.vx_m_s += g.twist_body.vx_m_s;
    sum.vy_m_s += g.twist_body.vy_m_s;
    sum.wz_rad_s += g.twist_body.wz_rad_s;
    ++n;
  });
  return scale(sum, 1.0 / n);
}

// Forward, strafe, diagonal, spin in place, spin while translating. Starting
// poses keep the 2.4 m arena clear for 1 s of settling plus 1.5 s of measuring.
// Tolerance: the 3 % of the command's magnitude, per component, with
// wz scaled by d (the wheel lever) so that both share one speed scale.
TEST(SimMotion, CommandedTwistsFollowInverseKinematicsWithin3Percent) {
  const SimConfig cfg = load("ideal");
  const auto k = kinematics(cfg);
  const double d = cfg.wheels.distance_m;
  const std::vector<TwistCase> cases = {
      {"forward", {0.3, 0.0, 0.0}, {-0.8, 0.0, 0.0}},
      {"strafe", {0.0, 0.3, 0.0}, {0.0, -0.8, 0.0}},
      {"diagonal", {0.2, -0.2, 0.0}, {-0.6, 0.6, 0.0}},
      {"spin", {0.0, 0.0, 1.5}, {0.0, 0.0, 0.0}},
      {"spin_translate", {0.25, 0.1, 0.8}, {0.0, -0.3, 0.0}},
  };
  for (const auto& c : cases) {
    SimRobot robot(cfg, 1);
    robot.resetPose(c.start);
    ramp(robot, k, Twist2{}, c.twist, 0.5);
    drive(robot, k, c.twist, 0.5);
    const Twist2 m = meanBodyTwist(robot, k, c.twist, 1.5);
    const double mag =
        std::max(std::hypot(c.twist.vx_m_s, c.twist.vy_m_s), std::abs(c.twist.wz_rad_s) * d);
    const double tol = 0.03 * mag;
    std::printf("%-15s cmd (%.3f %.3f %.3f) got (%.4f %.4f %.4f)\n", c.name, c.twist.vx_m_s,
                c.twist.vy_m_s, c.twist.wz_rad_s, m.vx_m_s, m.vy_m_s, m.wz_rad_s);
    EXPECT_NEAR(m.vx_m_s, c.twist.vx_m_s, tol) << c.name;
    EXPECT_NEAR(m.vy_m_s, c.twist.vy_m_s, tol) << c.name;
    EXPECT_NEAR(m.wz_rad_s * d, c.twist.wz_rad_s * d, tol) << c.name;
    // The chassis stays on its wheels (no bouncing): z within 1 mm of R.
    EXPECT_NEAR(robot.groundTruth().chassis_z_m, cfg.wheels.radius_m, 1e-3) << c.name;
  }
}

// Constant body twist (vx, wz) must trace a circle of radius vx / wz. Bullet
// reports of omni/mecanum robots driving rectangles come from friction clipped
// per axis; that shows as a radius that varies with the heading. Tolerances:
// radius within 1 % and every point within 3 mm of the fitted circle.
TEST(SimMotion, ConstantTwistDrivesACircleNotARectangle) {
  const SimConfig cfg = load("ideal");
  const auto k = kinematics(cfg);
  const Twist2 t{0.3, 0.0, 0.6};
  const double r_expected = t.vx_m_s / t.wz_rad_s;  // 0.5 m
  SimRobot robot(cfg, 1);
  robot.resetPose(Pose2{0.0, -r_expected, 0.0});  // circle centred on the arena
  ramp(robot, k, Twist2{}, t, 0.5);
  drive(robot, k, t, 1.0);
  std::vector<double> xs, ys;
  const double period = kTwoPi / t.wz_rad_s;
  drive(robot, k, t, period, [&](const SensorSample&) {
    const GroundTruth g = robot.groundTruth();
    xs.push_back(g.pose.x_m);
    ys.push_back(g.pose.y_m);
  });
  // Kasa algebraic circle fit: x^2 + y^2 + D x + E y + F = 0 (3x3 normal equations).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const Eigen::Vector3d row(xs[i], ys[i], 1.0);
    A += row * row.transpose();
    b -= row * (xs[i] * xs[i] + ys[i] * ys[i]);
  }
  const Eigen::Vector3d s = A.ldlt().solve(b);
  const double cx = -s(0) / 2, cy = -s(1) / 2;
  const double r = std::sqrt(cx * cx + cy * cy - s(2));
  double worst = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    worst = std::max(worst, std::abs(std::hypot(xs[i] - cx, ys[i] - cy) - r));
  }
  std::printf("circle: r = %.5f m (expected %.3f), centre (%.4f, %.4f), max radial dev %.5f m\n", r,
              r_expected, cx, cy, worst);
  EXPECT_NEAR(r, r_expected, 0.01 * r_expected);
  EXPECT_LT(worst, 0.003);
}

// Driving into a wall at 1 m/s: the chassis (front face 0.275 m ahead of the
// centre) stops at the wall's inner face x = 1.2 m and never passes it; the
// 1 kHz step moves 1 mm, the wall is 100 mm thick. Tolerance 5 mm for contact
// margins and the chassis tilting under the wheel thrust. With ideal rollers
// nothing resists motion along the wall except the wall's friction: once the
// wheels slip, the symmetric push is unstable and the robot slides sideways
// along the wall (real rollers add some resistance). So only the bounds are
// checked in y: it must not enter the side walls either.
TEST(SimMotion, DrivingIntoAWallStopsAtTheWall) {
  const SimConfig cfg = load("ideal");
  const auto k = kinematics(cfg);
  SimRobot robot(cfg, 1);
  robot.resetPose(Pose2{0.0, 0.0, 0.0});
  const double x_stop = robot.arena().half_x_m - 0.5 * cfg.chassis.length_m;
  double x_max = -1e9;
  ramp(robot, k, Twist2{}, Twist2{1.0, 0.0, 0.0}, 0.3);
  drive(robot, k, Twist2{1.0, 0.0, 0.0}, 3.0,
        [&](const SensorSample&) { x_max = std::max(x_max, robot.groundTruth().pose.x_m); });
  const GroundTruth g = robot.groundTruth();
  std::printf("wall: x_stop %.4f, x_max %.4f, final (%.4f, %.4f, %.3f deg), z %.4f\n", x_stop,
              x_max, g.pose.x_m, g.pose.y_m, radToDeg(g.pose.yaw_rad), g.chassis_z_m);
  EXPECT_LT(x_max, x_stop + 0.005);
  EXPECT_GT(g.pose.x_m, x_stop - 0.005);
  const double y_limit = robot.arena().half_y_m - 0.5 * cfg.chassis.width_m + 0.005;
  EXPECT_LT(std::abs(g.pose.y_m), y_limit);
  EXPECT_LT(std::abs(g.twist_world.vx_m_s), 0.01);
  EXPECT_LT(g.chassis_z_m, cfg.wheels.radius_m + 0.01);  // did not climb the wall
}

// Issue-3 target on `ideal`: motor-encoder odometry within 0.1 % of the
// distance travelled and 0.05 deg per 100 deg turned. Route with ramped set
// points (0.5 m/s^2): forward 0.9 m, strafe 0.6 m, spin 180 deg, arc.
TEST(SimMotion, MotorEncoderOdometryMatchesGroundTruthOnIdeal) {
  const SimConfig cfg = load("ideal");
  const auto k = kinematics(cfg);
  SimRobot robot(cfg, 1);
  robot.resetPose(Pose2{-0.6, -0.4, 0.0});
  const double cpr = robot.info().motor_counts_per_rev;
  std::array<Unwrapper, 4> unwrap{Unwrapper(32), Unwrapper(32), Unwrapper(32), Unwrapper(32)};
  std::array<long long, 4> last{};
  bool first = true;
  Pose2 odom = robot.groundTruth().pose;
  double dist = 0.0, turned = 0.0;
  Pose2 prev_truth = odom;
  auto on = [&](const SensorSample& s) {
    WheelVector<4> dphi;
    for (int i = 0; i < 4; ++i) {
      const long long c = unwrap[i].update(s.motor_counts[i]);
      dphi(i) = first ? 0.0 : static_cast<double>(c - last[i]) * kTwoPi / cpr;
      last[i] = c;
    }
    first = false;
    odom = integrateExact(odom, k.forwardDelta(dphi));
    const GroundTruth g = robot.groundTruth();
    dist += std::hypot(g.pose.x_m - prev_truth.x_m, g.pose.y_m - prev_truth.y_m);
    turned += std::abs(angleDifference(g.pose.yaw_rad, prev_truth.yaw_rad));
    prev_truth = g.pose;
  };
  SensorSample s0;
  robot.waitForSample(s0, 1.0);
  on(s0);
  const Twist2 zero{}, fwd{0.3, 0, 0}, left{0, 0.3, 0}, spin{0, 0, 1.2}, arc{0.2, 0, 0.5};
  ramp(robot, k, zero, fwd, 0.6, on);
  drive(robot, k, fwd, 2.4, on);
  ramp(robot, k, fwd, zero, 0.6, on);
  ramp(robot, k, zero, left, 0.6, on);
  drive(robot, k, left, 1.4, on);
  ramp(robot, k, left, zero, 0.6, on);
  ramp(robot, k, zero, spin, 0.6, on);
  drive(robot, k, spin, 2.0, on);
  ramp(robot, k, spin, zero, 0.6, on);
  ramp(robot, k, zero, arc, 0.6, on);
  drive(robot, k, arc, 2.0, on);
  ramp(robot, k, arc, zero, 0.6, on);
  drive(robot, k, zero, 0.3, on);
  const GroundTruth g = robot.groundTruth();
  const double pos_err = std::hypot(odom.x_m - g.pose.x_m, odom.y_m - g.pose.y_m);
  const double yaw_err = std::abs(angleDifference(odom.yaw_rad, g.pose.yaw_rad));
  std::printf(
      "odometry: travelled %.3f m, turned %.1f deg; error %.3f mm (%.4f %%), %.4f deg (%.4f "
      "deg/100deg)\n",
      dist, radToDeg(turned), pos_err * 1e3, 100.0 * pos_err / dist, radToDeg(yaw_err),
      radToDeg(yaw_err) / (radToDeg(turned) / 100.0));
  EXPECT_LT(pos_err, 0.001 * dist);
  EXPECT_LT(radToDeg(yaw_err), 0.05 * radToDeg(turned) / 100.0);
}

}  // namespace
}  // namespace test
}  // namespace sim
}  // namespace omni
