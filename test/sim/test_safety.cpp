// The firmware core on the simulated plant (SITL): hostile gains refused and
// the wheels stopped through zero set points and the watchdog, even with
// such gains in force (the ultimate-gain bench boots them past the check);
// random gains inside the bound settle and stop within the derived bound;
// the runaway detector latches on an encoder whose sign flips and on a
// motor wired backwards (the faults injected by the simulated board).
// Figures for docs/firmware.md are printed ([ figures ] lines).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "omni_config/config_error.hpp"
#include "omni_fw/wheel_loop_check.hpp"
#include "omni_sim/sitl.hpp"
#include "sim_test_util.hpp"

using namespace omni;
using namespace omni::sim;
namespace proto = omni::protocol;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint16_t kWatchdogMs = 500;

struct Gains {
  double kp, ti, td;
};
constexpr Gains kHostile[] = {{1e6, kInf, 0.0}, {1.0, 1e-30, 0.0}, {100.0, 1e-4, 1.0},
                              {3e38, 1e-38, 3e38}};

std::array<std::int16_t, 4> raw(double w_rad_s) {
  const auto v = static_cast<std::int16_t>(std::lround(w_rad_s / proto::kSpeedLsbRadS));
  return {v, v, v, v};
}

double fastestWheel(const Sitl& s) {
  double m = 0.0;
  for (double w : s.plant().truth().wheel_speed_rad_s) m = std::max(m, std::abs(w));
  return m;
}

/// Ticks until every true wheel speed is below the firmware's at-rest speed;
/// the time taken [s], or +inf after `limit_s`.
double timeToRest(Sitl& s, double limit_s) {
  const double at_rest = static_cast<double>(s.firmware().config().at_rest_rad_s);
  for (int k = 0; k * s.tickS() <= limit_s; ++k) {
    if (fastestWheel(s) < at_rest) return k * s.tickS();
    s.tick();
  }
  return kInf;
}

/// Spins the robot in place at w rad/s per wheel for `seconds`, a set point
/// every tick.
void spin(Sitl& s, double w, double seconds) {
  for (int k = 0; k * s.tickS() < seconds; ++k) {
    s.firmware().commandSpeeds(raw(w), 1);
    s.tick();
  }
}

/// The coast-down bound with the bridges cut: back-EMF braking of the spin
/// load (the firmware's wheel model, rate a = damping) from w0 to the at-rest
/// speed, w0 exp(-a t) = at_rest, plus the speed window and 50 % margin for
/// the chassis coupling (docs/firmware.md, "Stop times").
double coastBoundS(const Sitl& s, double w0) {
  const omni_fw::Config& c = s.firmware().config();
  const double a = static_cast<double>(c.wheel_damping_per_s);
  return 1.5 * std::log(w0 / static_cast<double>(c.at_rest_rad_s)) / a +
         c.speed_window_ticks * s.tickS();
}

omni_fw::Config benchConfig(const SimConfig& cfg, const Gains& g) {
  omni_fw::Config f = firmwareConfig(cfg, kWatchdogMs, 1);
  f.kp_v_per_rad_s = static_cast<omni_fw::Real>(g.kp);
  f.ti_s = static_cast<omni_fw::Real>(g.ti);
  f.td_s = static_cast<omni_fw::Real>(g.td);
  f.check_boot_gains = false;
  return f;
}

}  // namespace

// Each hostile set is refused while the robot spins and at rest; the wheels
// then stop through zero set points and, on the next spin, through the watchdog.
TEST(SitlSafety, HostileGainsRefusedAndTheWheelsStop) {
  const SimConfig cfg = test::load("ideal");
  for (const Gains& g : kHostile) {
    Sitl s(cfg, 1, firmwareConfig(cfg, kWatchdogMs, 1));
    spin(s, 10.0, 0.3);
    EXPECT_EQ(s.firmware().setGains(static_cast<float>(g.kp), static_cast<float>(g.ti),
                                    static_cast<float>(g.td)),
              proto::AckResult::kBadValue);
    s.firmware().commandSpeeds(raw(0.0), 2);
    EXPECT_LT(timeToRest(s, 1.0), 1.0) << g.kp;
    EXPECT_EQ(s.firmware().setGains(static_cast<float>(g.kp), static_cast<float>(g.ti),
                                    static_cast<float>(g.td)),
              proto::AckResult::kBadValue);
    spin(s, 10.0, 0.3);
    const double t = timeToRest(s, 2.0);  // no more set points: the watchdog
    EXPECT_LT(t, kWatchdogMs * 1e-3 + coastBoundS(s, 10.0)) << g.kp;
    EXPECT_EQ(s.firmware().runawayWheels(), 0u);
  }
}

