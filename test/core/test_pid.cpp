// Tests for omni_core/pid.hpp.
//
// Plant used below: the first-order lag y' = (K u - y) / tau, discretised
// exactly for a zero-order-hold input (the controller's output is held over
// each sample period):
//   y[k+1] = a y[k] + (1 - a) K u[k],   a = exp(-dt / tau).
// The only discretisation error left is then the controller's own (sampling
// and its forward-Euler integrator), which is what the tolerances reason about.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "omni_core/pid.hpp"

namespace {

using omni::AntiWindup;
using omni::Pid;
using omni::PidConfig;
using omni::PidIdealGains;
using omni::PidParallelGains;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Exactly discretised first-order lag.
class FirstOrderPlant {
 public:
  FirstOrderPlant(double gain, double tau_s, double y0 = 0.0)
      : gain_(gain), tau_s_(tau_s), y_(y0) {}
  double step(double u, double dt_s) {
    const double a = std::exp(-dt_s / tau_s_);
    y_ = a * y_ + (1.0 - a) * gain_ * u;
    return y_;
  }
  double y() const { return y_; }

 private:
  double gain_;
  double tau_s_;
  double y_;
};

PidConfig makeConfig(double kp, double ti_s = kInf, double td_s = 0.0) {
  PidConfig cfg;
  cfg.gains = PidIdealGains{kp, ti_s, td_s};
  return cfg;
}

// Expects std::invalid_argument whose message contains every needle.
template <typename F>
void expectInvalid(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "no exception thrown";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const std::string& needle : needles) {
      EXPECT_NE(what.find(needle), std::string::npos) << "'" << needle << "' not in: " << what;
    }
  }
}

// ---------------------------------------------------------------------------
// Gain conversion
// ---------------------------------------------------------------------------

TEST(PidGains, PaperGainsToParallelByHand) {
  // Kp = 5, Ti = 2.8 s, Td = 0.6 s: ki = 5 / 2.8 = 1.785714..., kd = 5 * 0.6 = 3.
  const PidParallelGains p = omni::toParallel(PidIdealGains{5.0, 2.8, 0.6});
  EXPECT_DOUBLE_EQ(p.kp, 5.0);
  EXPECT_NEAR(p.ki, 1.7857142857142858, 1e-15);
  EXPECT_NEAR(p.kd, 3.0, 1e-15);
}

TEST(PidGains, NoIntegralMapsToZeroKiAndBack) {
  const PidParallelGains p = omni::toParallel(PidIdealGains{2.0, kInf, 0.25});
  EXPECT_EQ(p.ki, 0.0);
  EXPECT_DOUBLE_EQ(p.kd, 0.5);
  const PidIdealGains g = omni::toIdeal(p);
  EXPECT_TRUE(std::isinf(g.ti_s));
  EXPECT_DOUBLE_EQ(g.td_s, 0.25);
}

TEST(PidGains, ParallelToIdealByHand) {
  // kp = 4, ki = 2, kd = 1 -> Ti = 4 / 2 = 2 s, Td = 1 / 4 = 0.25 s.
  const PidIdealGains g = omni::toIdeal(PidParallelGains{4.0, 2.0, 1.0});
  EXPECT_DOUBLE_EQ(g.kp, 4.0);
  EXPECT_DOUBLE_EQ(g.ti_s, 2.0);
  EXPECT_DOUBLE_EQ(g.td_s, 0.25);
}

TEST(PidGains, RoundTripIdealParallelIdeal) {
  // Includes a reverse-acting (negative) gain; the ideal form handles it.
  const PidIdealGains cases[] = {PidIdealGains{5.0, 2.8, 0.6}, PidIdealGains{-1.5, 0.01, 3.0},
                                 PidIdealGains{1e-3, 1e3, 0.0}, PidIdealGains{250.0, kInf, 1e-4}};
  for (const PidIdealGains& g0 : cases) {
    SCOPED_TRACE(::testing::Message() << "kp=" << g0.kp << " ti=" << g0.ti_s << " td=" << g0.td_s);
    const PidIdealGains g1 = omni::toIdeal(omni::toParallel(g0));
    EXPECT_NEAR(g1.kp, g0.kp, 1e-15 * std::abs(g0.kp));
    if (std::isinf(g0.ti_s)) {
      EXPECT_TRUE(std::isinf(g1.ti_s));
    } else {
      EXPECT_NEAR(g1.ti_s, g0.ti_s, 4e-16 * g0.ti_s);  // two roundings: kp/ti, kp/ki
    }
    EXPECT_NEAR(g1.td_s, g0.td_s, 4e-16 * g0.td_s);
  }
}

