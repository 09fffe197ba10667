// Tests for omni_core/ziegler_nichols.hpp: the ultimate-gain table rows,
// the sample-period conversion and parameter validation.
#include <gtest/gtest.h>

#include "core/test_util.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "omni_core/ziegler_nichols.hpp"

namespace {

using omni::PidIdealGains;
using omni::ZieglerNicholsRule;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-12;

// Ku = 10, Pu = 2.4 s: every table entry is a round number.
constexpr double kKu = 10.0;
constexpr double kPu_s = 2.4;

void expectGains(const PidIdealGains& g, double kp, double ti_s, double td_s) {
  EXPECT_NEAR(g.kp, kp, kTol);
  if (std::isinf(ti_s)) {
    EXPECT_TRUE(std::isinf(g.ti_s) && g.ti_s > 0.0) << "ti_s = " << g.ti_s;
  } else {
    EXPECT_NEAR(g.ti_s, ti_s, kTol);
  }
  EXPECT_NEAR(g.td_s, td_s, kTol);
}

using omni_test::expectInvalid;

TEST(ZieglerNichols, PRuleHalfKuNoIntegralNoDerivative) {
  // Kp = 0.5 * 10 = 5.
  expectGains(omni::zieglerNichols(ZieglerNicholsRule::kP, kKu, kPu_s), 5.0, kInf, 0.0);
}

TEST(ZieglerNichols, PIRule) {
  // Kp = 0.45 * 10 = 4.5, Ti = 2.4 / 1.2 = 2.
  expectGains(omni::zieglerNichols(ZieglerNicholsRule::kPI, kKu, kPu_s), 4.5, 2.0, 0.0);
}

TEST(ZieglerNichols, ClassicPidRule) {
  // Kp = 0.6 * 10 = 6, Ti = 2.4 / 2 = 1.2, Td = 2.4 / 8 = 0.3.
  expectGains(omni::zieglerNichols(ZieglerNicholsRule::kClassicPid, kKu, kPu_s), 6.0, 1.2, 0.3);
}

TEST(ZieglerNichols, PessenIntegralRule) {
  // Kp = 0.7 * 10 = 7, Ti = 2.4 / 2.5 = 0.96, Td = 0.15 * 2.4 = 0.36.
  expectGains(omni::zieglerNichols(ZieglerNicholsRule::kPessenIntegral, kKu, kPu_s), 7.0, 0.96,
              0.36);
}

TEST(ZieglerNichols, SomeOvershootRule) {
  // Kp = 0.33 * 10 = 3.3, Ti = 1.2, Td = 2.4 / 3 = 0.8.
  expectGains(omni::zieglerNichols(ZieglerNicholsRule::kSomeOvershoot, kKu, kPu_s), 3.3, 1.2, 0.8);
}

TEST(ZieglerNichols, NoOvershootRule) {
  // Kp = 0.2 * 10 = 2, Ti = 1.2, Td = 0.8.
  expectGains(omni::zieglerNichols(ZieglerNicholsRule::kNoOvershoot, kKu, kPu_s), 2.0, 1.2, 0.8);
}

TEST(ZieglerNichols, ClassicRuleFixesTiOverTdAtFour) {
  // Ti/Td = (Pu/2)/(Pu/8) = 4 for any Ku, Pu; the paper's Kp = 5, Ti = 2.8,
  // Td = 0.6 has 4.67, so it is not a verbatim classic-rule lookup. The
  // classic rule with Ku = 5/0.6 and Pu = 5.6 s reproduces Kp and Ti but
  // gives Td = 0.7, not 0.6.
  for (double pu_s : {0.1, 1.0, 5.6, 37.0}) {
    const PidIdealGains g = omni::zieglerNichols(ZieglerNicholsRule::kClassicPid, 3.0, pu_s);
    EXPECT_NEAR(g.ti_s / g.td_s, 4.0, 1e-12) << "pu_s = " << pu_s;
  }
  const PidIdealGains paper_like =
      omni::zieglerNichols(ZieglerNicholsRule::kClassicPid, 5.0 / 0.6, 5.6);
  expectGains(paper_like, 5.0, 2.8, 0.7);
}

TEST(ZieglerNichols, GainsScaleLinearlyWithKuAndTimesWithPu) {
  const auto rules = {ZieglerNicholsRule::kP,
                      ZieglerNicholsRule::kPI,
                      ZieglerNicholsRule::kClassicPid,
                      ZieglerNicholsRule::kPessenIntegral,
                      ZieglerNicholsRule::kSomeOvershoot,
                      ZieglerNicholsRule::kNoOvershoot};
  for (ZieglerNicholsRule rule : rules) {
    SCOPED_TRACE(static_cast<int>(rule));
    const PidIdealGains a = omni::zieglerNichols(rule, 2.0, 3.0);
    const PidIdealGains b = omni::zieglerNichols(rule, 6.0, 1.5);  // Ku x3, Pu /2
    EXPECT_NEAR(b.kp, 3.0 * a.kp, 1e-12);
    if (std::isinf(a.ti_s)) {
      EXPECT_TRUE(std::isinf(b.ti_s));
    } else {
      EXPECT_NEAR(b.ti_s, 0.5 * a.ti_s, 1e-12);
    }
    EXPECT_NEAR(b.td_s, 0.5 * a.td_s, 1e-12);
  }
}

TEST(ZieglerNichols, ResultIsAcceptedByPid) {
  omni::PidConfig cfg;
  cfg.gains = omni::zieglerNichols(ZieglerNicholsRule::kP, kKu, kPu_s);
  EXPECT_NO_THROW(omni::Pid{cfg});
  cfg.gains = omni::zieglerNichols(ZieglerNicholsRule::kClassicPid, kKu, kPu_s);
  EXPECT_NO_THROW(omni::Pid{cfg});
}

TEST(ZieglerNichols, RejectsNonPositiveOrNonFiniteKuAndPu) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double ku : {0.0, -1.0, nan, kInf}) {
    SCOPED_TRACE(ku);
    expectInvalid([&] { omni::zieglerNichols(ZieglerNicholsRule::kClassicPid, ku, 1.0); }, "'ku'");
  }
  for (double pu_s : {0.0, -2.0, nan, kInf}) {
    SCOPED_TRACE(pu_s);
    expectInvalid([&] { omni::zieglerNichols(ZieglerNicholsRule::kPI, 1.0, pu_s); }, "'pu_s'");
  }
  // The message carries the value and the allowed range.
  expectInvalid([] { omni::zieglerNichols(ZieglerNicholsRule::kP, -3.0, 1.0); },
                "'ku' = -3 is outside the allowed range (0, inf)");
}