// With a hostile set in force (booted past the check on the ultimate-gain
// bench, as no robot.yaml or SET_GAINS can), the stops still hold: the
// watchdog cuts the bridges, and zero set points the wheels do not obey are
// a runaway ("stopped": 0.5 s grace + 50 ms) that cuts them.
TEST(SitlSafety, HostileGainsInForceStillStop) {
  const SimConfig cfg = test::load("ideal");
  for (const Gains& g : kHostile) {
    {
      Sitl s(cfg, 1, benchConfig(cfg, g));
      spin(s, 10.0, 0.3);
      const double t = timeToRest(s, 3.0);  // the watchdog at 0.5 s, then the coast
      EXPECT_LT(t, kWatchdogMs * 1e-3 + coastBoundS(s, 41.0)) << g.kp;
    }
    {
      Sitl s(cfg, 1, benchConfig(cfg, g));
      spin(s, 10.0, 0.3);
      double t = kInf;
      for (int k = 0; k < 3000 && t == kInf; ++k) {
        s.firmware().commandSpeeds(raw(0.0), 3);  // fed: the watchdog never trips
        s.tick();
        if (fastestWheel(s) < static_cast<double>(s.firmware().config().at_rest_rad_s))
          t = k * s.tickS();
      }
      // Detector: stopped 0.5 s and not at rest, + 50 ms; then the coast.
      EXPECT_LT(t, 0.551 + coastBoundS(s, 41.0)) << g.kp;
      EXPECT_NE(s.firmware().runawayWheels(), 0u) << g.kp;
      std::printf("[ figures ] hostile kp %g ti %g td %g in force: zero set points -> rest in "
                  "%.3f s (runaway bits 0x%x)\n",
                  g.kp, g.ti, g.td, t, s.firmware().runawayWheels());
    }
  }
}

// Property: gains drawn at random inside the bound (seeded) give a loop that
// settles in 1 s of a 10 rad/s spin (the last 0.2 s within 0.1 rad/s peak to
// peak; within 0.5 rad/s of the set point with an I term: P alone leaves its
// offset), and a watchdog stop that reaches rest within watchdog + the coast
// bound.
TEST(SitlSafety, RandomGainsInsideTheBoundSettleAndStop) {
  const SimConfig cfg = test::load("ideal");
  const omni_fw::Config base = firmwareConfig(cfg, kWatchdogMs, 1);
  const omni_fw::WheelLoopModel model = omni_fw::wheelLoopModel(base);
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tried = 0, ran = 0;
  while (ran < 12 && tried < 10000) {
    ++tried;
    const double kp = 0.3 * std::pow(30.0, u(rng));                 // 0.3 .. 9
    const double ti = u(rng) < 0.2 ? kInf : 1e-3 * std::pow(1000.0, u(rng));  // 1 ms .. 1 s
    const double td = u(rng) < 0.3 ? 0.0 : 0.01 * u(rng);          // 0 .. 10 ms
    const auto f = [](double v) { return static_cast<double>(static_cast<float>(v)); };
    if (omni_fw::checkWheelGains(f(kp), f(ti), f(td), model) != omni_fw::WheelGainCheck::kOk)
      continue;
    ++ran;
    omni_fw::Config fc = base;
    fc.kp_v_per_rad_s = static_cast<float>(kp);
    fc.ti_s = static_cast<float>(ti);
    fc.td_s = static_cast<float>(td);
    Sitl s(cfg, 1, fc);
    spin(s, 10.0, 1.0);
    double worst = 0.0, lo = kInf, hi = -kInf;
    for (int k = 0; k < 200; ++k) {  // the last 0.2 s with set points
      s.firmware().commandSpeeds(raw(10.0), 1);
      s.tick();
      for (double w : s.plant().truth().wheel_speed_rad_s) {
        worst = std::max(worst, std::abs(w - 10.0));
        lo = std::min(lo, w);
        hi = std::max(hi, w);
      }
    }
    const double stop = timeToRest(s, 2.0);
    std::printf("[ figures ] kp %.3g ti %.3g td %.3g: |w - 10| <= %.3f, p2p %.3f rad/s, watchdog "
                "stop %.3f s\n",
                kp, ti, td, worst, hi - lo, stop);
    EXPECT_LT(hi - lo, 0.1) << kp << " " << ti << " " << td;
    if (std::isfinite(ti)) {
      EXPECT_LT(worst, 0.5) << kp << " " << ti << " " << td;
    }
    EXPECT_LT(stop, kWatchdogMs * 1e-3 + coastBoundS(s, 10.5)) << kp << " " << ti << " " << td;
    EXPECT_EQ(s.firmware().runawayWheels(), 0u);
  }
  EXPECT_EQ(ran, 12);
}