TEST(PidGains, ToIdealRejectsZeroKp) {
  expectInvalid([] { omni::toIdeal(PidParallelGains{0.0, 1.0, 0.0}); }, {"'kp'", "ideal form"});
}

// ---------------------------------------------------------------------------
// Named scenarios with hand-derived numbers
// ---------------------------------------------------------------------------

TEST(PidScenario, ProportionalOnly) {
  Pid pid(makeConfig(2.0));
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.25, 0.01), 1.5);   // 2 * (1 - 0.25)
  EXPECT_DOUBLE_EQ(pid.update(0.0, 0.75, 0.01), -1.5);  // 2 * (0 - 0.75)
  EXPECT_DOUBLE_EQ(pid.lastOutput(), -1.5);
  EXPECT_EQ(pid.integral(), 0.0);
}

TEST(PidScenario, IntegralAccumulatesAfterTheOutput) {
  // Kp = 2, Ti = 0.5 s -> ki = 4 /s; e = 1, dt = 0.1 s: each step adds 0.4.
  // Forward Euler applied after the output: the first output has no integral.
  Pid pid(makeConfig(2.0, 0.5));
  EXPECT_NEAR(pid.update(1.0, 0.0, 0.1), 2.0, 1e-15);
  EXPECT_NEAR(pid.integral(), 0.4, 1e-15);
  EXPECT_NEAR(pid.update(1.0, 0.0, 0.1), 2.4, 1e-15);
  EXPECT_NEAR(pid.update(1.0, 0.0, 0.1), 2.8, 1e-15);
  EXPECT_NEAR(pid.integral(), 1.2, 1e-15);
  // A negative error winds it back: 1.2 - 4 * 0.5 * 0.1 = 1.0; output 2 * -0.5 + 1.2 = 0.2.
  EXPECT_NEAR(pid.update(0.0, 0.5, 0.1), 0.2, 1e-15);
  EXPECT_NEAR(pid.integral(), 1.0, 1e-15);
}

// ---------------------------------------------------------------------------
// Step responses against the closed-form continuous responses
// ---------------------------------------------------------------------------

TEST(PidStepResponse, ProportionalOnFirstOrderPlant) {
  // K = 2, tau = 0.5 s, Kp = 2 (loop gain L = K Kp = 4), set point 1.
  // Continuous: y(t) = L/(1+L) (1 - exp(-(1+L) t / tau)), y_ss = 0.8.
  //
  // Discrete loop: y[k+1] = p y[k] + (1-a) L r with p = a - (1-a) L. Its
  // steady state is (1-a) L r / (1 - a + (1-a) L) = L/(1+L) r: exactly the
  // continuous one. Its pole differs from c = exp(-(1+L) dt/tau) by
  //   p - c = -(dt/tau)^2 L (1+L) / 2 + O(dt^3)
  // and the largest response error, y_ss k |p-c| c^(k-1), peaks at
  // k = tau / ((1+L) dt), giving y_ss (dt/tau) L / (2e). With dt/tau = 0.01
  // that is 5.89e-3; the tolerance allows 10% for the O(dt^3) terms.
  const double gain = 2.0, tau_s = 0.5, kp = 2.0, r = 1.0, dt_s = 0.005;
  const double loop = gain * kp;
  const double y_ss = loop / (1.0 + loop) * r;
  const double predicted_max_error = y_ss * (dt_s / tau_s) * loop / (2.0 * std::exp(1.0));
  ASSERT_NEAR(predicted_max_error, 5.886e-3, 1e-6);

  Pid pid(makeConfig(kp));
  FirstOrderPlant plant(gain, tau_s);
  double max_error = 0.0;
  for (int k = 0; k <= 400; ++k) {  // 2 s = 20 closed-loop time constants
    const double t_s = k * dt_s;
    const double expected = y_ss * (1.0 - std::exp(-(1.0 + loop) * t_s / tau_s));
    max_error = std::max(max_error, std::abs(plant.y() - expected));
    plant.step(pid.update(r, plant.y(), dt_s), dt_s);
  }
  EXPECT_LT(max_error, 1.1 * predicted_max_error);
  EXPECT_GT(max_error, 0.9 * predicted_max_error);  // the error model is the right one
  // The transient decays as p^k = 0.9502^k; after 1000 more steps it is gone.
  for (int k = 0; k < 1000; ++k) plant.step(pid.update(r, plant.y(), dt_s), dt_s);
  EXPECT_NEAR(plant.y(), 0.8, 1e-12);  // P-only offset r / (1 + L), reproduced exactly
}