TEST(ZieglerNichols, SamplePeriodsToSecondsScalesTiAndTdOnly) {
  // The paper's Ti = 2.8, Td = 0.6 read as samples of a 10 ms loop:
  // Ti = 0.028 s, Td = 0.006 s; Kp unchanged.
  const PidIdealGains s = omni::samplePeriodsToSeconds(PidIdealGains{5.0, 2.8, 0.6}, 0.01);
  expectGains(s, 5.0, 0.028, 0.006);
  // No integral stays no integral.
  const PidIdealGains p = omni::samplePeriodsToSeconds(PidIdealGains{2.0, kInf, 0.0}, 0.02);
  expectGains(p, 2.0, kInf, 0.0);
}

TEST(ZieglerNichols, SamplePeriodsToSecondsValidates) {
  expectInvalid([] { omni::samplePeriodsToSeconds(PidIdealGains{}, 0.0); }, "'sample_period_s'");
  expectInvalid([] { omni::samplePeriodsToSeconds(PidIdealGains{}, kInf); }, "'sample_period_s'");
  expectInvalid(
      [] {
        omni::samplePeriodsToSeconds(PidIdealGains{1.0, 0.0, 0.0}, 0.01);
      },
      "'ti_samples'");
  expectInvalid(
      [] {
        omni::samplePeriodsToSeconds(PidIdealGains{1.0, 1.0, -0.5}, 0.01);
      },
      "'td_samples'");
}

}  // namespace
