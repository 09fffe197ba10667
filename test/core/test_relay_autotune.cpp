// Tests for omni_core/relay_autotune.hpp.
//
// Reference plant: G(s) = K / (tau s + 1)^3. Its phase is -3 atan(w tau),
// -180 deg at w_u = tan(60 deg) / tau = sqrt(3) / tau, where
// |G(j w_u)| = K / (1 + 3)^(3/2) = K / 8. Hence Ku = 8 / K and
// Pu = 2 pi tau / sqrt(3).
//
// The plant is simulated by its exact zero-order-hold discretisation (see
// ThirdOrderLag), so the only discretisation effects are those of a sampled
// controller, which is what the real loop has too.
#include <gtest/gtest.h>

#include "core/test_util.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "omni_core/angles.hpp"
#include "omni_core/pid.hpp"
#include "omni_core/relay_autotune.hpp"
#include "omni_core/ziegler_nichols.hpp"

namespace {

using omni::RelayAutotuneConfig;
using omni::RelayAutotuner;
using omni::RelayAutotuneResult;
using omni::SustainedOscillationAnalyser;

using omni::kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Plant used throughout: K = 2, tau = 1 s -> Ku = 4, Pu = 3.6276 s.
constexpr double kGain = 2.0;
constexpr double kTau_s = 1.0;
const double kKu = 8.0 / kGain;
const double kPu_s = 2.0 * kPi * kTau_s / std::sqrt(3.0);

/// Transition matrix of three equal first-order lags in cascade over t:
/// A = (N - I) / tau with N the shift matrix, so exp(A t) =
/// exp(-s) (I + s N + s^2 N^2 / 2), s = t / tau (N^3 = 0): exact, no series.
Eigen::Matrix3d cascadeTransition(double t_s, double tau_s) {
  const double s = t_s / tau_s;
  const double e = std::exp(-s);
  Eigen::Matrix3d m;
  m << e, 0.0, 0.0,   //
      e * s, e, 0.0,  //
      e * s * s / 2.0, e * s, e;
  return m;
}

/// K / (tau s + 1)^3 as x1' = (K u - x1)/tau, x2' = (x1 - x2)/tau,
/// x3' = (x2 - x3)/tau, y = x3; stepped exactly for a held input: the
/// deviation x - K u 1 from the input's equilibrium evolves by exp(A dt).
class ThirdOrderLag {
 public:
  ThirdOrderLag(double gain, double tau_s) : gain_(gain), tau_s_(tau_s) {}
  void step(double u, double dt_s) {
    const Eigen::Vector3d eq = Eigen::Vector3d::Constant(gain_ * u);
    x_ = eq + cascadeTransition(dt_s, tau_s_) * (x_ - eq);
  }
  double y() const { return x_(2); }

 private:
  double gain_;
  double tau_s_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
};

/// The exact symmetric limit cycle of the plant under a relay of amplitude d
/// and hysteresis h around set point 0 (no describing-function
/// approximation). With half period H, the relay switches to +d when
/// y = -h (falling) and to -d when y = +h; symmetry gives x(H) = -x(0) and
/// with Phi = exp(A H), x(H) = K d 1 + Phi (x(0) - K d 1), so
///   x(0) = -(I + Phi)^-1 (I - Phi) K d 1,
/// and H solves y(0) = x3(0) = -h (bisection). The amplitude a is the largest
/// |y| over the half period, found on a fine grid of the exact solution.
struct LimitCycle {
  double period_s;
  double amplitude;
};

LimitCycle exactRelayLimitCycle(double gain, double tau_s, double d, double h) {
  const Eigen::Vector3d kd1 = Eigen::Vector3d::Constant(gain * d);
  const Eigen::Matrix3d eye = Eigen::Matrix3d::Identity();
  auto x0 = [&](double half_s) {
    const Eigen::Matrix3d phi = cascadeTransition(half_s, tau_s);
    return Eigen::Vector3d(-(eye + phi).inverse() * (eye - phi) * kd1);
  };
  // y(0) + h is > 0 for short and < 0 for long half periods (h << K d).
  double lo = 1.0 * tau_s, hi = 3.0 * tau_s;
  EXPECT_GT(x0(lo)(2) + h, 0.0);
  EXPECT_LT(x0(hi)(2) + h, 0.0);
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (x0(mid)(2) + h > 0.0 ? lo : hi) = mid;
  }
  const double half_s = 0.5 * (lo + hi);
  const Eigen::Vector3d start = x0(half_s);
  double amplitude = 0.0;
  constexpr int kGrid = 20000;
  for (int i = 0; i <= kGrid; ++i) {
    const Eigen::Vector3d x = kd1 + cascadeTransition(half_s * i / kGrid, tau_s) * (start - kd1);
    amplitude = std::max(amplitude, std::abs(x(2)));
  }
  return LimitCycle{2.0 * half_s, amplitude};
}

