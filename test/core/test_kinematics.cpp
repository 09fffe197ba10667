// kinematics.hpp, wheel_geometry.hpp, presets.hpp: hand-derived scenarios for
// IK and FK, FK(IK(v)) = v for every preset, and construction-time validation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"

using namespace omni;

namespace {
constexpr double kR = 0.05;                 // wheel radius [m]
constexpr double kD = 0.24;                 // wheel-to-centre distance [m]
constexpr double kS = 0.70710678118654752;  // sin 45 deg

const OmniKinematics<4>& paper() {
  static const OmniKinematics<4> k(presets::paperXBase(kR, kD));
  return k;
}

void expectWheels(const WheelVector<4>& w, double w1, double w2, double w3, double w4,
                  double tol = 1e-12) {
  EXPECT_NEAR(w[0], w1, tol);
  EXPECT_NEAR(w[1], w2, tol);
  EXPECT_NEAR(w[2], w3, tol);
  EXPECT_NEAR(w[3], w4, tol);
}

void expectTwist(const Twist2& t, double vx, double vy, double wz, double tol = 1e-12) {
  EXPECT_NEAR(t.vx_m_s, vx, tol);
  EXPECT_NEAR(t.vy_m_s, vy, tol);
  EXPECT_NEAR(t.wz_rad_s, wz, tol);
}

std::string thrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}
}  // namespace

// --- Inverse kinematics, paper base: w_i = (sin a_i vx + cos a_i vy + d wz) / R ---

TEST(PaperIk, ForwardHalfMetrePerSecond) {
  // sin(45, 135, 225, 315) = (+s, +s, -s, -s); 0.5 / 0.05 = 10.
  expectWheels(paper().inverse({0.5, 0.0, 0.0}), 10 * kS, 10 * kS, -10 * kS, -10 * kS);
}

TEST(PaperIk, StrafeLeftHalfMetrePerSecond) {
  // cos(45, 135, 225, 315) = (+s, -s, -s, +s).
  expectWheels(paper().inverse({0.0, 0.5, 0.0}), 10 * kS, -10 * kS, -10 * kS, 10 * kS);
}

TEST(PaperIk, SpinInPlaceUsesLeverDNotR) {
  // The paper prints R*theta (docs/departures.md, eq. (1)); the lever is d: w = d wz / R = 4.8.
  expectWheels(paper().inverse({0.0, 0.0, 1.0}), 4.8, 4.8, 4.8, 4.8);
}

TEST(PaperIk, MixedTwistMatchesHandDerivedCheck) {
  // Hand check (docs/conventions.md): R = d = 1, (0.3, -0.2, 0.5) -> (0.5707, 0.8536, 0.4293,
  // 0.1464).
  const OmniKinematics<4> unit(presets::paperXBase(1.0, 1.0));
  // Row i: sin(a_i)*0.3 + cos(a_i)*(-0.2) + 0.5 = 0.5 + s*(+-0.3 -+ 0.2).
  expectWheels(unit.inverse({0.3, -0.2, 0.5}), 0.5 + 0.1 * kS, 0.5 + 0.5 * kS, 0.5 - 0.1 * kS,
               0.5 - 0.5 * kS);
  expectWheels(unit.inverse({0.3, -0.2, 0.5}), 0.5707, 0.8536, 0.4293, 0.1464, 5e-5);
}

TEST(PaperIk, WheelOneIsFrontRight) {
  const auto& w = paper().wheels();
  EXPECT_GT(w[0].position_m.x(), 0.0);  // front
  EXPECT_LT(w[0].position_m.y(), 0.0);  // right
  EXPECT_LT(w[1].position_m.x(), 0.0);  // 2 rear-right
  EXPECT_LT(w[1].position_m.y(), 0.0);
  EXPECT_LT(w[2].position_m.x(), 0.0);  // 3 rear-left
  EXPECT_GT(w[2].position_m.y(), 0.0);
  EXPECT_GT(w[3].position_m.x(), 0.0);  // 4 front-left
  EXPECT_GT(w[3].position_m.y(), 0.0);
  for (const auto& wheel : w) EXPECT_NEAR(wheel.position_m.norm(), kD, 1e-15);
}