// Largest |y - r (1 - exp(-t K Kp / tau))| of a PI loop with Ti = tau.
double piStepMaxError(double dt_s) {
  // Ti = tau cancels the plant pole: L(s) = K Kp / (tau s), so the continuous
  // closed loop is first order with time constant tau / (K Kp).
  const double gain = 2.0, tau_s = 0.5, kp = 1.5, r = 1.0;
  Pid pid(makeConfig(kp, tau_s));
  FirstOrderPlant plant(gain, tau_s);
  double max_error = 0.0;
  const int steps = static_cast<int>(std::lround(2.0 / dt_s));  // 12 closed-loop time constants
  for (int k = 0; k <= steps; ++k) {
    const double expected = r * (1.0 - std::exp(-k * dt_s * gain * kp / tau_s));
    max_error = std::max(max_error, std::abs(plant.y() - expected));
    plant.step(pid.update(r, plant.y(), dt_s), dt_s);
  }
  return max_error;
}

TEST(PidStepResponse, ProportionalIntegralOnFirstOrderPlant) {
  // The sampled loop delays the control action by about half a sample (zero
  // order hold) and the forward-Euler integral by one more, so the discrete
  // response deviates from the continuous one by O(dt). The check has two
  // parts: at dt = tau/100 the deviation is below 1% of the step, and it
  // halves when dt halves, i.e. it is discretisation error and nothing else
  // (a wrong gain or integral form would leave an error that does not vanish).
  const double e1 = piStepMaxError(0.005);
  const double e2 = piStepMaxError(0.0025);
  EXPECT_LT(e1, 0.01);
  EXPECT_GT(e1 / e2, 1.8);
  EXPECT_LT(e1 / e2, 2.2);
}

TEST(PidStepResponse, IntegralRemovesOffset) {
  // Same plant under PI: no steady-state error, unlike the P-only 0.8.
  Pid pid(makeConfig(1.5, 0.5));
  FirstOrderPlant plant(2.0, 0.5);
  for (int k = 0; k < 2000; ++k) plant.step(pid.update(1.0, plant.y(), 0.005), 0.005);
  EXPECT_NEAR(plant.y(), 1.0, 1e-9);
  EXPECT_NEAR(pid.integral(), 0.5, 1e-9);  // holds u = r / K on its own
}

// ---------------------------------------------------------------------------
// Derivative on measurement and its filter
// ---------------------------------------------------------------------------

TEST(PidDerivative, SetpointStepDoesNotKick) {
  // Kp = 2, Td = 0.3 s. Derivative on error would add Kp Td de/dt =
  // 2 * 0.3 * 1 / 0.01 = 60 on the step; on measurement it adds nothing.
  Pid pid(makeConfig(2.0, kInf, 0.3));
  EXPECT_DOUBLE_EQ(pid.update(0.0, 0.5, 0.01), -1.0);
  EXPECT_DOUBLE_EQ(pid.update(0.0, 0.5, 0.01), -1.0);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.5, 0.01), 1.0);  // set point step: output = Kp e only
}

TEST(PidDerivative, ActsOnMeasurementSlope) {
  // Measurement 0 -> 0.1 in 0.1 s: slope 1 /s, D = -Kp Td * 1 = -0.6. The set
  // point follows the measurement so that e = 0 isolates the D term.
  Pid pid(makeConfig(2.0, kInf, 0.3));
  EXPECT_DOUBLE_EQ(pid.update(0.0, 0.0, 0.1), 0.0);  // first sample: no derivative yet
  EXPECT_NEAR(pid.update(0.1, 0.1, 0.1), -0.6, 1e-12);
}