/// Runs the relay on the plant until done() (or a time limit).
/// Set point 1 with bias r / K = 0.5, the output that holds y = 1: the
/// oscillation is then the set-point-0 limit cycle shifted by 1.
struct RelayRun {
  RelayAutotuneResult result;
  bool done = false;
  double time_s = 0.0;
};

RelayRun runRelay(RelayAutotuneConfig cfg, double dt_s, double noise = 0.0,
                  std::uint32_t seed = 1u) {
  const double setpoint = 1.0;
  cfg.output_bias = setpoint / kGain;
  RelayAutotuner relay(cfg);
  ThirdOrderLag plant(kGain, kTau_s);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-noise, noise);
  RelayRun run;
  const long max_steps = std::lround(200.0 / dt_s);
  for (long k = 0; k < max_steps && !relay.done(); ++k) {
    const double measured = plant.y() + (noise > 0.0 ? uni(rng) : 0.0);
    plant.step(relay.update(setpoint, measured, dt_s), dt_s);
    run.time_s = (k + 1) * dt_s;
  }
  run.done = relay.done();
  run.result = relay.result();
  return run;
}

RelayAutotuneConfig relayConfig(double d = 1.0, double h = 0.0, int transient_cycles = 1) {
  RelayAutotuneConfig cfg;
  cfg.relay_amplitude = d;
  cfg.hysteresis = h;
  cfg.cycles_to_average = 4;
  cfg.transient_cycles = transient_cycles;
  return cfg;
}

// Started from rest one unit below the set point, the relay loop converges
// to its limit cycle by a factor of about 0.15 per cycle (per-cycle period
// errors +2.4%, +0.36%, +0.05%, ...; amplitude +7.8%, +1.1%, +0.17%, ...).
// With the default single transient cycle skipped, the 4-cycle average
// still carries about +0.3% of start-up error in the amplitude. Tests that
// measure the sampling error skip 3 cycles, leaving < 0.01%.
constexpr int kSettled = 3;

using omni_test::expectInvalid;

// ---------------------------------------------------------------------------
// RelayAutotuner on synthetic signals (hand-derived numbers)
// ---------------------------------------------------------------------------

TEST(RelayAutotuner, SineMeasurementGivesItsPeriodAndAmplitude) {
  // Measurement 0.5 sin(pi t): period 2 s, a = 0.5, set point 0. Then
  // Ku = 4 d / (pi a) = 4 * 2 / (pi * 0.5) = 16 / pi = 5.093 with d = 2.
  // The error -y turns positive just after t = 1, 3, 5, ... (low-to-high
  // switches). Cycles close at 3 (transient, skipped), 5, 7 and 9 s; with
  // three cycles averaged the result is complete on the first sample after
  // t = 9 s.
  RelayAutotuneConfig cfg = relayConfig(2.0);
  cfg.output_bias = 0.3;
  cfg.cycles_to_average = 3;
  RelayAutotuner relay(cfg);
  const double dt_s = 0.01;
  int k = 0;
  for (; k <= 899; ++k) {
    const double out = relay.update(0.0, 0.5 * std::sin(kPi * k * dt_s), dt_s);
    EXPECT_TRUE(out == 2.3 || out == -1.7) << out;
    if (k == 0) {
      EXPECT_EQ(out, 2.3);  // e = 0 >= 0 starts the relay high
    }
    if (k == 1) {
      EXPECT_EQ(out, -1.7);  // y > 0: e < 0
    }
  }
  EXPECT_FALSE(relay.done());  // t = 8.99 s: y > 0, the last cycle is still open
  EXPECT_EQ(relay.completedCycles(), 3);
  EXPECT_EQ(relay.result().cycles, 2);
  // t = 9.00 s (y = 0.5 sin(9 pi) rounds to +-1e-16, either side) and 9.01 s.
  for (; k <= 901; ++k) relay.update(0.0, 0.5 * std::sin(kPi * k * dt_s), dt_s);
  EXPECT_TRUE(relay.done());
  EXPECT_EQ(relay.completedCycles(), 4);
  const RelayAutotuneResult r = relay.result();
  EXPECT_EQ(r.cycles, 3);
  EXPECT_NEAR(r.pu_s, 2.0, 1e-9);
  EXPECT_NEAR(r.amplitude, 0.5, 1e-12);
  EXPECT_NEAR(r.ku, 16.0 / kPi, 1e-10);
  EXPECT_NEAR(r.period_spread, 0.0, 1e-9);
  EXPECT_NEAR(r.amplitude_spread, 0.0, 1e-9);
  EXPECT_NEAR(relay.elapsed_s(), 9.01, 1e-9);  // time starts at the first sample
}