TEST(PaperIk, RotationAboutWheelOneLeavesItStill) {
  // Off-centre rotation: instantaneous centre at wheel 1's contact p1, rate 1 rad/s.
  // Body-origin velocity v = -wz z x p1 = wz (p1y, -p1x); wheel 1's contact is at rest.
  const Eigen::Vector2d p1 = paper().wheels()[0].position_m;
  const WheelVector<4> w = paper().inverse({p1.y(), -p1.x(), 1.0});
  EXPECT_NEAR(w[0], 0.0, 1e-12);
  // Wheel 3 is opposite: its contact moves at 2 d wz along its tangent: 2 * 0.24 / 0.05.
  EXPECT_NEAR(w[2], 2.0 * kD / kR, 1e-12);
}

// --- Forward kinematics (least squares) ---

TEST(PaperFk, HandDerivedScenarios) {
  expectTwist(paper().forward(WheelVector<4>(4.8, 4.8, 4.8, 4.8)), 0.0, 0.0, 1.0);
  expectTwist(paper().forward(WheelVector<4>(10 * kS, 10 * kS, -10 * kS, -10 * kS)), 0.5, 0.0, 0.0);
  expectTwist(paper().forward(WheelVector<4>(10 * kS, -10 * kS, -10 * kS, 10 * kS)), 0.0, 0.5, 0.0);
  // Diagonal: only wheels 1 and 3 turn for motion along +x+y at 45 deg.
  // v = 0.5*(s, s): w1 = (s*0.5s + s*0.5s)/R = 0.5/0.05 = 10, w3 = -10, w2 = w4 = 0.
  expectTwist(paper().forward(WheelVector<4>(10.0, 0.0, -10.0, 0.0)), 0.5 * kS, 0.5 * kS, 0.0);
}

TEST(PaperFk, LeastSquaresIgnoresTheInconsistentWheelPattern) {
  // (1, -1, 1, -1) is orthogonal to every column of J (J^T n = 0): four wheels
  // fighting each other produce no motion, and FK must report none.
  const WheelVector<4> fight(1.0, -1.0, 1.0, -1.0);
  expectTwist(paper().forward(fight), 0.0, 0.0, 0.0, 1e-12);
  const WheelVector<4> base = paper().inverse({0.2, 0.1, -0.3});
  expectTwist(paper().forward(base + 0.7 * fight), 0.2, 0.1, -0.3, 1e-12);
  const WheelVector<4> r = paper().residual(base + 0.7 * fight);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r[i], 0.7 * fight[i], 1e-12);
}

TEST(PaperFk, PseudoInverseIsALeftInverse) {
  const Eigen::Matrix3d eye = paper().fkMatrix() * paper().ikMatrix();
  EXPECT_TRUE(eye.isApprox(Eigen::Matrix3d::Identity(), 1e-13)) << eye;
}

// --- Other presets: the model is general ---

TEST(KiwiBase, HandDerivedRows) {
  const OmniKinematics<3> kiwi(presets::kiwiBase(0.03, 0.15));
  const auto w = kiwi.inverse({0.3, 0.2, 1.0});
  // Wheel 1 at the front rolls along +y: (vy + d wz) / R.
  EXPECT_NEAR(w[0], (0.2 + 0.15) / 0.03, 1e-12);
  // Wheel 2 at 120 deg rolls along (-sin 120, cos 120).
  EXPECT_NEAR(w[1], (-std::sin(degToRad(120)) * 0.3 + std::cos(degToRad(120)) * 0.2 + 0.15) / 0.03,
              1e-12);
  // Square system: FK is the exact inverse.
  expectTwist(kiwi.forward(w), 0.3, 0.2, 1.0);
}

TEST(MecanumBase, TextbookEquations) {
  const double r = 0.04, lx = 0.2, ly = 0.15;
  const OmniKinematics<4> mec(presets::mecanumBase(r, lx, ly));
  const double vx = 0.4, vy = -0.25, wz = 0.6, k = lx + ly;
  const auto w = mec.inverse({vx, vy, wz});
  EXPECT_NEAR(w[0], (vx - vy - k * wz) / r, 1e-12);  // front-left
  EXPECT_NEAR(w[1], (vx + vy + k * wz) / r, 1e-12);  // front-right
  EXPECT_NEAR(w[2], (vx + vy - k * wz) / r, 1e-12);  // rear-left
  EXPECT_NEAR(w[3], (vx - vy + k * wz) / r, 1e-12);  // rear-right
}