TEST(PidDerivative, UnfilteredStepIsOneSampleSpike) {
  // Measurement step of 1 in dt = 0.1 s: slope 10 /s for one sample.
  Pid pid(makeConfig(2.0, kInf, 0.3));
  pid.update(0.0, 0.0, 0.1);
  EXPECT_NEAR(pid.update(1.0, 1.0, 0.1), -6.0, 1e-12);  // -Kp Td * 10
  EXPECT_NEAR(pid.update(1.0, 1.0, 0.1), 0.0, 1e-12);
}

TEST(PidDerivative, FilterSpreadsTheSpikeGeometrically) {
  // Backward-Euler low-pass with tau_f = dt = 0.1 s: alpha = tau_f/(tau_f+dt) = 0.5.
  // Filtered measurement after the unit step: 0.5, 0.75, 0.875, ...;
  // derivative 5, 2.5, 1.25 /s; D = -Kp Td * that = -3, -1.5, -0.75.
  PidConfig cfg = makeConfig(2.0, kInf, 0.3);
  cfg.derivative_filter_tau_s = 0.1;
  Pid pid(cfg);
  pid.update(0.0, 0.0, 0.1);
  EXPECT_NEAR(pid.update(1.0, 1.0, 0.1), -3.0, 1e-12);
  EXPECT_NEAR(pid.update(1.0, 1.0, 0.1), -1.5, 1e-12);
  EXPECT_NEAR(pid.update(1.0, 1.0, 0.1), -0.75, 1e-12);
}

TEST(PidDerivative, FilteredRampSlopeConverges) {
  // The filter has unit DC gain, so on a ramp of slope 2 /s the D term tends
  // to -Kp Td * 2 = -1.2; the lag decays as alpha^k = (0.05/0.06)^k.
  PidConfig cfg = makeConfig(2.0, kInf, 0.3);
  cfg.derivative_filter_tau_s = 0.05;
  Pid pid(cfg);
  double out = 0.0;
  for (int k = 0; k <= 300; ++k) {
    const double y = 2.0 * k * 0.01;
    out = pid.update(y, y, 0.01);
  }
  EXPECT_NEAR(out, -1.2, 1e-9);
}

// ---------------------------------------------------------------------------
// Output limits and anti-windup
// ---------------------------------------------------------------------------

TEST(PidLimits, OutputIsClamped) {
  PidConfig cfg = makeConfig(10.0);
  cfg.output_min = -3.0;
  cfg.output_max = 2.0;
  Pid pid(cfg);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.0, 0.01), 2.0);
  EXPECT_DOUBLE_EQ(pid.update(-1.0, 0.0, 0.01), -3.0);
  EXPECT_DOUBLE_EQ(pid.update(0.1, 0.0, 0.01), 1.0);
  EXPECT_DOUBLE_EQ(pid.lastOutput(), 1.0);
}

struct WindupRun {
  double integral_after_saturation = 0.0;
  int steps_stuck_at_max = 0;  // after the error reverses
};

// Open loop, so that every number is hand-derivable: Kp = 1, Ti = 1 s
// (ki = 1 /s), limits [-1, 1], dt = 0.1 s.
// Phase 1: e = +10 for 100 steps (10 s). Phase 2: e = -0.7; count the steps
// until the output leaves the upper limit.
WindupRun runOpenLoopWindup(AntiWindup mode) {
  PidConfig cfg = makeConfig(1.0, 1.0);
  cfg.output_min = -1.0;
  cfg.output_max = 1.0;
  cfg.anti_windup = mode;
  cfg.tracking_time_s = 1.0;
  Pid pid(cfg);
  WindupRun run;
  for (int k = 0; k < 100; ++k) pid.update(10.0, 0.0, 0.1);
  run.integral_after_saturation = pid.integral();
  for (int k = 0; k < 5000 && pid.update(-0.7, 0.0, 0.1) == 1.0; ++k) ++run.steps_stuck_at_max;
  return run;
}