TEST(RelayAutotuner, HysteresisDelaysTheSwitchesButNotThePeriod) {
  // y = 0.5 sin(pi t), h = 0.25: the relay goes low once e = -y < -0.25,
  // i.e. sin(pi t) > 0.5, first at t = 1/6 s: sample 17 (0.5 sin(0.17 pi) =
  // 0.2545), not 16 (0.2409). It goes high once sin(pi t) < -0.5, first at
  // t = 7/6 s: sample 117. The crossing times of +h are still 2 s apart.
  RelayAutotuneConfig cfg = relayConfig(1.0, 0.25);
  cfg.cycles_to_average = 2;
  RelayAutotuner relay(cfg);
  const double dt_s = 0.01;
  for (int k = 0; k <= 800; ++k) {
    const double out = relay.update(0.0, 0.5 * std::sin(kPi * k * dt_s), dt_s);
    if (k == 16) {
      EXPECT_EQ(out, 1.0);
    }
    if (k == 17) {
      EXPECT_EQ(out, -1.0);
    }
    if (k == 116) {
      EXPECT_EQ(out, -1.0);
    }
    if (k == 117) {
      EXPECT_EQ(out, 1.0);
    }
  }
  ASSERT_TRUE(relay.done());
  EXPECT_NEAR(relay.result().pu_s, 2.0, 1e-9);
  EXPECT_NEAR(relay.result().amplitude, 0.5, 1e-12);
}

TEST(RelayAutotuner, OscillationInsideHysteresisNeverSwitches) {
  RelayAutotuner relay(relayConfig(1.0, 0.1));
  for (int k = 0; k < 2000; ++k) {
    EXPECT_EQ(relay.update(0.0, 0.09 * std::sin(kPi * k * 0.01), 0.01), 1.0);
  }
  EXPECT_EQ(relay.completedCycles(), 0);
  EXPECT_FALSE(relay.done());
  EXPECT_EQ(relay.result().cycles, 0);
  EXPECT_EQ(relay.result().ku, 0.0);
}

TEST(RelayAutotuner, AveragesOnlyTheLastCycles) {
  // 0.5 sin(pi t) (period 2 s) until t = 12 s, then 0.25 sin(2 pi (t - 12))
  // (period 1 s). With two cycles averaged the result forgets the old ones.
  RelayAutotuneConfig cfg = relayConfig();
  cfg.cycles_to_average = 2;
  cfg.settle_tolerance = kInf;
  RelayAutotuner relay(cfg);
  const double dt_s = 0.01;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * dt_s;
    const double y = k < 1200 ? 0.5 * std::sin(kPi * t) : 0.25 * std::sin(2.0 * kPi * (t - 12.0));
    relay.update(0.0, y, dt_s);
    if (k == 1100) {
      EXPECT_NEAR(relay.result().pu_s, 2.0, 1e-9);
      EXPECT_NEAR(relay.result().amplitude, 0.5, 1e-12);
    }
  }
  EXPECT_EQ(relay.result().cycles, 2);
  EXPECT_NEAR(relay.result().pu_s, 1.0, 1e-9);
  EXPECT_NEAR(relay.result().amplitude, 0.25, 1e-12);
}

TEST(RelayAutotuner, NotDoneWhileCyclesDisagree) {
  // A growing oscillation (amplitude x1.1 per 2 s cycle) has an amplitude
  // spread of (1.1^3 - 1) / mean = 0.331 / 1.160 = 29% over four cycles:
  // never "settled" at 2%, but accepted when the check is disabled.
  for (double tolerance : {0.02, kInf}) {
    RelayAutotuneConfig cfg = relayConfig();
    cfg.settle_tolerance = tolerance;
    RelayAutotuner relay(cfg);
    for (int k = 0; k <= 3000; ++k) {
      const double t = k * 0.01;
      relay.update(0.0, 0.1 * std::pow(1.1, t / 2.0) * std::sin(kPi * t), 0.01);
    }
    EXPECT_EQ(relay.done(), std::isinf(tolerance)) << tolerance;
    EXPECT_NEAR(relay.result().amplitude_spread, 0.285, 0.02);
  }
}

TEST(RelayAutotuner, RejectsBadInputAndCountsIt) {
  RelayAutotuner relay(relayConfig(1.0));
  EXPECT_EQ(relay.update(0.0, 0.1, 0.01), -1.0);  // e < 0: low
  EXPECT_EQ(relay.update(0.0, 0.1, 0.01), -1.0);
  const double elapsed = relay.elapsed_s();
  EXPECT_EQ(relay.update(0.0, -0.1, 0.0), -1.0);
  EXPECT_EQ(relay.update(0.0, -0.1, -1.0), -1.0);
  EXPECT_EQ(relay.update(0.0, -0.1, kNaN), -1.0);
  EXPECT_EQ(relay.update(0.0, -0.1, kInf), -1.0);
  EXPECT_EQ(relay.update(kNaN, -0.1, 0.01), -1.0);
  EXPECT_EQ(relay.update(0.0, kInf, 0.01), -1.0);
  EXPECT_EQ(relay.rejectedUpdates(), 6);
  EXPECT_EQ(relay.elapsed_s(), elapsed);
  EXPECT_EQ(relay.update(0.0, -0.1, 0.01), 1.0);  // the valid sample switches it
  EXPECT_EQ(relay.rejectedUpdates(), 6);
}