// --- Property: FK(IK(v)) = v for all presets, seeded ---

template <int N>
void checkRoundTrip(const OmniKinematics<N>& kin, std::uint64_t seed, const char* name) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> lin(-2.0, 2.0), ang(-6.0, 6.0);
  for (int i = 0; i < 5000; ++i) {
    const Twist2 t{lin(rng), lin(rng), ang(rng)};
    SCOPED_TRACE(testing::Message() << name << " seed " << seed << " sample " << i << " twist ("
                                    << t.vx_m_s << ", " << t.vy_m_s << ", " << t.wz_rad_s << ")");
    const Twist2 back = kin.forward(kin.inverse(t));
    ASSERT_NEAR(back.vx_m_s, t.vx_m_s, 1e-12);
    ASSERT_NEAR(back.vy_m_s, t.vy_m_s, 1e-12);
    ASSERT_NEAR(back.wz_rad_s, t.wz_rad_s, 1e-12);
  }
}

TEST(KinematicsProperty, ForwardOfInverseIsIdentityForAllPresets) {
  checkRoundTrip(paper(), 1, "paper");
  checkRoundTrip(OmniKinematics<3>(presets::kiwiBase(0.03, 0.15)), 2, "kiwi");
  checkRoundTrip(OmniKinematics<4>(presets::mecanumBase(0.04, 0.2, 0.15)), 3, "mecanum");
}

TEST(KinematicsProperty, RandomLayoutsRoundTrip) {
  // Arbitrary 5-wheel layouts with random directions and roller angles.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> pos(-0.4, 0.4), dir(-kPi, kPi), rad(0.02, 0.1),
      roller(-0.8, 0.8);
  for (int layout = 0; layout < 50; ++layout) {
    std::array<WheelGeometry, 5> w{};
    for (auto& wheel : w) {
      const double a = dir(rng);
      wheel.position_m = {pos(rng), pos(rng)};
      wheel.rolling_direction = {std::cos(a), std::sin(a)};
      wheel.radius_m = rad(rng);
      wheel.roller_angle_rad = roller(rng);
    }
    checkRoundTrip(OmniKinematics<5>(w), 100 + layout, "random 5-wheel");
  }
}

// --- Validation at construction ---

TEST(KinematicsValidation, ZeroRadiusNamesTheWheel) {
  auto w = presets::paperXBase(kR, kD);
  w[1].radius_m = 0.0;
  const std::string msg = thrownMessage([&] { OmniKinematics<4> k(w); });
  EXPECT_NE(msg.find("wheels[1].radius_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0, inf)"), std::string::npos) << msg;
}

TEST(KinematicsValidation, NonUnitDirection) {
  auto w = presets::paperXBase(kR, kD);
  w[2].rolling_direction = {1.0, 1.0};
  const std::string msg = thrownMessage([&] { OmniKinematics<4> k(w); });
  EXPECT_NE(msg.find("wheels[2].rolling_direction"), std::string::npos) << msg;
}

TEST(KinematicsValidation, RollerAngleOutOfRange) {
  auto w = presets::mecanumBase(0.04, 0.2, 0.15);
  w[0].roller_angle_rad = degToRad(90.0);
  const std::string msg = thrownMessage([&] { OmniKinematics<4> k(w); });
  EXPECT_NE(msg.find("wheels[0].roller_angle_rad"), std::string::npos) << msg;
}

TEST(KinematicsValidation, SingularLayoutRejected) {
  // All wheels roll along x: nothing can observe vy.
  std::array<WheelGeometry, 3> w{};
  w[0].position_m = {0.0, 0.2};
  w[1].position_m = {0.0, -0.2};
  w[2].position_m = {0.3, 0.0};
  const std::string msg = thrownMessage([&] { OmniKinematics<3> k(w); });
  EXPECT_NE(msg.find("'wheels'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rank"), std::string::npos) << msg;
}

TEST(KinematicsValidation, PresetArguments) {
  const std::string msg = thrownMessage([] { presets::paperXBase(0.05, -1.0); });
  EXPECT_NE(msg.find("wheel_distance_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-1"), std::string::npos) << msg;
}
