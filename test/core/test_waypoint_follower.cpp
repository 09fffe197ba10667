// Tests for omni_core/waypoint_follower.hpp: the paper's routes (Sec. IV.B)
// end to end on an ideal kinematic robot, the three motion modes, arrival
// headings, the settle timeout and parameter validation.
//
// Plant ("ideal"): each 10 ms step the commanded body twist goes through the
// paper base's IK (R = 0.05 m, d = 0.25 m), direction-keeping saturation at
// 20 rad/s and FK, and the pose is integrated exactly on SE(2). On this plant
// IK -> FK is the identity (up to rounding) and saturation never engages at
// 0.3 m/s, so what is left is the follower's own behaviour.
#include <gtest/gtest.h>

#include "core/test_util.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "omni_core/angles.hpp"
#include "omni_core/kinematics.hpp"
#include "omni_core/limits.hpp"
#include "omni_core/presets.hpp"
#include "omni_core/se2.hpp"
#include "omni_core/waypoint_follower.hpp"

namespace {

using omni::degToRad;
using omni::FollowerOutput;
using omni::MotionMode;
using omni::Pose2;
using omni::Twist2;
using omni::Waypoint;
using omni::WaypointFollower;
using omni::WaypointFollowerConfig;

constexpr double kDt = 0.01;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const omni::OmniKinematics<4>& paperBase() {
  static const omni::OmniKinematics<4> k(omni::presets::paperXBase(0.05, 0.25));
  return k;
}

/// Ideal robot: command -> IK -> saturate -> FK -> exact SE(2) step.
Pose2 idealStep(const Pose2& p, const Twist2& cmd) {
  omni::WheelVector<4> w = paperBase().inverse(cmd);
  omni::saturateWheelSpeeds<4>(w, 20.0);
  const Twist2 t = paperBase().forward(w);
  return omni::integrateExact(p, omni::BodyDelta{t.vx_m_s * kDt, t.vy_m_s * kDt, t.wz_rad_s * kDt});
}

/// One control step as recorded by run(): the estimate the follower saw and
/// what it answered.
struct Sample {
  double t_s;
  Pose2 estimate;
  FollowerOutput out;
};

struct RunLog {
  std::vector<Sample> samples;
  Pose2 final_pose;
  double done_time_s = -1.0;  ///< time of the first update that reported done
};

/// How the simulated robot responds to the command.
enum class Plant {
  kIdeal,       ///< idealStep()
  kFrozen,      ///< cannot move at all (ignores every command)
  kNoRotation,  ///< translates ideally but cannot turn (wz is dropped)
};

/// Runs the follower until done (plus `hold_s` of station keeping) or
/// `max_time_s`.
template <int Max>
RunLog run(WaypointFollower<Max>& f, Pose2 pose, double max_time_s, Plant plant = Plant::kIdeal,
           double hold_s = 1.0) {
  RunLog r;
  const int max_steps = static_cast<int>(max_time_s / kDt);
  int hold_steps = static_cast<int>(hold_s / kDt);
  for (int k = 0; k < max_steps; ++k) {
    const FollowerOutput out = f.update(pose, kDt);
    r.samples.push_back({(k + 1) * kDt, pose, out});
    if (plant == Plant::kIdeal) {
      pose = idealStep(pose, out.command);
    } else if (plant == Plant::kNoRotation) {
      pose = idealStep(pose, Twist2{out.command.vx_m_s, out.command.vy_m_s, 0.0});
    }
    if (out.done) {
      if (r.done_time_s < 0.0) r.done_time_s = (k + 1) * kDt;
      if (hold_steps-- <= 0) break;
    }
  }
  r.final_pose = pose;
  return r;
}

std::vector<Waypoint> fromCm(const std::vector<double>& x_cm, const std::vector<double>& y_cm) {
  std::vector<Waypoint> w;
  for (size_t i = 0; i < x_cm.size(); ++i) w.push_back(Waypoint{x_cm[i] / 100.0, y_cm[i] / 100.0});
  return w;
}

/// Distance from point p to segment a-b.
double distanceToSegment(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  double u = len2 > 0.0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(px - (ax + u * dx), py - (ay + u * dy));
}

std::string describe(const Pose2& start, const std::vector<Waypoint>& w) {
  std::ostringstream s;
  s << "start (" << start.x_m << ", " << start.y_m << ", " << start.yaw_rad << ") route";
  for (const Waypoint& p : w) {
    s << " (" << p.x_m << ", " << p.y_m;
    if (p.has_yaw) s << ", yaw " << p.yaw_rad;
    s << ")";
  }
  return s.str();
}

template <int Max>
void expectAllReached(const WaypointFollower<Max>& f) {
  EXPECT_TRUE(f.done());
  for (int i = 0; i < f.numWaypoints(); ++i) EXPECT_TRUE(f.reached(i)) << "waypoint " << i;
  EXPECT_TRUE(f.allReached());
}

/// Trajectory-mode tracking error: the largest distance of an estimate from
/// the reference polyline, measured against the segment (previous waypoint ->
/// waypoint being approached). This counts both sideways error and overshoot
/// past a segment's end.
double maxDistanceFromPolyline(const RunLog& r, const Pose2& start,
                               const std::vector<Waypoint>& w) {
  double worst = 0.0;
  for (const Sample& s : r.samples) {
    const int i = s.out.waypoint_index;
    if (i < 0) continue;
    const double ax = i == 0 ? start.x_m : w[i - 1].x_m;
    const double ay = i == 0 ? start.y_m : w[i - 1].y_m;
    worst = std::max(worst,
                     distanceToSegment(s.estimate.x_m, s.estimate.y_m, ax, ay, w[i].x_m, w[i].y_m));
  }
  return worst;
}

using omni_test::expectInvalid;

WaypointFollowerConfig config(MotionMode mode) {
  WaypointFollowerConfig c;
  c.mode = mode;
  return c;
}

// Upper bound on the run time: every primitive's profile plus its settle
// timeout (a follower that needs longer is stuck).
template <int Max>
double timeBudget(const WaypointFollower<Max>& f) {
  return f.plannedDurationS() + f.numPrimitives() * (f.config().settle_timeout_s + 2 * kDt) + 1.0;
}

// ---------------------------------------------------------------------------
// The paper's routes
// ---------------------------------------------------------------------------
//
// Tracking bound in kTrajectory mode. On a segment the x and y PIDs see
// errors that are both multiples of the segment direction, the feed-forward
// is along it and the per-axis limits do not engage (0.5 m/s^2 profile vs
// 2 m/s^2 limit), so the robot moves exactly along the line: no sideways
// error arises on a segment. What remains is along-track: the follower samples
// the reference at the end of each step, so while the profile accelerates
// (decelerates) the loop sees a mismatch of +-a dt^2 / 2 per step, balanced by
// kp e dt: |e| ~ a dt / (2 kp) = 0.5 * 0.01 / (2 * 2.5) = 1 mm. At the end of
// a segment the robot has overshot by up to that much, and as it is inside
// the 1 cm arrival radius the follower moves on at once, so the overshoot
// becomes the next segment's sideways offset (then corrected). Bound on the
// distance from the polyline for routes without heading changes:
//   a dt / (2 kp) = 1 mm.
// A heading change while translating adds a bend: each step's arc turns the
// displacement by wz dt / 2, a sideways velocity error v wz dt / 2, balanced
// by kp e: + v w_max dt / (2 kp) = 0.3 * 1 * 0.01 / 5 = 0.6 mm -> 1.6 mm.
double lagBoundM(const WaypointFollowerConfig& c) {
  return c.max_accel_m_s2 * kDt / (2.0 * c.controller.x.gains.kp);
}
double lagBoundWithTurnsM(const WaypointFollowerConfig& c) {
  return (c.max_accel_m_s2 + c.max_speed_m_s * c.max_yaw_rate_rad_s) * kDt /
         (2.0 * c.controller.x.gains.kp);
}

TEST(WaypointFollower, PaperSquareOnIdealRobot) {
  // X = {0, 120, 120, 0, 0}, Y = {0, 0, -120, -120, 0} cm; the first point is
  // the start, so the route is the remaining four.
  const std::vector<Waypoint> w = fromCm({120, 120, 0, 0}, {0, -120, -120, 0});
  WaypointFollower<8> f(config(MotionMode::kTrajectory));
  const Pose2 start{};
  f.start(start, w.data(), static_cast<int>(w.size()));
  ASSERT_EQ(f.numPrimitives(), 4);
  EXPECT_NEAR(f.plannedDurationS(), 4 * 4.6, 1e-9);  // each side: 1.2 m at 0.3 / 0.5 -> 4.6 s
  const RunLog r = run(f, start, timeBudget(f));
  expectAllReached(f);
  // No settling needed beyond a few steps per corner.
  EXPECT_LT(r.done_time_s, f.plannedDurationS() + 4 * 0.5);
  const double bound = lagBoundM(f.config());
  EXPECT_NEAR(bound, 1e-3, 1e-12);
  EXPECT_LT(maxDistanceFromPolyline(r, start, w), bound);
  // On the first side no sideways error arises at all (only rounding).
  for (const Sample& s : r.samples) {
    if (s.out.waypoint_index == 0) {
      ASSERT_LT(std::abs(s.estimate.y_m), 1e-12) << s.t_s;
    }
  }
  // Stops at (0, 0) with the start heading: the paper's robot ended at
  // (-11.27, -10.3) cm.
  EXPECT_LT(std::hypot(r.final_pose.x_m, r.final_pose.y_m), f.config().position_tolerance_m);
  EXPECT_NEAR(r.final_pose.yaw_rad, 0.0, f.config().heading_tolerance_rad);
  // The corners were actually visited (not cut).
  for (const Waypoint& p : w) {
    double closest = 1e9;
    for (const Sample& s : r.samples) {
      closest = std::min(closest, std::hypot(s.estimate.x_m - p.x_m, s.estimate.y_m - p.y_m));
    }
    EXPECT_LT(closest, f.config().position_tolerance_m) << p.x_m << ", " << p.y_m;
  }
}

TEST(WaypointFollower, PaperTriangleOnIdealRobot) {
  // X = {0, 120, 60, 0}, Y = {0, 0, 60, 0} cm.
  const std::vector<Waypoint> w = fromCm({120, 60, 0}, {0, 60, 0});
  WaypointFollower<8> f(config(MotionMode::kTrajectory));
  const Pose2 start{};
  f.start(start, w.data(), static_cast<int>(w.size()));
  const RunLog r = run(f, start, timeBudget(f));
  expectAllReached(f);
  EXPECT_LT(maxDistanceFromPolyline(r, start, w), lagBoundM(f.config()));
  EXPECT_LT(std::hypot(r.final_pose.x_m, r.final_pose.y_m), f.config().position_tolerance_m);
  EXPECT_NEAR(r.final_pose.yaw_rad, 0.0, f.config().heading_tolerance_rad);
  // The paper's 22.1 cm / 12.3 cm maximum errors came from chasing a far
  // target; the moving reference keeps the robot within a few mm of it.
  double max_lag = 0.0;
  for (const Sample& s : r.samples) {
    max_lag = std::max(max_lag, std::hypot(s.out.reference.x_m - s.estimate.x_m,
                                           s.out.reference.y_m - s.estimate.y_m));
  }
  EXPECT_LT(max_lag, 5e-3);
}

// Centred turn (IV.B.1) to (100, 100) cm from the origin facing +x: first turn
// in place to atan2(1, 1) = 45 deg, then drive along the diagonal facing it.
// The paper measured 4 deg and 1..4.2 cm of error.
TEST(WaypointFollower, CenteredTurnFacesTheTargetWhileDriving) {
  const Waypoint target{1.0, 1.0};
  WaypointFollower<4> f(config(MotionMode::kCenteredTurn));
  const Pose2 start{};
  f.start(start, &target, 1);
  ASSERT_EQ(f.numPrimitives(), 2);  // turn, drive
  // Turn: 45 deg at 1 rad/s, 2 rad/s^2 (triangle: 0.785 > 0.5, so trapezoid
  // 0.5 + 0.785 = 1.285 s); drive: sqrt(2) m -> 0.6 + 1.414 / 0.3 = 5.314 s.
  EXPECT_NEAR(f.plannedDurationS(), 0.5 + omni::kPi / 4.0 + 0.6 + std::sqrt(2.0) / 0.3, 1e-9);
  const RunLog r = run(f, start, timeBudget(f));
  expectAllReached(f);
  int turning = 0, driving = 0;
  double max_side = 0.0;
  for (const Sample& s : r.samples) {
    const bool ref_moved = std::hypot(s.out.reference.x_m, s.out.reference.y_m) > 0.0;
    if (!s.out.done && !ref_moved) {
      ++turning;  // turning in place: the robot must not translate
      ASSERT_LT(std::hypot(s.estimate.x_m, s.estimate.y_m), 1e-9) << "t = " << s.t_s;
    } else if (!s.out.done) {
      ++driving;  // driving: heading within the arrival tolerance of 45 deg, on the diagonal
      ASSERT_NEAR(s.estimate.yaw_rad, degToRad(45.0), f.config().heading_tolerance_rad)
          << "t = " << s.t_s;
      // The turn ends with the robot exactly at the origin (checked above).
      max_side = std::max(max_side, std::abs(s.estimate.x_m - s.estimate.y_m) / std::sqrt(2.0));
    }
  }
  // Sideways error on the diagonal: the turn primitive ends once the heading
  // is within the 1 deg tolerance, so the last of the turn (wz <= kp_yaw *
  // 1 deg = 0.052 rad/s) overlaps the drive and bends each step's arc by
  // wz dt / 2; balanced by kp as in the tracking bound:
  //   v wz dt / (2 kp) <= 0.3 * 0.052 * 0.01 / 5 = 3.1e-5 m.
  const WaypointFollowerConfig& c = f.config();
  EXPECT_LT(max_side, c.max_speed_m_s * c.controller.yaw.gains.kp * c.heading_tolerance_rad * kDt /
                          (2.0 * c.controller.x.gains.kp));
  EXPECT_GT(turning, 100);  // ~1.3 s
  EXPECT_GT(driving, 500);  // ~5.3 s
  EXPECT_LT(std::hypot(r.final_pose.x_m - 1.0, r.final_pose.y_m - 1.0),
            f.config().position_tolerance_m);
  EXPECT_NEAR(r.final_pose.yaw_rad, degToRad(45.0), f.config().heading_tolerance_rad);
}

// Drive forward (IV.B.2) to (125, 100) cm, holding the start heading (30 deg
// here, so "held" is not confused with "zero"): along world x to x = 1.25 with
// y = 0, then along world y.
TEST(WaypointFollower, DriveForwardMovesAlongXThenY) {
  const Waypoint target{1.25, 1.0};
  WaypointFollower<4> f(config(MotionMode::kDriveForward));
  const Pose2 start{0.0, 0.0, degToRad(30.0)};
  f.start(start, &target, 1);
  ASSERT_EQ(f.numPrimitives(), 2);
  const RunLog r = run(f, start, timeBudget(f));
  expectAllReached(f);
  const double tol = f.config().position_tolerance_m;
  bool corner_seen = false;
  double corner_x_error = 1e9;
  for (const Sample& s : r.samples) {
    ASSERT_NEAR(s.estimate.yaw_rad, degToRad(30.0), 1e-9) << "heading not held at t = " << s.t_s;
    if (s.out.reference.y_m == 0.0) {
      // First leg: the robot moves only along x.
      ASSERT_LT(std::abs(s.estimate.y_m), 1e-9) << "t = " << s.t_s;
      ASSERT_LE(s.estimate.x_m, 1.25 + 1e-3) << "t = " << s.t_s;
    } else {
      // Second leg: it started only once x was at the corner, and x stays there.
      if (!corner_seen) {
        corner_seen = true;
        corner_x_error = std::abs(s.estimate.x_m - 1.25);
        EXPECT_LT(s.estimate.y_m, 1e-9);  // y has not moved before the corner
      }
      ASSERT_LE(std::abs(s.estimate.x_m - 1.25), corner_x_error + 1e-9) << "t = " << s.t_s;
    }
  }
  ASSERT_TRUE(corner_seen);
  EXPECT_LT(corner_x_error, tol);
  EXPECT_LT(std::hypot(r.final_pose.x_m - 1.25, r.final_pose.y_m - 1.0), tol);
}

// ---------------------------------------------------------------------------
// Arrival headings
// ---------------------------------------------------------------------------

struct HeadingCase {
  MotionMode mode;
  const char* name;
  int primitives;
};

TEST(WaypointFollower, WaypointWithHeadingIsReachedWithIt) {
  const HeadingCase cases[] = {{MotionMode::kTrajectory, "trajectory", 1},
                               {MotionMode::kCenteredTurn, "centred turn", 3},
                               {MotionMode::kDriveForward, "drive forward", 3}};
  for (const HeadingCase& c : cases) {
    SCOPED_TRACE(c.name);
    // 170 deg from a start of -100 deg: the short way is -90 deg (through -180), not +270.
    const Waypoint target{1.0, 0.5, true, degToRad(170.0)};
    WaypointFollower<4> f(config(c.mode));
    const Pose2 start{0.0, 0.0, degToRad(-100.0)};
    f.start(start, &target, 1);
    EXPECT_EQ(f.numPrimitives(), c.primitives);
    const RunLog r = run(f, start, timeBudget(f));
    expectAllReached(f);
    EXPECT_LT(std::hypot(r.final_pose.x_m - 1.0, r.final_pose.y_m - 0.5),
              f.config().position_tolerance_m);
    EXPECT_LT(std::abs(omni::angleDifference(degToRad(170.0), r.final_pose.yaw_rad)),
              f.config().heading_tolerance_rad);
    // Heading moved the short way: it never passed through 0 deg... except
    // the centred turn, which first faces the target at atan2(0.5, 1) = 26.6 deg.
    if (c.mode != MotionMode::kCenteredTurn) {
      for (const Sample& s : r.samples) {
        ASSERT_FALSE(s.estimate.yaw_rad > degToRad(-99.0) && s.estimate.yaw_rad < degToRad(169.0))
            << "long way round at t = " << s.t_s << ", yaw " << s.estimate.yaw_rad;
      }
    }
  }
}

// In trajectory mode a heading change happens during the line, not after it:
// one primitive whose duration is the longer of the two profiles.
TEST(WaypointFollower, TrajectoryTurnsWhileTranslating) {
  const Waypoint target{0.3, 0.0, true, degToRad(90.0)};
  WaypointFollower<4> f(config(MotionMode::kTrajectory));
  const Pose2 start{};
  f.start(start, &target, 1);
  ASSERT_EQ(f.numPrimitives(), 1);
  // 0.3 m: 0.6 + 1 = 1.6 s; 90 deg: 0.5 + pi/2 = 2.07 s -> 2.07 s.
  EXPECT_NEAR(f.plannedDurationS(), 0.5 + omni::kPi / 2.0, 1e-9);
  const RunLog r = run(f, start, timeBudget(f));
  expectAllReached(f);
  // Turning while translating bends each step's arc by wz dt / 2 (< 5 mrad),
  // which the controller corrects (bound derived above: 1.6 mm).
  EXPECT_LT(maxDistanceFromPolyline(r, start, {target}), lagBoundWithTurnsM(f.config()));
}

// ---------------------------------------------------------------------------
// Timeouts and bookkeeping
// ---------------------------------------------------------------------------

// A robot that cannot move. Route (1, 0), (1, 1), (0, 0) from the origin in
// trajectory mode with a 1.5 s settle timeout:
//   1 m legs: 0.6 + 1 / 0.3 = 3.9333 s, + 1.5 s timeout each (never arrives);
//   sqrt(2) m back to the origin: 0.6 + 1.4142 / 0.3 = 5.314 s, and there the
//   stuck robot *is* at the target, so that waypoint counts as reached.
TEST(WaypointFollower, SettleTimeoutMovesOnWhenTheRobotCannotMove) {
  WaypointFollowerConfig cfg = config(MotionMode::kTrajectory);
  cfg.settle_timeout_s = 1.5;
  WaypointFollower<4> f(cfg);
  const std::vector<Waypoint> w{{1.0, 0.0}, {1.0, 1.0}, {0.0, 0.0}};
  const Pose2 start{};
  f.start(start, w.data(), 3);
  const double leg = 0.6 + 1.0 / 0.3;
  const double back = 0.6 + std::sqrt(2.0) / 0.3;
  EXPECT_NEAR(f.plannedDurationS(), 2 * leg + back, 1e-9);
  const RunLog r = run(f, start, 60.0, Plant::kFrozen, /*hold_s=*/0.0);
  ASSERT_TRUE(f.done());
  const double expected = 2 * (leg + 1.5) + back;
  // Each primitive ends on the first step at or after its deadline: at most
  // one step late each (plus accumulated rounding of t += dt).
  EXPECT_GE(r.done_time_s, expected - 1e-9);
  EXPECT_LE(r.done_time_s, expected + 3 * kDt + 1e-9);
  EXPECT_FALSE(f.reached(0));
  EXPECT_FALSE(f.reached(1));
  EXPECT_TRUE(f.reached(2));
  EXPECT_FALSE(f.allReached());
  // The commands asked for motion all along (the follower did try).
  double max_cmd = 0.0;
  for (const Sample& s : r.samples) max_cmd = std::max(max_cmd, std::abs(s.out.command.vx_m_s));
  EXPECT_GT(max_cmd, 0.2);
  // Waypoint indices advanced in order 0, 1, 2 and then -1 (done).
  int last = 0;
  for (const Sample& s : r.samples) {
    if (s.out.done) {
      EXPECT_EQ(s.out.waypoint_index, -1);
    } else {
      EXPECT_GE(s.out.waypoint_index, last);
      last = s.out.waypoint_index;
    }
  }
  EXPECT_EQ(last, 2);
}

// Arrival needs the heading as well as the position. A robot that translates
// but cannot turn gets to (0.5, 0) but never to heading 90 deg, so waypoint 0
// times out unreached; waypoint 1 has no heading of its own, so it keeps the
// planned 90 deg, which this robot cannot match either. With the headings
// left free, the same robot reaches the same points.
TEST(WaypointFollower, ArrivalRequiresTheHeadingToo) {
  WaypointFollowerConfig cfg = config(MotionMode::kTrajectory);
  cfg.settle_timeout_s = 0.5;
  WaypointFollower<4> f(cfg);
  const std::vector<Waypoint> w{{0.5, 0.0, true, degToRad(90.0)}, {0.5, 0.5}};
  f.start(Pose2{}, w.data(), 2);
  const RunLog r = run(f, Pose2{}, 60.0, Plant::kNoRotation);
  ASSERT_TRUE(f.done());
  EXPECT_FALSE(f.reached(0));
  EXPECT_FALSE(f.reached(1));
  // It did get there in position (within the arrival radius).
  EXPECT_LT(std::hypot(r.final_pose.x_m - 0.5, r.final_pose.y_m - 0.5), cfg.position_tolerance_m);
  EXPECT_NEAR(r.final_pose.yaw_rad, 0.0, 1e-12);  // IK -> FK rounding only
  // The same route with headings left free is reached by the same robot.
  const std::vector<Waypoint> free{{0.5, 0.0}, {0.5, 0.5}};
  f.start(Pose2{}, free.data(), 2);
  run(f, Pose2{}, 60.0, Plant::kNoRotation);
  expectAllReached(f);
}

TEST(WaypointFollower, ZeroSettleTimeoutMovesOnAtTheEndOfEachProfile) {
  WaypointFollowerConfig cfg = config(MotionMode::kTrajectory);
  cfg.settle_timeout_s = 0.0;
  WaypointFollower<4> f(cfg);
  const Waypoint w{1.0, 0.0};
  f.start(Pose2{}, &w, 1);
  const RunLog r = run(f, Pose2{}, 30.0, Plant::kFrozen, 0.0);
  EXPECT_NEAR(r.done_time_s, 0.6 + 1.0 / 0.3, kDt + 1e-9);
  EXPECT_FALSE(f.reached(0));
}

// After the route, the follower holds the last reference actively: a push
// away from it is corrected. With the default PI (kp = 2.5, ki = kp / Ti =
// 0.625) a kick e0 obeys e'' + kp e' + ki e = 0: roots -0.283 and -2.217 1/s,
// slow mode amplitude e0 (-kp - r2) / (r1 - r2) = -0.146 e0 (a small
// overshoot). For e0 = 5 cm: 7.3 mm * e^(-0.283 t), i.e. 1.8 mm at 5 s and
// 0.025 mm at 20 s (asserted: < 0.1 mm; the overshoot side is checked too).
TEST(WaypointFollower, HoldsTheFinalPoseAfterDone) {
  WaypointFollower<4> f(config(MotionMode::kTrajectory));
  const Waypoint w{0.5, 0.0};
  f.start(Pose2{}, &w, 1);
  RunLog r = run(f, Pose2{}, 30.0);
  ASSERT_TRUE(f.done());
  Pose2 pose = r.final_pose;
  pose.y_m += 0.05;          // shoved 5 cm sideways
  const double y_ref = 0.0;  // the held reference
  for (int k = 1; k <= 2000; ++k) {
    const FollowerOutput out = f.update(pose, kDt);
    ASSERT_TRUE(out.done);
    ASSERT_EQ(out.waypoint_index, -1);
    ASSERT_NEAR(out.reference.x_m, 0.5, 1e-12);
    pose = idealStep(pose, out.command);
    if (k == 500) {  // t = 5 s: on the far side, by about 1.8 mm
      EXPECT_LT(pose.y_m - y_ref, -1.0e-3);
      EXPECT_GT(pose.y_m - y_ref, -2.5e-3);
    }
  }
  EXPECT_LT(std::hypot(pose.x_m - 0.5, pose.y_m - y_ref), 1e-4);
}

// A route can be restarted: start() re-plans from the given pose and clears
// the previous route's results.
TEST(WaypointFollower, RestartReplansAndClearsResults) {
  WaypointFollowerConfig cfg = config(MotionMode::kTrajectory);
  cfg.settle_timeout_s = 0.5;
  WaypointFollower<4> f(cfg);
  const Waypoint w{0.5, 0.0};
  f.start(Pose2{}, &w, 1);
  run(f, Pose2{}, 30.0);
  ASSERT_TRUE(f.allReached());
  f.start(Pose2{}, &w, 1);
  EXPECT_FALSE(f.done());
  EXPECT_FALSE(f.reached(0));
  run(f, Pose2{}, 30.0, Plant::kFrozen);
  EXPECT_TRUE(f.done());
  EXPECT_FALSE(f.reached(0));
}

TEST(WaypointFollower, WaypointAtTheStartIsReachedAtOnce) {
  WaypointFollower<4> f(config(MotionMode::kTrajectory));
  const Pose2 start{0.2, -0.1, 0.4};
  const Waypoint w{0.2, -0.1};
  f.start(start, &w, 1);
  EXPECT_EQ(f.plannedDurationS(), 0.0);
  const FollowerOutput out = f.update(start, kDt);
  EXPECT_TRUE(out.done);
  EXPECT_TRUE(f.allReached());
}

// ---------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------

TEST(WaypointFollower, EmptyRouteThrows) {
  WaypointFollower<4> f(WaypointFollowerConfig{});
  expectInvalid([&] { f.start(Pose2{}, nullptr, 0); }, "'waypoints'");
  const Waypoint w{1.0, 0.0};
  expectInvalid([&] { f.start(Pose2{}, &w, -1); }, "'waypoints'");
}

TEST(WaypointFollower, TooManyWaypointsThrows) {
  WaypointFollower<4> f(WaypointFollowerConfig{});
  const std::vector<Waypoint> w(5, Waypoint{1.0, 0.0});
  try {
    f.start(Pose2{}, w.data(), 5);
    ADD_FAILURE() << "no exception for 5 waypoints in a WaypointFollower<4>";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'waypoints'"), std::string::npos) << msg;
    EXPECT_NE(msg.find('5'), std::string::npos) << msg;
    EXPECT_NE(msg.find('4'), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(f.start(Pose2{}, w.data(), 4));
}

TEST(WaypointFollower, NonFiniteWaypointThrowsNamingIt) {
  WaypointFollower<8> f(WaypointFollowerConfig{});
  std::vector<Waypoint> w{{1.0, 0.0}, {1.0, 1.0}, {kNaN, 0.0}};
  expectInvalid([&] { f.start(Pose2{}, w.data(), 3); }, "'waypoints[2].x'");
  w[2] = Waypoint{0.0, std::numeric_limits<double>::infinity()};
  expectInvalid([&] { f.start(Pose2{}, w.data(), 3); }, "'waypoints[2].y'");
  w[2] = Waypoint{0.0, 0.0};
  w[1] = Waypoint{1.0, 1.0, true, kNaN};
  expectInvalid([&] { f.start(Pose2{}, w.data(), 3); }, "'waypoints[1].heading'");
  w[1] = Waypoint{1.0, 1.0};
  expectInvalid([&] { f.start(Pose2{0.0, kNaN, 0.0}, w.data(), 3); }, "'start_pose.y'");
  expectInvalid([&] { f.start(Pose2{0.0, 0.0, kNaN}, w.data(), 3); }, "'start_pose.yaw'");
  // The heading is ignored (and may be anything) unless has_yaw is set.
  w[1] = Waypoint{1.0, 1.0, false, kNaN};
  EXPECT_NO_THROW(f.start(Pose2{}, w.data(), 3));
}

// A start() that throws must not leave a half-planned route behind: the
// follower stays as it was (here: idle, with nothing to drive to).
TEST(WaypointFollower, FailedStartLeavesTheFollowerUnchanged) {
  WaypointFollower<8> f(WaypointFollowerConfig{});
  const std::vector<Waypoint> bad{{1.0, 0.0}, {1.0, 1.0}, {kNaN, 0.0}};
  EXPECT_THROW(f.start(Pose2{}, bad.data(), 3), std::invalid_argument);
  EXPECT_TRUE(f.done());
  EXPECT_EQ(f.numPrimitives(), 0);
  const FollowerOutput out = f.update(Pose2{}, kDt);
  EXPECT_TRUE(out.done);
  EXPECT_EQ(out.command.vx_m_s, 0.0);
  EXPECT_EQ(out.command.vy_m_s, 0.0);

  // And a route in progress survives a rejected replacement.
  const Waypoint good{0.5, 0.0};
  f.start(Pose2{}, &good, 1);
  Pose2 pose{};
  for (int k = 0; k < 100; ++k) pose = idealStep(pose, f.update(pose, kDt).command);
  const double planned = f.plannedDurationS();
  EXPECT_THROW(f.start(pose, bad.data(), 3), std::invalid_argument);
  EXPECT_EQ(f.numWaypoints(), 1);
  EXPECT_EQ(f.plannedDurationS(), planned);
  const RunLog r = run(f, pose, 30.0);
  expectAllReached(f);
  EXPECT_LT(std::hypot(r.final_pose.x_m - 0.5, r.final_pose.y_m), f.config().position_tolerance_m);
}

TEST(WaypointFollower, InvalidConfigThrowsNamingTheParameter) {
  auto make = [](auto mutate) {
    WaypointFollowerConfig c;
    mutate(c);
    return WaypointFollower<4>(c);
  };
  expectInvalid([&] { make([](WaypointFollowerConfig& c) { c.max_speed_m_s = 0.0; }); },
                "max_speed_m_s");
  expectInvalid([&] { make([](WaypointFollowerConfig& c) { c.max_accel_m_s2 = -1.0; }); },
                "max_accel_m_s2");
  expectInvalid([&] { make([](WaypointFollowerConfig& c) { c.max_yaw_rate_rad_s = kNaN; }); },
                "max_yaw_rate_rad_s");
  expectInvalid([&] { make([](WaypointFollowerConfig& c) { c.max_yaw_accel_rad_s2 = 0.0; }); },
                "max_yaw_accel_rad_s2");
  expectInvalid([&] { make([](WaypointFollowerConfig& c) { c.position_tolerance_m = 0.0; }); },
                "position_tolerance_m");
  expectInvalid([&] { make([](WaypointFollowerConfig& c) { c.heading_tolerance_rad = -0.1; }); },
                "heading_tolerance_rad");
  expectInvalid([&] { make([](WaypointFollowerConfig& c) { c.settle_timeout_s = -1.0; }); },
                "settle_timeout_s");
  expectInvalid(
      [&] { make([](WaypointFollowerConfig& c) { c.controller.limits.max_vx_m_s = 0.0; }); },
      "max_vx_m_s");
}

// ---------------------------------------------------------------------------
// Randomized routes
// ---------------------------------------------------------------------------

// Seeded: 1-6 waypoints uniformly in a 2 m x 2 m box, each with a random
// heading half the time, from a random start pose, in every mode, on the
// ideal robot. All waypoints must be reached and the final pose be within
// tolerance; trajectory-mode routes must also stay within the tracking bound.
TEST(WaypointFollower, RandomRoutesAreAllReached) {
  const unsigned seed = 4242u;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), yaw(-omni::kPi, omni::kPi);
  std::uniform_int_distribution<int> count(1, 6), coin(0, 1);
  const MotionMode modes[] = {MotionMode::kTrajectory, MotionMode::kCenteredTurn,
                              MotionMode::kDriveForward};
  for (int route = 0; route < 50; ++route) {
    const Pose2 start{coord(rng), coord(rng), yaw(rng)};
    std::vector<Waypoint> w(count(rng));
    for (Waypoint& p : w) {
      p.x_m = coord(rng);
      p.y_m = coord(rng);
      p.has_yaw = coin(rng) == 1;
      p.yaw_rad = p.has_yaw ? yaw(rng) : 0.0;
    }
    for (MotionMode mode : modes) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", route " << route << ", mode "
                                        << static_cast<int>(mode) << ": " << describe(start, w));
      WaypointFollower<8> f(config(mode));
      f.start(start, w.data(), static_cast<int>(w.size()));
      const RunLog r = run(f, start, timeBudget(f));
      ASSERT_TRUE(f.done());
      for (int i = 0; i < f.numWaypoints(); ++i) EXPECT_TRUE(f.reached(i)) << "waypoint " << i;
      const Waypoint& last = w.back();
      EXPECT_LT(std::hypot(r.final_pose.x_m - last.x_m, r.final_pose.y_m - last.y_m),
                f.config().position_tolerance_m);
      if (last.has_yaw) {
        EXPECT_LT(std::abs(omni::angleDifference(last.yaw_rad, r.final_pose.yaw_rad)),
                  f.config().heading_tolerance_rad);
      }
      if (mode == MotionMode::kTrajectory) {
        EXPECT_LT(maxDistanceFromPolyline(r, start, w), lagBoundWithTurnsM(f.config()));
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Profiles planned within lowered body-frame limits
// ---------------------------------------------------------------------------

// A 1 m line at 45 deg, heading 0, max_vx 0.08 m/s: the body-x share of the
// speed is cos 45 deg = 0.70711, so the cruise speed is capped at
// 0.8 * 0.08 / 0.70711 = 0.090510 m/s (kProfileLimitMargin = 0.8), below the
// route's 0.3. Planned: 1 / 0.090510 + 0.090510 / 0.5 = 11.2296 s (the
// acceleration, 0.5, is within 0.8 * 2 / 0.70711 = 2.26).
TEST(WaypointFollowerLimits, HandDerivedDiagonalCruisesWithinMaxVx) {
  WaypointFollowerConfig c = config(MotionMode::kTrajectory);
  c.controller.limits.max_vx_m_s = 0.08;
  WaypointFollower<4> f(c);
  const double s = std::sqrt(0.5);
  const Waypoint target{s, s};
  f.start(Pose2{}, &target, 1);
  const double v = 0.8 * 0.08 / s;
  ASSERT_NEAR(v, 0.090510, 1e-6);
  EXPECT_NEAR(f.plannedDurationS(), 1.0 / v + v / 0.5, 1e-9);
  EXPECT_NEAR(f.plannedDurationS(), 11.2296, 1e-4);
  EXPECT_EQ(omni::kProfileLimitMargin, 0.8);
}

// The worst body-frame direction over a turn: a line at 45 deg while the
// heading turns 0 -> 90 deg sweeps phi over [-45, 45] deg, which holds 0:
// body x carries all of the speed at some point (|cos| = 1), body y at most
// |sin 45 deg|.
TEST(WaypointFollowerLimits, WorstBodyAxisShareOverATurn) {
  const double q = omni::kPi / 4.0;
  const omni::BodyAxisShare turn = omni::worstBodyAxisShare(q, 0.0, 2.0 * q);
  EXPECT_EQ(turn.x, 1.0);
  EXPECT_NEAR(turn.y, std::sqrt(0.5), 1e-15);
  const omni::BodyAxisShare fixed = omni::worstBodyAxisShare(q, 0.0, 0.0);
  EXPECT_NEAR(fixed.x, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(fixed.y, std::sqrt(0.5), 1e-15);
  const omni::BodyAxisShare strafe = omni::worstBodyAxisShare(omni::kPi / 2.0, 0.0, 0.0);
  EXPECT_NEAR(strafe.x, 0.0, 1e-15);
  EXPECT_EQ(strafe.y, 1.0);
  // Turning the other way, phi from 0.1 to 3.3 rad: through pi / 2 and pi,
  // so both axes see all of it.
  const omni::BodyAxisShare half = omni::worstBodyAxisShare(0.1, 0.0, -3.2);
  EXPECT_EQ(half.x, 1.0);
  EXPECT_EQ(half.y, 1.0);
}

// Seeded random routes in every mode, with random lowered limits: the
// reference the follower moves (finite differences of FollowerOutput::reference,
// rotated into the body frame at the step's mid heading) never asks for more
// than kProfileLimitMargin of any velocity or acceleration limit, and the
// ideal robot still reaches every waypoint on the line.
TEST(WaypointFollowerLimits, ProfilesWithLoweredLimitsNeverAskForMoreThanThem) {
  const unsigned seed = 99u;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-0.6, 0.6), yaw(-omni::kPi, omni::kPi);
  std::uniform_real_distribution<double> speed(0.03, 0.4), accel(0.1, 1.0), rate(0.2, 2.0);
  std::uniform_int_distribution<int> count(1, 3), coin(0, 1);
  const MotionMode modes[] = {MotionMode::kTrajectory, MotionMode::kCenteredTurn,
                              MotionMode::kDriveForward};
  const double m = omni::kProfileLimitMargin;
  for (int route = 0; route < 12; ++route) {
    const Pose2 start{coord(rng), coord(rng), yaw(rng)};
    std::vector<Waypoint> w(count(rng));
    for (Waypoint& p : w) {
      p.x_m = coord(rng);
      p.y_m = coord(rng);
      p.has_yaw = coin(rng) == 1;
      p.yaw_rad = p.has_yaw ? yaw(rng) : 0.0;
    }
    omni::TwistLimits l;
    l.max_vx_m_s = speed(rng);
    l.max_vy_m_s = speed(rng);
    l.max_wz_rad_s = rate(rng);
    l.max_ax_m_s2 = accel(rng);
    l.max_ay_m_s2 = accel(rng);
    l.max_alpha_rad_s2 = rate(rng);
    for (MotionMode mode : modes) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", route " << route << ", mode "
                                        << static_cast<int>(mode) << ": " << describe(start, w));
      WaypointFollowerConfig c = config(mode);
      c.controller.limits = l;
      WaypointFollower<8> f(c);
      f.start(start, w.data(), static_cast<int>(w.size()));
      const RunLog r = run(f, start, timeBudget(f));
      ASSERT_TRUE(f.done());
      for (int i = 0; i < f.numWaypoints(); ++i) EXPECT_TRUE(f.reached(i)) << "waypoint " << i;
      if (mode == MotionMode::kTrajectory) {
        EXPECT_LT(maxDistanceFromPolyline(r, start, w), lagBoundWithTurnsM(f.config()));
      }
      Pose2 prev = start;
      Twist2 v_prev{};     // body twist of the reference over the previous step
      double worst = 0.0;  // largest share of a limit asked for
      for (const Sample& s : r.samples) {
        const Pose2& ref = s.out.reference;
        const double dyaw = omni::angleDifference(ref.yaw_rad, prev.yaw_rad);
        const double mid = prev.yaw_rad + 0.5 * dyaw;  // the step's mid heading
        const double wx = (ref.x_m - prev.x_m) / kDt, wy = (ref.y_m - prev.y_m) / kDt;
        const Twist2 v{std::cos(mid) * wx + std::sin(mid) * wy,
                       -std::sin(mid) * wx + std::cos(mid) * wy, dyaw / kDt};
        // The change of the body twist is what the limiter limits: the
        // profile's acceleration and, while turning, the rotation of the
        // body-frame velocity.
        worst = std::max({worst, std::abs(v.vx_m_s) / (m * l.max_vx_m_s),
                          std::abs(v.vy_m_s) / (m * l.max_vy_m_s),
                          std::abs(v.wz_rad_s) / (m * l.max_wz_rad_s),
                          std::abs(v.vx_m_s - v_prev.vx_m_s) / kDt / (m * l.max_ax_m_s2),
                          std::abs(v.vy_m_s - v_prev.vy_m_s) / kDt / (m * l.max_ay_m_s2),
                          std::abs(v.wz_rad_s - v_prev.wz_rad_s) / kDt / (m * l.max_alpha_rad_s2)});
        v_prev = v;
        prev = ref;
      }
      // Finite differences over 10 ms steps sample each rate between two
      // instants: within the planned peak but for rounding and the step's
      // discretization of the rotating frame (of order wz dt / 2 < 1 %).
      EXPECT_LE(worst, 1.01);
      EXPECT_GT(worst, 0.5);  // the limits did shape the profile
    }
  }
}

}  // namespace