TEST(RelayAutotuner, ResetRestartsTheExperiment) {
  RelayAutotuner relay(relayConfig());
  for (int k = 0; k <= 1200; ++k) relay.update(0.0, 0.5 * std::sin(kPi * k * 0.01), 0.01);
  ASSERT_TRUE(relay.done());
  relay.reset();
  EXPECT_FALSE(relay.done());
  EXPECT_EQ(relay.completedCycles(), 0);
  EXPECT_EQ(relay.result().cycles, 0);
  EXPECT_EQ(relay.elapsed_s(), 0.0);
  EXPECT_EQ(relay.lastOutput(), 0.0);  // the bias
}

TEST(RelayAutotuner, ConstructorValidation) {
  auto make = [](RelayAutotuneConfig c) { return [c] { RelayAutotuner r(c); }; };
  RelayAutotuneConfig c = relayConfig();
  for (double d : {0.0, -1.0, kNaN, kInf}) {
    c = relayConfig();
    c.relay_amplitude = d;
    expectInvalid(make(c), "'relay_amplitude'");
  }
  c = relayConfig();
  c.relay_amplitude = -2.0;
  expectInvalid(make(c), "'relay_amplitude' = -2 is outside the allowed range (0, inf)");
  c = relayConfig();
  c.output_bias = kNaN;
  expectInvalid(make(c), "'output_bias'");
  c = relayConfig();
  c.hysteresis = -0.01;
  expectInvalid(make(c), "'hysteresis' = -0.01");
  for (int n : {0, -1, RelayAutotuner::kMaxCycles + 1}) {
    c = relayConfig();
    c.cycles_to_average = n;
    expectInvalid(make(c), "'cycles_to_average' = " + std::to_string(n));
  }
  c = relayConfig();
  c.cycles_to_average = RelayAutotuner::kMaxCycles;
  EXPECT_NO_THROW(make(c)());
  for (int n : {-1, 17}) {
    c = relayConfig();
    c.transient_cycles = n;
    expectInvalid(make(c), "'transient_cycles'");
  }
  for (double tol : {0.0, -0.5, kNaN}) {
    c = relayConfig();
    c.settle_tolerance = tol;
    expectInvalid(make(c), "'settle_tolerance'");
  }
}

// ---------------------------------------------------------------------------
// RelayAutotuner on the third-order plant
// ---------------------------------------------------------------------------

TEST(RelayOnThirdOrderPlant, ExactLimitCycleDeviatesFromKuPuByAFewPercent) {
  // The describing function keeps only the square wave's fundamental. For
  // this plant the third harmonic is attenuated relative to the fundamental
  // by |G(3 j w_u)| / (3 |G(j w_u)|) = 8 / (3 * 28^1.5) = 1.8% (5th: 0.24%),
  // so a few percent is the expected size of the approximation error. The
  // exact limit cycle quantifies it: T = 3.6798 s (+1.4% vs Pu) and
  // a = 0.32612, i.e. 4 d / (pi a) = 3.904 (-2.4% vs Ku = 4).
  const LimitCycle lc = exactRelayLimitCycle(kGain, kTau_s, 1.0, 0.0);
  EXPECT_NEAR(lc.period_s, 3.6798, 1e-4);
  EXPECT_NEAR(lc.amplitude, 0.32612, 1e-5);
  const double ku_df = 4.0 / (kPi * lc.amplitude);
  EXPECT_NEAR(ku_df / kKu - 1.0, -0.024, 0.001);
  EXPECT_NEAR(lc.period_s / kPu_s - 1.0, 0.0144, 0.0005);
}