namespace {

struct RunawayFigures {
  double out_s = kInf;    ///< onset -> wheel out of its envelope (firmware's view)
  double latch_s = kInf;  ///< onset -> latched (the same tick: duty 0)
  double rest_s = kInf;   ///< onset -> every wheel below at-rest
};

/// Spins at 10 rad/s, injects `inject` on wheel 1 at 0.3 s, keeps commanding.
template <class Inject>
RunawayFigures runaway(Inject&& inject) {
  const SimConfig cfg = test::load("ideal");
  Sitl s(cfg, 1, firmwareConfig(cfg, kWatchdogMs, 1));
  spin(s, 10.0, 0.3);
  inject(s);
  RunawayFigures r;
  const omni_fw::Firmware& fw = s.firmware();
  const double wrong_way = 0.1 * static_cast<double>(fw.config().max_wheel_speed_rad_s);
  for (int k = 1; k <= 3000 && r.rest_s == kInf; ++k) {
    s.firmware().commandSpeeds(raw(10.0), 1);
    s.tick();
    const double t = k * s.tickS();
    if (r.out_s == kInf && static_cast<double>(fw.measuredRadS(1)) < -wrong_way) r.out_s = t;
    if (r.latch_s == kInf && fw.runawayWheels() != 0) {
      r.latch_s = t;
      EXPECT_EQ(fw.runawayWheels(), 0x2u);
      EXPECT_NE(fw.flags() & proto::kFlagPlantFault, 0);
      for (int i = 0; i < 4; ++i) EXPECT_EQ(s.board().motorCommand(i).duty, 0.0f);
    }
    if (r.latch_s < kInf &&
        fastestWheel(s) < static_cast<double>(fw.config().at_rest_rad_s))
      r.rest_s = t;
  }
  return r;
}

}  // namespace

TEST(SitlSafety, RunawayLatchesOnAFlippedEncoder) {
  const RunawayFigures r = runaway([](Sitl& s) { s.flipEncoderSign(1); });
  std::printf("[ figures ] encoder sign flip: out of envelope %.3f s, latched (duty 0) %.3f s, "
              "wheels at rest %.3f s after the onset\n",
              r.out_s, r.latch_s, r.rest_s);
  ASSERT_LT(r.latch_s, kInf);
  // Latched on the 51st tick out of the envelope: more than 50 ms, within 50 ms + one period.
  EXPECT_NEAR(r.latch_s - r.out_s, 0.050, 1e-9);
  EXPECT_LT(r.latch_s, 0.010 + 0.051);            // out within the speed window
  EXPECT_LT(r.rest_s, 1.0);
}

TEST(SitlSafety, RunawayLatchesOnAMotorWiredBackwards) {
  const RunawayFigures r = runaway([](Sitl& s) { s.reverseMotor(1); });
  std::printf("[ figures ] motor wired backwards: out of envelope %.3f s, latched (duty 0) %.3f "
              "s, wheels at rest %.3f s after the onset\n",
              r.out_s, r.latch_s, r.rest_s);
  ASSERT_LT(r.latch_s, kInf);
  EXPECT_NEAR(r.latch_s - r.out_s, 0.050, 1e-9);
  EXPECT_LT(r.latch_s, 0.1);
  EXPECT_LT(r.rest_s, 1.0);
}

// The detector is quiet on a normal drive with reversals (the set points of
// a square's corners), on the realistic profile.
TEST(SitlSafety, DetectorQuietOnReversals) {
  const SimConfig cfg = test::load("realistic");
  Sitl s(cfg, 3, firmwareConfig(cfg, kWatchdogMs, 1));
  for (int leg = 0; leg < 6; ++leg) {
    const double w = (leg % 2 == 0) ? 20.0 : -20.0;
    for (int k = 0; k < 400; ++k) {
      const double ramp = std::min(1.0, k / 100.0);  // 0.1 s ramps, as a host's limiter
      s.firmware().commandSpeeds(raw(w * ramp), 1);
      s.tick();
    }
  }
  EXPECT_EQ(s.firmware().runawayWheels(), 0u);
}

// robot.yaml's schema applies the same check: a hostile set in wheel_pid is
// refused naming the key, the value and the kp range for the file's ti, td.
TEST(SitlSafety, SchemaRefusesGainsOutsideTheBound) {
  SimConfig cfg = test::load("ideal");
  validateSimConfig(cfg);  // the shipped gains pass
  cfg.wheel_pid.td_s = 0.0;  // robot.yaml's gains without D: kp <= 2.76
  try {
    validateSimConfig(cfg);
    FAIL() << "accepted";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("wheel_pid.kp_v_per_rad_s"), std::string::npos) << m;
    EXPECT_NE(m.find("4.56"), std::string::npos) << m;
    EXPECT_NE(m.find("kp_v_per_rad_s in [0.03899"), std::string::npos) << m;
  }
  cfg = test::load("ideal");
  cfg.wheel_pid.kp_v_per_rad_s = 100.0;
  cfg.wheel_pid.ti_s = 1e-4;
  cfg.wheel_pid.td_s = 1.0;
  EXPECT_THROW(validateSimConfig(cfg), config::ConfigError);
  EXPECT_THROW(firmwareConfig(cfg, kWatchdogMs, 1), config::ConfigError);
}