TEST(PidAntiWindup, OpenLoopRecoveryCounts) {
  // kNone: the integral gains ki e dt = 1 per step -> 100. Afterwards it loses
  // 0.07 per step and the output (-0.7 + I) stays at 1 while I >= 1.7, i.e.
  // for k <= (100 - 1.7) / 0.07 = 1404.3: 1405 steps = 140.5 s.
  const WindupRun none = runOpenLoopWindup(AntiWindup::kNone);
  EXPECT_NEAR(none.integral_after_saturation, 100.0, 1e-9);
  EXPECT_EQ(none.steps_stuck_at_max, 1405);

  // kClamping: e and the excess push the same way, so it never integrates:
  // I = 0 and the output follows the error at once (-0.7).
  const WindupRun clamp = runOpenLoopWindup(AntiWindup::kClamping);
  EXPECT_EQ(clamp.integral_after_saturation, 0.0);
  EXPECT_EQ(clamp.steps_stuck_at_max, 0);

  // kBackCalculation, Tt = 1 s: I[k+1] = I + 1 + (1 - (10 + I)) * 0.1
  // = 0.9 I + 0.1 -> 1 - 0.9^100 (fixed point: u - u_sat = ki e Tt = 10).
  // The output after the reversal is -0.7 + 1 = 0.3: no steps stuck.
  const WindupRun back = runOpenLoopWindup(AntiWindup::kBackCalculation);
  EXPECT_NEAR(back.integral_after_saturation, 1.0 - std::pow(0.9, 100), 1e-12);
  EXPECT_EQ(back.steps_stuck_at_max, 0);
}

struct ClosedLoopWindup {
  double time_saturated_s = 0.0;  // after the set point drops, output still at the max
  double time_to_settle_s = 0.0;  // until |y - 0.5| stays below 0.05
};

// Plant K = 1, tau = 1 s; PI Kp = 2, Ti = 1 s; output limits [-1.2, 1.2].
// Phase 1: set point 2 (unreachable, y tops out at 1.2) for 30 s.
// Phase 2: set point 0.5, for 120 s.
ClosedLoopWindup runClosedLoopWindup(AntiWindup mode) {
  PidConfig cfg = makeConfig(2.0, 1.0);
  cfg.output_min = -1.2;
  cfg.output_max = 1.2;
  cfg.anti_windup = mode;
  Pid pid(cfg);
  FirstOrderPlant plant(1.0, 1.0);
  const double dt_s = 0.01;
  for (int k = 0; k < 3000; ++k) plant.step(pid.update(2.0, plant.y(), dt_s), dt_s);
  ClosedLoopWindup result;
  bool left_saturation = false;
  int last_outside = -1;
  for (int k = 0; k < 12000; ++k) {
    const double u = pid.update(0.5, plant.y(), dt_s);
    if (!left_saturation && u < 1.2) {
      left_saturation = true;
      result.time_saturated_s = k * dt_s;
    }
    if (std::abs(plant.y() - 0.5) >= 0.05) last_outside = k;
    plant.step(u, dt_s);
  }
  result.time_to_settle_s = (last_outside + 1) * dt_s;
  return result;
}

TEST(PidAntiWindup, ClosedLoopRecoveryAfterLongSaturation) {
  // Continuous-time hand analysis (the loop runs at dt = 0.01 s = tau/100,
  // so the discrete times agree to a few samples).
  //
  // kNone. Phase 1: the output sits at 1.2, y = 1.2 (1 - exp(-t)), so
  // e = 0.8 + 1.2 exp(-t) and I(30) = 2 * (0.8 * 30 + 1.2) = 50.4. Phase 2:
  // y stays at 1.2 while the output is stuck, e = -0.7, I falls at 1.4 /s,
  // and the output leaves the limit when 2 e + I < 1.2, i.e. I < 2.6:
  // (50.4 - 2.6) / 1.4 = 34.14 s later.
  const ClosedLoopWindup none = runClosedLoopWindup(AntiWindup::kNone);
  EXPECT_NEAR(none.time_saturated_s, 34.14, 0.1);
  EXPECT_GT(none.time_to_settle_s, 35.0);

  // Unsaturated loop in deviations Y = y - 0.5, J = I - 0.5:
  // Y' = -3 Y + J, J' = -2 Y, poles -1 and -2.
  //
  // kBackCalculation (Tt = Ti = 1 s). Phase 1 ends at the tracking fixed point
  // u - u_sat = ki e Tt = 1.6, so u = 2.8 = 2 * 0.8 + I, I = 1.2 (J = 0.7).
  // Phase 2 starts unsaturated (u = -1.4 + 1.2 = -0.2) with Y = J = 0.7,
  // which excites only the fast pole: Y = 0.7 exp(-2 t), |Y| < 0.05 after
  // ln(14) / 2 = 1.32 s.
  const ClosedLoopWindup back = runClosedLoopWindup(AntiWindup::kBackCalculation);
  EXPECT_LE(back.time_saturated_s, 0.0);
  EXPECT_NEAR(back.time_to_settle_s, 1.32, 0.03);

  // kClamping. e >= 0.8 keeps 2 e >= 1.6 above the limit throughout phase 1,
  // so I never integrates: I = 0 (J = -0.5). Phase 2: Y = -1.2 exp(-t) +
  // 1.9 exp(-2 t) (undershoot to -0.19 at 1.15 s), inside 0.05 after 3.10 s.
  // The output starts briefly at the lower limit (2 * -0.7 + 0 = -1.4), which
  // shortens that slightly.
  const ClosedLoopWindup clamp = runClosedLoopWindup(AntiWindup::kClamping);
  EXPECT_LE(clamp.time_saturated_s, 0.0);
  EXPECT_GT(clamp.time_to_settle_s, 2.9);
  EXPECT_LT(clamp.time_to_settle_s, 3.15);

  // Both recover more than ten times faster than kNone.
  EXPECT_LT(10.0 * clamp.time_to_settle_s, none.time_to_settle_s);
  EXPECT_LT(10.0 * back.time_to_settle_s, none.time_to_settle_s);
}