TEST(RelayOnThirdOrderPlant, EstimatesKuAndPu) {
  // Sampled at dt = 1 ms (Pu / 3600), the relay switches on the first sample
  // past each crossing: up to one sample late, on average half a sample. That
  // acts like a dead time of dt/2 and lengthens the period and grows the
  // amplitude by a few dt / Pu (measured +0.06% and +0.14%). Allowing 0.3%
  // against the exact limit cycle and adding the DF error above (-2.4%,
  // +1.4%) gives the tolerances against the true Ku and Pu: 3% and 2%.
  const LimitCycle lc = exactRelayLimitCycle(kGain, kTau_s, 1.0, 0.0);
  const RelayRun run = runRelay(relayConfig(1.0, 0.0, kSettled), 1e-3);
  ASSERT_TRUE(run.done);
  EXPECT_LT(run.time_s, 30.0);  // 3 + 4 cycles of 3.7 s, plus the first half cycle
  EXPECT_EQ(run.result.cycles, 4);
  EXPECT_NEAR(run.result.pu_s / lc.period_s, 1.0, 0.003);
  EXPECT_NEAR(run.result.amplitude / lc.amplitude, 1.0, 0.003);
  EXPECT_NEAR(run.result.ku / kKu, 1.0, 0.03);
  EXPECT_NEAR(run.result.pu_s / kPu_s, 1.0, 0.02);
}

TEST(RelayOnThirdOrderPlant, DefaultConfigurationIsWithinHalfAPercent) {
  // Default: one transient cycle skipped, 2% settle tolerance. The start-up
  // error left in the average (about +0.3% in the amplitude, see kSettled)
  // plus the sampling error stays below 0.5%.
  const LimitCycle lc = exactRelayLimitCycle(kGain, kTau_s, 1.0, 0.0);
  const RelayRun run = runRelay(RelayAutotuneConfig{}, 1e-3);
  ASSERT_TRUE(run.done);
  EXPECT_NEAR(run.result.pu_s / lc.period_s, 1.0, 0.005);
  EXPECT_NEAR(run.result.amplitude / lc.amplitude, 1.0, 0.005);
}

TEST(RelayOnThirdOrderPlant, SamplingErrorShrinksWithDt) {
  // The remaining deviation from the exact limit cycle is a sampling effect:
  // ten times finer sampling shrinks it about tenfold (+0.06% -> +0.006% in
  // the period, +0.14% -> +0.015% in the amplitude).
  const LimitCycle lc = exactRelayLimitCycle(kGain, kTau_s, 1.0, 0.0);
  const RelayRun coarse = runRelay(relayConfig(1.0, 0.0, kSettled), 1e-3);
  const RelayRun fine = runRelay(relayConfig(1.0, 0.0, kSettled), 1e-4);
  ASSERT_TRUE(coarse.done && fine.done);
  const double coarse_amplitude_error = coarse.result.amplitude / lc.amplitude - 1.0;
  const double fine_amplitude_error = fine.result.amplitude / lc.amplitude - 1.0;
  EXPECT_NEAR(fine.result.pu_s / lc.period_s, 1.0, 1e-4);
  EXPECT_NEAR(fine_amplitude_error, 0.0, 3e-4);
  EXPECT_LT(std::abs(fine_amplitude_error) * 5.0, std::abs(coarse_amplitude_error));
}

TEST(RelayOnThirdOrderPlant, EstimateIsIndependentOfRelayAmplitude) {
  // The plant is linear: d scales the limit cycle's amplitude, not its
  // frequency, and Ku = 4 d / (pi a) is unchanged. (The smaller relay starts
  // relatively farther from its limit cycle, hence the settled start.)
  const RelayRun small = runRelay(relayConfig(0.25, 0.0, kSettled), 1e-3);
  const RelayRun large = runRelay(relayConfig(4.0, 0.0, kSettled), 1e-3);
  ASSERT_TRUE(small.done && large.done);
  EXPECT_NEAR(large.result.amplitude / small.result.amplitude, 16.0, 16.0 * 1e-3);
  EXPECT_NEAR(large.result.ku / small.result.ku, 1.0, 1e-3);
  EXPECT_NEAR(large.result.pu_s / small.result.pu_s, 1.0, 1e-3);
}

TEST(RelayOnThirdOrderPlant, HysteresisBiasesAsDocumented) {
  // With hysteresis h the describing function is (4 d / (pi a)) exp(-j eps),
  // eps = asin(h/a): the loop oscillates where arg G = -180 deg + eps, below
  // w_u. For this plant d(arg G)/dw = -3 tau / (1 + 3) at w_u, so
  // dw / w_u = -eps / (0.75 sqrt 3) = -0.77 eps (Pu longer by 0.77 eps), and
  // d ln|G| / d ln w = -3 * 3/4 = -2.25, so Ku = 1/|G| drops by
  // 2.25 * 0.77 eps = 1.73 eps. h = 0.02 with a = 0.359: eps = 0.0557,
  // Pu +4.3%, Ku -9.6% (first order; measured +4.3%, -9.1%).
  // The exact hysteretic limit cycle is reproduced as closely as the ideal one.
  const double h = 0.02;
  const LimitCycle lc = exactRelayLimitCycle(kGain, kTau_s, 1.0, h);
  const RelayRun ideal = runRelay(relayConfig(1.0, 0.0, kSettled), 1e-3);
  const RelayRun hyst = runRelay(relayConfig(1.0, h, kSettled), 1e-3);
  ASSERT_TRUE(ideal.done && hyst.done);
  EXPECT_NEAR(hyst.result.pu_s / lc.period_s, 1.0, 0.003);
  EXPECT_NEAR(hyst.result.amplitude / lc.amplitude, 1.0, 0.003);
  const double eps = std::asin(h / hyst.result.amplitude);
  EXPECT_NEAR(eps, 0.0557, 5e-4);
  EXPECT_NEAR(hyst.result.pu_s / ideal.result.pu_s - 1.0, 0.77 * eps, 0.005);
  EXPECT_NEAR(hyst.result.ku / ideal.result.ku - 1.0, -1.73 * eps, 0.01);
}

