/// @file test_systematic.cpp
/// @brief The datasheet sensitivity terms of the simulated IMU and the
///        follower mount errors (docs/simulator.md, "Sensors"): a gyro scale
///        error seen in a known spin, the draws' bounds and seeding, `ideal`
///        = identity, the older start-up draws unchanged by the new ones, and
///        a moved follower counting its moved lever arm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "omni_core/angles.hpp"
#include "sim_test_util.hpp"

namespace omni {
namespace sim {
namespace test {
namespace {

/// `ideal` with no new term but the ones a test switches on.
SimConfig idealPlus() { return load("ideal"); }

/// `realistic` with the terms this change added switched off: what the
/// profile was before it.
SimConfig realisticWithoutNewTerms() {
  SimConfig c = load("realistic");
  c.noise.gyro_scale_error_max_rel = 0.0;
  c.noise.gyro_cross_axis_max_rel = 0.0;
  c.noise.gyro_nonlinearity_max_rel_fs = 0.0;
  c.noise.accel_scale_error_max_rel = 0.0;
  c.noise.accel_cross_axis_max_rel = 0.0;
  c.noise.follower_position_error_max_m = 0.0;
  c.noise.follower_direction_error_max_rad = 0.0;
  return c;
}

/// Spins in place at `wz` [rad/s]: 1 s ramp, `seconds` steady, 1 s ramp down,
/// 1 s at rest. Returns the yaw turned [rad] (unwrapped from the truth).
template <typename OnSample>
double spin(SimRobot& robot, double wz, double seconds, OnSample&& on_steady) {
  const auto k = kinematics(robot.config());
  double yaw = 0.0, last = robot.groundTruth().pose.yaw_rad;
  auto track = [&](const SensorSample&) {
    const double now = robot.groundTruth().pose.yaw_rad;
    yaw += wrapToPi(now - last);
    last = now;
  };
  ramp(robot, k, Twist2{}, Twist2{0, 0, wz}, 1.0, track);
  drive(robot, k, Twist2{0, 0, wz}, seconds, [&](const SensorSample& s) {
    track(s);
    on_steady(s);
  });
  ramp(robot, k, Twist2{0, 0, wz}, Twist2{}, 1.0, track);
  drive(robot, k, Twist2{}, 1.0, track);
  return yaw;
}

// A gyro whose only error is its scale (ideal otherwise), turning at a steady
// 1 rad/s: the z reading is (1 + e) times the true rate, e = M[2][2] - 1.
// Over 3 s the mean ratio is exact to the protocol's 1/131 deg/s LSB.
TEST(SimSystematic, GyroScaleErrorScalesTheMeasuredRate) {
  SimConfig cfg = idealPlus();
  cfg.noise.gyro_scale_error_max_rel = 0.03;
  SimRobot robot(cfg, 11);
  const double e = robot.sensorTruth().gyro_matrix[8] - 1.0;
  ASSERT_GT(std::abs(e), 0.005) << "seed gives too small a scale error to test";
  double sum_gz = 0.0, sum_wz = 0.0;
  spin(robot, 1.0, 3.0, [&](const SensorSample& s) {
    sum_gz += s.imu.gyro_rad_s[2];
    sum_wz += robot.groundTruth().twist_body.wz_rad_s;
  });
  ASSERT_GT(sum_wz, 250.0);
  std::printf("gyro z scale error e = %+.5f, measured ratio - 1 = %+.5f\n", e,
              sum_gz / sum_wz - 1.0);
  EXPECT_NEAR(sum_gz / sum_wz, 1.0 + e, 5e-4);
}

// Over 200 seeds of `realistic` every drawn term is inside its bound, and the
// draws fill the range (the largest |term| beyond 90 % of its bound: a draw
// scaled wrongly, or not drawn, fails).
TEST(SimSystematic, DrawnTermsStayWithinTheirBoundsAndFillThem) {
  const SimConfig cfg = load("realistic");
  const auto& n = cfg.noise;
  double g_scale = 0, g_cross = 0, g_nl = 0, a_scale = 0, a_cross = 0, pos = 0, dir = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const Plant plant(cfg, seed);
    const SensorTruth& t = plant.sensorTruth();
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t c = 0; c < 3; ++c) {
        const std::size_t i = 3 * r + c;
        if (r == c) {
          g_scale = std::max(g_scale, std::abs(t.gyro_matrix[i] - 1.0));
          a_scale = std::max(a_scale, std::abs(t.accel_matrix[i] - 1.0));
        } else {
          g_cross = std::max(g_cross, std::abs(t.gyro_matrix[i]));
          a_cross = std::max(a_cross, std::abs(t.accel_matrix[i]));
        }
      }
      g_nl = std::max(g_nl, std::abs(t.gyro_nonlinearity_rel_fs[r]));
    }
    for (int k = 0; k < kNumFollowers; ++k) {
      const auto& nominal = cfg.followers.followers[k];
      const FollowerTruth& f = t.followers[static_cast<std::size_t>(k)];
      pos = std::max({pos, std::abs(f.position_m[0] - nominal.position_m[0]),
                      std::abs(f.position_m[1] - nominal.position_m[1])});
      EXPECT_NEAR(std::hypot(f.rolling_direction[0], f.rolling_direction[1]), 1.0, 1e-12);
      const double cross = nominal.rolling_direction[0] * f.rolling_direction[1] -
                           nominal.rolling_direction[1] * f.rolling_direction[0];
      const double dot = nominal.rolling_direction[0] * f.rolling_direction[0] +
                         nominal.rolling_direction[1] * f.rolling_direction[1];
      dir = std::max(dir, std::abs(std::atan2(cross, dot)));
      EXPECT_DOUBLE_EQ(f.slip_mean_rel, n.follower_slip_mean_rel);
      EXPECT_NEAR(f.effectiveDiameterM(), f.diameter_m / (1.0 - n.follower_slip_mean_rel), 1e-15);
    }
    EXPECT_NEAR(t.gyro_full_scale_rad_s, degToRad(250.0), 1e-12);
  }
  const auto within = [](double worst, double bound, const char* what) {
    EXPECT_LE(worst, bound * (1.0 + 1e-9)) << what;
    EXPECT_GT(worst, 0.9 * bound) << what;
  };
  within(g_scale, n.gyro_scale_error_max_rel, "gyro scale");
  within(g_cross, n.gyro_cross_axis_max_rel, "gyro cross-axis");
  within(g_nl, n.gyro_nonlinearity_max_rel_fs, "gyro nonlinearity");
  within(a_scale, n.accel_scale_error_max_rel, "accel scale");
  within(a_cross, n.accel_cross_axis_max_rel, "accel cross-axis");
  within(pos, n.follower_position_error_max_m, "follower position");
  within(dir, n.follower_direction_error_max_rad, "follower direction");
}

TEST(SimSystematic, SameSeedSameTermsOtherSeedOtherTerms) {
  const SimConfig cfg = load("realistic");
  const Plant a(cfg, 5), b(cfg, 5), c(cfg, 6);
  const SensorTruth &ta = a.sensorTruth(), &tb = b.sensorTruth(), &tc = c.sensorTruth();
  EXPECT_EQ(ta.gyro_matrix, tb.gyro_matrix);
  EXPECT_EQ(ta.accel_matrix, tb.accel_matrix);
  EXPECT_EQ(ta.gyro_nonlinearity_rel_fs, tb.gyro_nonlinearity_rel_fs);
  EXPECT_EQ(ta.followers[1].position_m, tb.followers[1].position_m);
  EXPECT_EQ(ta.followers[2].rolling_direction, tb.followers[2].rolling_direction);
  EXPECT_NE(ta.gyro_matrix, tc.gyro_matrix);
  EXPECT_NE(ta.accel_matrix, tc.accel_matrix);
  EXPECT_NE(ta.gyro_nonlinearity_rel_fs, tc.gyro_nonlinearity_rel_fs);
  EXPECT_NE(ta.followers[1].position_m, tc.followers[1].position_m);
  EXPECT_NE(ta.followers[2].rolling_direction, tc.followers[2].rolling_direction);
}

TEST(SimSystematic, IdealIsTheDrawing) {
  const SimConfig cfg = load("ideal");
  const Plant plant(cfg, 9);
  const SensorTruth& t = plant.sensorTruth();
  const std::array<double, 9> identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(t.gyro_matrix, identity);
  EXPECT_EQ(t.accel_matrix, identity);
  EXPECT_EQ(t.gyro_nonlinearity_rel_fs, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(t.gyro_bias_initial_rad_s, (std::array<double, 3>{0, 0, 0}));
  for (int k = 0; k < kNumFollowers; ++k) {
    const FollowerTruth& f = t.followers[static_cast<std::size_t>(k)];
    EXPECT_EQ(f.position_m, cfg.followers.followers[k].position_m);
    EXPECT_EQ(f.rolling_direction, cfg.followers.followers[k].rolling_direction);
    EXPECT_EQ(f.diameter_m, cfg.followers.followers[k].wheel_diameter_m);
  }
}

// The start-up draws that existed before the datasheet terms (gyro and accel
// biases, follower diameters) are made first, so a seed gives what it gave
// before. The figures were recorded with the tree before this change
// (commit d08f508): `realistic`, Plant stepped 2000 times at voltages
// (3, -2, 4, 1) V; follower counts after the run, and the first IMU reading.
// With the new terms switched off the run is the same to the count; with
// them on, the biases and diameters drawn are still the same.
TEST(SimSystematic, OlderDrawsUnchangedByTheNewTerms) {
  struct Recorded {
    std::uint64_t seed;
    std::array<std::int64_t, 3> counts;
    std::array<double, 3> gyro, accel;
  };
  const Recorded recorded[] = {
      {7,
       {-110, 2451, 849},
       {-1.9339496669e-02, -8.4771712710e-02, 9.1959163264e-02},
       {-1.5573177977e+00, 2.5986732097e-01, 1.0470690389e+01}},
      {12345,
       {-109, 2448, 846},
       {5.5529667834e-02, 2.9989968709e-02, 1.0181720901e-01},
       {-6.1741651602e-01, 7.7070115458e-01, 9.7093144587e+00}},
  };
  const SimConfig old_profile = realisticWithoutNewTerms();
  const SimConfig new_profile = load("realistic");
  for (const Recorded& r : recorded) {
    Plant plant(old_profile, r.seed);
    ImuReading first{}, reading{};
    bool got = false;
    for (int i = 0; i < 2000; ++i) {
      plant.step({3.0, -2.0, 4.0, 1.0});
      if (plant.takeImu(reading) && !got) {
        first = reading;
        got = true;
      }
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(plant.followerCount(k), r.counts[static_cast<std::size_t>(k)]) << "seed " << r.seed;
      // The old sum was rounded to Bullet's float once: 1e-7 rad/s, 1e-6 m/s^2.
      EXPECT_NEAR(first.gyro_rad_s[k], r.gyro[static_cast<std::size_t>(k)], 1e-7);
      EXPECT_NEAR(first.accel_m_s2[k], r.accel[static_cast<std::size_t>(k)], 1e-5);
    }
    const Plant with_new(new_profile, r.seed);
    const SensorTruth &t_old = plant.sensorTruth(), &t_new = with_new.sensorTruth();
    EXPECT_EQ(t_new.gyro_bias_initial_rad_s, t_old.gyro_bias_initial_rad_s);
    EXPECT_EQ(t_new.accel_bias_m_s2, t_old.accel_bias_m_s2);
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_EQ(t_new.followers[k].diameter_m, t_old.followers[k].diameter_m);
    EXPECT_NE(t_new.gyro_matrix, t_old.gyro_matrix);
  }
}

// Follower 2 (nominally at (0.2, 0) rolling +y) mounted 3 mm further out
// along x: for a rotation in place by theta its contact moves theta * 0.203 m
// along +y, so it counts theta * 0.203 / (pi * 0.058) * 2000, 1.5 % more than
// the drawing's lever arm gives (207 counts per turn). The plant is built
// from the moved robot.yaml (what --plant does); ideal sensors otherwise.
// The chassis centre wanders by millimetres during the spin, which the
// tolerance (a quarter of the difference) covers.
TEST(SimSystematic, MovedFollowerCountsItsMovedLeverArm) {
  SimConfig cfg = idealPlus();
  cfg.followers.followers[1].position_m = {0.203, 0.0};
  SimRobot robot(cfg, 2);
  Unwrapper counter(16);
  SensorSample s;
  robot.waitForSample(s, 1.0);
  const long long start = counter.update(s.follower_counts[1]);
  long long end = start;
  const double yaw = spin(robot, 1.5, 7.0, [](const SensorSample&) {});
  robot.waitForSample(s, 1.0);
  end = counter.update(s.follower_counts[1]);
  const double per_m = 2000.0 / (kPi * 0.058);
  const double moved = yaw * 0.203 * per_m, drawn = yaw * 0.200 * per_m;
  const double counted = static_cast<double>(end - start);
  std::printf("turned %.3f rad: counted %.0f, moved lever arm %.0f, drawing's %.0f\n", yaw, counted,
              moved, drawn);
  ASSERT_GT(yaw, 1.8 * kTwoPi);
  EXPECT_NEAR(counted, moved, 0.25 * (moved - drawn));
}

// The drawn mount errors act on the counts: with +-3 mm and +-1 deg drawn,
// each follower's counts over a spin follow its true lever arm
// (z x p) . u = p_x u_y - p_y u_x from sensorTruth(), not the drawing's.
TEST(SimSystematic, DrawnMountErrorsActOnTheCounts) {
  SimConfig cfg = idealPlus();
  cfg.noise.follower_position_error_max_m = 0.003;
  cfg.noise.follower_direction_error_max_rad = degToRad(1.0);
  SimRobot robot(cfg, 4);
  std::array<Unwrapper, 3> counter{Unwrapper(16), Unwrapper(16), Unwrapper(16)};
  SensorSample s;
  robot.waitForSample(s, 1.0);
  std::array<long long, 3> start{};
  for (int k = 0; k < 3; ++k) start[k] = counter[k].update(s.follower_counts[k]);
  const double yaw = spin(robot, 1.5, 7.0, [](const SensorSample&) {});
  robot.waitForSample(s, 1.0);
  const double per_m = 2000.0 / (kPi * 0.058);
  double largest_offset_m = 0.0;  // the test means something only if a lever arm moved
  for (int k = 0; k < 3; ++k) {
    const FollowerTruth& f = robot.sensorTruth().followers[static_cast<std::size_t>(k)];
    const auto& d = cfg.followers.followers[k];
    const double lever =
        f.position_m[0] * f.rolling_direction[1] - f.position_m[1] * f.rolling_direction[0];
    const double lever_drawn =
        d.position_m[0] * d.rolling_direction[1] - d.position_m[1] * d.rolling_direction[0];
    const double counted = static_cast<double>(counter[k].update(s.follower_counts[k]) - start[k]);
    std::printf("follower %d: lever %.5f m (drawing %.5f): counted %.0f, expected %.0f\n", k + 1,
                lever, lever_drawn, counted, yaw * lever * per_m);
    EXPECT_NEAR(counted, yaw * lever * per_m, 0.0008 * yaw * per_m) << "follower " << k + 1;
    largest_offset_m = std::max(largest_offset_m, std::abs(lever - lever_drawn));
  }
  EXPECT_GT(largest_offset_m, 0.0016);
}

}  // namespace
}  // namespace test
}  // namespace sim
}  // namespace omni