TEST(PidAntiWindup, BackCalculationDefaultTrackingTime) {
  PidConfig cfg = makeConfig(1.0, 4.0, 1.0);
  cfg.anti_windup = AntiWindup::kBackCalculation;
  EXPECT_DOUBLE_EQ(Pid(cfg).config().tracking_time_s, 2.0);  // sqrt(Ti Td)
  cfg.gains.td_s = 0.0;
  EXPECT_DOUBLE_EQ(Pid(cfg).config().tracking_time_s, 4.0);  // Ti
  cfg.tracking_time_s = 0.3;
  EXPECT_DOUBLE_EQ(Pid(cfg).config().tracking_time_s, 0.3);  // explicit value kept
}

TEST(PidAntiWindup, BackCalculationWithoutIntegralKeepsPureProportional) {
  // A P-only controller has no integrator to wind up. Back-calculation must
  // not create one: after a long saturation the output is again Kp e.
  PidConfig cfg = makeConfig(1.0);
  cfg.output_min = -1.0;
  cfg.output_max = 1.0;
  cfg.anti_windup = AntiWindup::kBackCalculation;
  Pid pid(cfg);
  for (int k = 0; k < 100; ++k) EXPECT_DOUBLE_EQ(pid.update(5.0, 0.0, 0.1), 1.0);
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_DOUBLE_EQ(pid.update(0.5, 0.0, 0.1), 0.5);
}

// ---------------------------------------------------------------------------
// Bumpless reset and reset()
// ---------------------------------------------------------------------------

TEST(PidReset, BumplessResetReturnsGivenOutput) {
  PidConfig cfg = makeConfig(3.0, 2.0, 0.5);
  Pid pid(cfg);
  pid.update(1.0, -4.0, 0.01);  // arbitrary history
  pid.reset(0.3, 0.8);
  EXPECT_DOUBLE_EQ(pid.lastOutput(), 0.8);
  // Zero error and an unchanged measurement: exactly the preloaded output.
  EXPECT_DOUBLE_EQ(pid.update(0.3, 0.3, 0.01), 0.8);
  // A small error adds only Kp e (plus its integral from the next step on):
  // 0.8 + 3 * 0.1 = 1.1; no derivative kick from the history before the reset.
  EXPECT_NEAR(pid.update(0.4, 0.3, 0.01), 1.1, 1e-12);
}

TEST(PidReset, BumplessResetClampsToLimits) {
  PidConfig cfg = makeConfig(1.0, 1.0);
  cfg.output_max = 2.0;
  Pid pid(cfg);
  pid.reset(0.0, 5.0);
  EXPECT_DOUBLE_EQ(pid.lastOutput(), 2.0);
  EXPECT_DOUBLE_EQ(pid.update(0.0, 0.0, 0.01), 2.0);
}