TEST(RelayOnThirdOrderPlant, StartAtSetPointWaitsForTheLimitCycle) {
  // Switched in with the process already at the set point (set point 0,
  // bias 0, y = 0), the relay first chatters with a tiny, fast oscillation
  // that takes several cycles to grow into the limit cycle. The settle check
  // keeps those cycles out of the result.
  RelayAutotuner relay(relayConfig(1.0));
  ThirdOrderLag plant(kGain, kTau_s);
  const double dt_s = 1e-3;
  for (int k = 0; k < 200000 && !relay.done(); ++k) {
    plant.step(relay.update(0.0, plant.y(), dt_s), dt_s);
  }
  ASSERT_TRUE(relay.done());
  EXPECT_GT(relay.completedCycles(), 5);  // more than transient + 4
  const LimitCycle lc = exactRelayLimitCycle(kGain, kTau_s, 1.0, 0.0);
  EXPECT_NEAR(relay.result().pu_s / lc.period_s, 1.0, 0.005);
  EXPECT_NEAR(relay.result().amplitude / lc.amplitude, 1.0, 0.01);
}

TEST(RelayOnThirdOrderPlant, SeededNoiseWithHysteresis) {
  // Uniform measurement noise of +-0.004 (1.2% of a) with h = 0.01 > noise:
  // no chatter. Peak picking adds up to the noise amplitude to the measured
  // amplitude (+1.2% at most); crossing times jitter by noise / slope =
  // 0.004 / (a w_u) = 7 ms per switch, which the averaging of 8 cycles
  // reduces. Tolerances: 2% amplitude and 1% period against the exact
  // hysteretic limit cycle; settle tolerance relaxed to 5% for the noise.
  const double h = 0.01;
  const LimitCycle lc = exactRelayLimitCycle(kGain, kTau_s, 1.0, h);
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(::testing::Message() << "seed=" << seed);
    RelayAutotuneConfig cfg = relayConfig(1.0, h);
    cfg.cycles_to_average = 8;
    cfg.settle_tolerance = 0.05;
    const RelayRun run = runRelay(cfg, 1e-3, 0.004, seed);
    ASSERT_TRUE(run.done);
    EXPECT_NEAR(run.result.amplitude / lc.amplitude, 1.0, 0.02);
    EXPECT_GE(run.result.amplitude, lc.amplitude * 0.998);  // biased up, not down
    EXPECT_NEAR(run.result.pu_s / lc.period_s, 1.0, 0.01);
  }
}

// ---------------------------------------------------------------------------
// SustainedOscillationAnalyser on synthetic signals
// ---------------------------------------------------------------------------

// Feeds c + A exp(-sigma t) cos(w t) for `duration_s`.
SustainedOscillationAnalyser feedDampedCosine(double c, double amplitude, double sigma, double w,
                                              double duration_s, double dt_s,
                                              double noise_band = 0.0) {
  SustainedOscillationAnalyser an(noise_band);
  const long n = std::lround(duration_s / dt_s);
  for (long k = 0; k <= n; ++k) {
    const double t = k * dt_s;
    an.update(c + amplitude * std::exp(-sigma * t) * std::cos(w * t), dt_s);
  }
  return an;
}

TEST(OscillationAnalyser, DampedCosineRatioIsExpMinusSigmaPeriod) {
  // sigma = 0.1 /s, w = pi rad/s (period 2 s): ratio = exp(-0.1 * 2) = 0.81873,
  // whatever the offset c. Sampled extrema are off by at most
  // A w^2 (dt/2)^2 / 2 = 2.5e-6 of a swing of ~3: 1e-4 is ample; the
  // extremum times are sample times, so the period is within one sample.
  for (double c : {0.0, 3.0, -50.0}) {
    SCOPED_TRACE(c);
    const auto an = feedDampedCosine(c, 2.0, 0.1, kPi, 10.0, 1e-3);
    ASSERT_TRUE(an.hasRatio());
    EXPECT_NEAR(an.amplitudeRatio(), std::exp(-0.2), 1e-4);
    EXPECT_NEAR(an.period_s(), 2.0, 1e-3);
  }
}

TEST(OscillationAnalyser, SustainedAndGrowing) {
  EXPECT_NEAR(feedDampedCosine(1.0, 1.0, 0.0, 2.0, 20.0, 1e-3).amplitudeRatio(), 1.0, 1e-5);
  // sigma = -0.05, w = 2 (period pi): ratio = exp(0.05 pi) = 1.1701.
  const auto grow = feedDampedCosine(1.0, 1.0, -0.05, 2.0, 20.0, 1e-3);
  EXPECT_NEAR(grow.amplitudeRatio(), std::exp(0.05 * kPi), 1e-4);
  EXPECT_NEAR(grow.period_s(), kPi, 1e-3);
}

TEST(OscillationAnalyser, NeedsFourExtremaForARatio) {
  // cos(pi t) from t = 0: the start is not an extremum; the first confirmed
  // ones are the minimum at 1 s, the maximum at 2 s, the minimum at 3 s...
  SustainedOscillationAnalyser an;
  int confirmed = 0;
  for (int k = 0; k <= 3010; ++k) confirmed += an.update(std::cos(kPi * k * 1e-3), 1e-3) ? 1 : 0;
  EXPECT_EQ(confirmed, 3);
  EXPECT_TRUE(an.hasPeriod());
  EXPECT_FALSE(an.hasRatio());
  EXPECT_EQ(an.amplitudeRatio(), 0.0);
  EXPECT_NEAR(an.period_s(), 2.0, 1e-9);
  EXPECT_NEAR(an.lastExtremum(), -1.0, 1e-12);
}

TEST(OscillationAnalyser, NoiseBandSuppressesFalseExtrema) {
  // sin(pi t) plus an alternating +-0.02 disturbance, 10 s at dt = 0.01: the
  // true extrema are at 0.5, 1.5, ..., 9.5 s (10 of them). The disturbance
  // jumps by 0.04 per sample, more than the signal's largest change
  // (pi * 0.01 = 0.031), so without a band every sample is a reversal; a
  // band of 0.05 > 0.04 ignores them all.
  auto run = [](double band) {
    SustainedOscillationAnalyser an(band);
    for (int k = 0; k <= 1000; ++k) {
      an.update(std::sin(kPi * k * 0.01) + (k % 2 == 0 ? 0.02 : -0.02), 0.01);
    }
    return an;
  };
  const auto clean = run(0.05);
  EXPECT_EQ(clean.extremaCount(), 10);
  EXPECT_NEAR(clean.period_s(), 2.0, 0.03);
  EXPECT_NEAR(clean.amplitudeRatio(), 1.0, 0.02);
  EXPECT_GT(run(0.0).extremaCount(), 990);
}

TEST(OscillationAnalyser, RejectsBadInputAndValidates) {
  SustainedOscillationAnalyser an;
  EXPECT_FALSE(an.update(1.0, 0.0));
  EXPECT_FALSE(an.update(1.0, -1.0));
  EXPECT_FALSE(an.update(kNaN, 0.1));
  EXPECT_FALSE(an.update(1.0, kInf));
  EXPECT_EQ(an.rejectedUpdates(), 4);
  EXPECT_EQ(an.extremaCount(), 0);
  expectInvalid([] { SustainedOscillationAnalyser bad(-0.1); }, "'noise_band' = -0.1");
}

// ---------------------------------------------------------------------------
// The classic procedure: P control of the third-order plant
// ---------------------------------------------------------------------------

// P control at kp, set point step 1 from rest, analyser on y.
SustainedOscillationAnalyser runProportional(double kp, double dt_s, double duration_s = 40.0) {
  omni::PidConfig cfg;
  cfg.gains.kp = kp;
  omni::Pid pid(cfg);
  ThirdOrderLag plant(kGain, kTau_s);
  SustainedOscillationAnalyser an;
  const long n = std::lround(duration_s / dt_s);
  for (long k = 0; k < n; ++k) {
    an.update(plant.y(), dt_s);
    plant.step(pid.update(1.0, plant.y(), dt_s), dt_s);
  }
  return an;
}

// Continuous closed loop (tau s + 1)^3 + K kp = 0: with c = (K kp)^(1/3),
// tau s = -1 + c exp(+-j pi/3), so sigma = (1 - c/2)/tau, w = c sqrt(3)/(2 tau)
// and the swing ratio per period is exp(-2 pi sigma / w).
double continuousRatio(double kp) {
  const double c = std::cbrt(kGain * kp);
  const double sigma = (1.0 - 0.5 * c) / kTau_s;
  const double w = c * std::sqrt(3.0) / (2.0 * kTau_s);
  return std::exp(-2.0 * kPi * sigma / w);
}