TEST(PidReset, ManualToAutomaticTransferHasNoBump) {
  // The plant sits at y = K u_manual = 1.4 under a manual output of 0.7. The
  // controller takes over with set point = measurement: the output must stay
  // at 0.7 and the plant must not move.
  FirstOrderPlant plant(2.0, 0.5, 1.4);
  Pid pid(makeConfig(4.0, 0.3, 0.05));
  pid.reset(plant.y(), 0.7);
  double max_bump = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double u = pid.update(1.4, plant.y(), 0.01);
    max_bump = std::max(max_bump, std::abs(u - 0.7));
    plant.step(u, 0.01);
  }
  EXPECT_LT(max_bump, 1e-12);
  EXPECT_NEAR(plant.y(), 1.4, 1e-12);
}

TEST(PidReset, ResetClearsEverything) {
  Pid pid(makeConfig(1.0, 1.0, 1.0));
  pid.update(1.0, 0.0, 0.1);
  pid.update(1.0, 0.5, 0.1);
  pid.reset();
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_EQ(pid.lastOutput(), 0.0);
  // The derivative restarts: a measurement far from the old one gives no kick.
  EXPECT_DOUBLE_EQ(pid.update(100.0, 100.0, 0.1), 0.0);
}

// ---------------------------------------------------------------------------
// Rejected input
// ---------------------------------------------------------------------------

TEST(PidRejection, BadDtAndNonFiniteInputAreIgnoredAndCounted) {
  Pid pid(makeConfig(2.0, 0.5, 0.1));
  Pid twin(makeConfig(2.0, 0.5, 0.1));
  const double first = pid.update(1.0, 0.2, 0.01);
  twin.update(1.0, 0.2, 0.01);
  const double integral = pid.integral();

  const double bad[][3] = {{1.0, 0.2, 0.0},   {1.0, 0.2, -0.01}, {1.0, 0.2, kNaN},
                           {1.0, 0.2, kInf},  {kNaN, 0.2, 0.01}, {kInf, 0.2, 0.01},
                           {1.0, kNaN, 0.01}, {1.0, -kInf, 0.01}};
  long expected_rejections = 0;
  for (const auto& b : bad) {
    SCOPED_TRACE(::testing::Message() << "sp=" << b[0] << " y=" << b[1] << " dt=" << b[2]);
    EXPECT_EQ(pid.update(b[0], b[1], b[2]), first);  // returns the last output
    EXPECT_EQ(pid.rejectedUpdates(), ++expected_rejections);
    EXPECT_EQ(pid.integral(), integral);
  }
  // The next valid update continues as if the bad ones never happened.
  EXPECT_EQ(pid.update(0.7, 0.4, 0.01), twin.update(0.7, 0.4, 0.01));
  EXPECT_EQ(pid.rejectedUpdates(), 8);
  EXPECT_EQ(twin.rejectedUpdates(), 0);
}

// ---------------------------------------------------------------------------
// Constructor validation
// ---------------------------------------------------------------------------

TEST(PidValidation, MessagesNameParameterValueAndRange) {
  auto make = [](PidConfig cfg) { return [cfg] { Pid pid(cfg); }; };
  PidConfig c = makeConfig(kNaN);
  expectInvalid(make(c), {"'kp'", "nan", "(-inf, inf)"});
  c = makeConfig(kInf);
  expectInvalid(make(c), {"'kp'", "(-inf, inf)"});
  c = makeConfig(1.0, 0.0);
  expectInvalid(make(c), {"'ti_s' = 0", "(0, inf]"});
  c = makeConfig(1.0, -2.0);
  expectInvalid(make(c), {"'ti_s' = -2"});
  c = makeConfig(1.0, kInf, -0.1);
  expectInvalid(make(c), {"'td_s' = -0.1", "[0, inf)"});
  c = makeConfig(1.0);
  c.derivative_filter_tau_s = -1.0;
  expectInvalid(make(c), {"'derivative_filter_tau_s' = -1"});
  c = makeConfig(1.0);
  c.output_min = 2.0;
  c.output_max = 2.0;
  expectInvalid(make(c), {"'output_min'", "output_max", "2.0"});
  c.output_max = kNaN;
  expectInvalid(make(c), {"'output_min'"});
  c = makeConfig(1.0);
  c.tracking_time_s = -1.0;
  expectInvalid(make(c), {"'tracking_time_s' = -1"});
}

TEST(PidValidation, ValidEdgeCasesAccepted) {
  EXPECT_NO_THROW(Pid(makeConfig(0.0)));        // kp = 0 is allowed (output from I only)
  EXPECT_NO_THROW(Pid(makeConfig(-3.0, 1.0)));  // reverse acting
  PidConfig c = makeConfig(1.0);
  c.output_min = -kInf;
  c.output_max = 1.0;
  EXPECT_NO_THROW(Pid{c});
}