TEST(ClassicProcedure, RatioIsOneAtKu) {
  // At Kp = Ku the continuous loop is exactly marginal. The sampled P
  // controller with a held output adds a dead time of about dt/2; a
  // first-order perturbation of 1 + L(s) e^(-s dt/2) = 0 at s = j w_u moves
  // the poles by Re ds = (dt/2) / tau^2, i.e. a ratio of
  // exp(pi dt / (sqrt(3) tau)) = 1.00181 at dt = 1 ms.
  const double dt_s = 1e-3;
  const auto an = runProportional(kKu, dt_s);
  ASSERT_TRUE(an.hasRatio());
  EXPECT_NEAR(an.amplitudeRatio(), std::exp(kPi * dt_s / (std::sqrt(3.0) * kTau_s)), 2e-4);
  EXPECT_NEAR(an.amplitudeRatio(), 1.0, 0.005);
  EXPECT_NEAR(an.period_s(), kPu_s, 2.0 * dt_s);
}

TEST(ClassicProcedure, RatioBelowOneBelowKuAboveOneAbove) {
  // 0.8 Ku: c = 6.4^(1/3) = 1.8566, sigma = 0.0717 /s, w = 1.6079 rad/s:
  // ratio 0.7557, period 3.908 s. 1.2 Ku: ratio 1.238, period 3.415 s.
  // The half-sample delay shifts the ratio by ~0.2% (see RatioIsOneAtKu).
  const double dt_s = 1e-3;
  const auto below = runProportional(0.8 * kKu, dt_s);
  ASSERT_TRUE(below.hasRatio());
  EXPECT_NEAR(continuousRatio(0.8 * kKu), 0.7557, 1e-4);
  EXPECT_NEAR(below.amplitudeRatio(), continuousRatio(0.8 * kKu), 0.003);
  EXPECT_LT(below.amplitudeRatio(), 0.8);
  EXPECT_NEAR(below.period_s(), 2.0 * kPi / 1.6079, 0.005);

  const auto above = runProportional(1.2 * kKu, dt_s, 25.0);
  ASSERT_TRUE(above.hasRatio());
  EXPECT_NEAR(above.amplitudeRatio(), continuousRatio(1.2 * kKu), 0.006);
  EXPECT_GT(above.amplitudeRatio(), 1.2);
}

TEST(ClassicProcedure, RaisingKpFindsKuThenZieglerNichols) {
  // The paper's procedure: raise Kp in steps of 0.25 until the oscillation
  // no longer decays (ratio >= 0.99). At 3.75 the ratio is 0.924, at 4.0 it
  // is 1.002: Ku = 4 is found, with its period, and the classic rule gives
  // Kp = 2.4, Ti = Pu/2 = 1.814 s, Td = Pu/8 = 0.453 s.
  const double dt_s = 1e-3;
  double ku = 0.0, pu_s = 0.0;
  for (int step = 0; step <= 20; ++step) {
    const double kp = 1.0 + 0.25 * step;  // 1.0, 1.25, ..., 6.0
    const auto an = runProportional(kp, dt_s);
    if (an.hasRatio() && an.amplitudeRatio() >= 0.99) {
      ku = kp;
      pu_s = an.period_s();
      break;
    }
  }
  EXPECT_DOUBLE_EQ(ku, 4.0);
  ASSERT_GT(pu_s, 0.0);
  const omni::PidIdealGains g =
      omni::zieglerNichols(omni::ZieglerNicholsRule::kClassicPid, ku, pu_s);
  EXPECT_DOUBLE_EQ(g.kp, 2.4);
  EXPECT_NEAR(g.ti_s, kPu_s / 2.0, 2e-3);
  EXPECT_NEAR(g.td_s, kPu_s / 8.0, 1e-3);
}

TEST(ClassicProcedure, RelayTunedPidControlsThePlant) {
  // End to end: relay estimate -> classic ZN PID -> closed loop. ZN tuning
  // aims at a quarter-amplitude decay and overshoots a lot (here ~50%); the
  // loop must be stable and settle at the set point without offset.
  const RelayRun run = runRelay(relayConfig(1.0), 1e-3);
  ASSERT_TRUE(run.done);
  omni::PidConfig cfg;
  cfg.gains =
      omni::zieglerNichols(omni::ZieglerNicholsRule::kClassicPid, run.result.ku, run.result.pu_s);
  cfg.derivative_filter_tau_s = 0.01;
  omni::Pid pid(cfg);
  ThirdOrderLag plant(kGain, kTau_s);
  double peak = 0.0;
  for (int k = 0; k < 40000; ++k) {
    plant.step(pid.update(1.0, plant.y(), 1e-3), 1e-3);
    peak = std::max(peak, plant.y());
  }
  EXPECT_GT(peak, 1.1);
  EXPECT_LT(peak, 1.8);
  EXPECT_NEAR(plant.y(), 1.0, 1e-3);
}

}  // namespace