// ---------------------------------------------------------------------------
// Seeded randomized properties
// ---------------------------------------------------------------------------

// Independent model of the documented controller (ideal form, derivative of
// a backward-Euler filtered measurement, forward-Euler integral after the
// output), without limits.
struct ReferencePid {
  double kp, ti_s, td_s, tau_f_s;
  double integral = 0.0, filtered = 0.0;
  bool init = false;
  double update(double r, double y, double dt) {
    double dy = 0.0;
    if (init) {
      const double f = (tau_f_s * filtered + dt * y) / (tau_f_s + dt);
      dy = (f - filtered) / dt;
      filtered = f;
    } else {
      filtered = y;
      init = true;
    }
    const double e = r - y;
    const double u = kp * (e - td_s * dy) + integral;
    if (!std::isinf(ti_s)) integral += kp / ti_s * e * dt;
    return u;
  }
};

TEST(PidRandomized, MatchesReferenceAndRespectsLimits) {
  constexpr std::uint32_t kSeed = 0x5eed1234u;
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double kp = (uni(rng) < 0.2 ? -1.0 : 1.0) * (0.01 + 10.0 * uni(rng));
    const double ti_s = uni(rng) < 0.25 ? kInf : 0.02 + 5.0 * uni(rng);
    const double td_s = uni(rng) < 0.3 ? 0.0 : 1.0 * uni(rng);
    const double tau_f_s = uni(rng) < 0.3 ? 0.0 : 0.2 * uni(rng);
    const double lo = -0.1 - 5.0 * uni(rng);
    const double hi = 0.1 + 5.0 * uni(rng);
    const auto mode = static_cast<AntiWindup>(trial % 3);
    std::ostringstream trace;
    trace << "seed=" << kSeed << " trial=" << trial << " kp=" << kp << " ti_s=" << ti_s
          << " td_s=" << td_s << " tau_f_s=" << tau_f_s << " limits=[" << lo << ", " << hi
          << "] mode=" << static_cast<int>(mode);
    SCOPED_TRACE(trace.str());

    PidConfig unlimited_cfg;
    unlimited_cfg.gains = PidIdealGains{kp, ti_s, td_s};
    unlimited_cfg.derivative_filter_tau_s = tau_f_s;
    unlimited_cfg.anti_windup = AntiWindup::kNone;
    Pid unlimited(unlimited_cfg);
    ReferencePid ref{kp, ti_s, td_s, tau_f_s};

    PidConfig limited_cfg = unlimited_cfg;
    limited_cfg.output_min = lo;
    limited_cfg.output_max = hi;
    limited_cfg.anti_windup = mode;
    Pid limited(limited_cfg);

    // Round trip of the gains.
    const PidIdealGains back = omni::toIdeal(omni::toParallel(unlimited_cfg.gains));
    EXPECT_NEAR(back.kp, kp, 1e-14 * std::abs(kp));
    EXPECT_NEAR(back.td_s, td_s, 1e-14 * td_s);
    if (!std::isinf(ti_s)) {
      EXPECT_NEAR(back.ti_s, ti_s, 1e-14 * ti_s);
    }

    for (int k = 0; k < 60; ++k) {
      const double r = -2.0 + 4.0 * uni(rng);
      const double y = -2.0 + 4.0 * uni(rng);
      const double dt = 1e-4 + 0.05 * uni(rng);
      SCOPED_TRACE(::testing::Message()
                   << "step=" << k << " r=" << r << " y=" << y << " dt=" << dt);
      const double expected = ref.update(r, y, dt);
      const double got = unlimited.update(r, y, dt);
      ASSERT_NEAR(got, expected, 1e-9 * (1.0 + std::abs(expected)));

      const double integral_before = limited.integral();
      const double u = limited.update(r, y, dt);
      ASSERT_GE(u, lo);
      ASSERT_LE(u, hi);
      if (mode == AntiWindup::kClamping) {
        // Never integrates further into the limit the output sits at.
        if (u == hi) {
          ASSERT_LE(limited.integral(), integral_before + 1e-15);
        }
        if (u == lo) {
          ASSERT_GE(limited.integral(), integral_before - 1e-15);
        }
      }
    }
  }
}

}  // namespace
