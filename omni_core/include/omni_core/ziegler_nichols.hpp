/// @file ziegler_nichols.hpp
/// @brief Ultimate-gain (closed-loop, "second") Ziegler-Nichols tuning rules.
///
/// The paper tunes its motor speed loops with this method (Sec. IV.A): raise
/// a pure proportional gain until the loop oscillates steadily, call that gain
/// Ku and the oscillation period Pu, then read Kp, Ti, Td off a table. The
/// rules here return gains for the ideal (ISA) form used by omni::Pid.
///
/// Ku and Pu can be measured either by that manual procedure (see
/// omni::SustainedOscillationAnalyser) or by relay feedback (see
/// omni::RelayAutotuner), which finds the same point of the Nyquist curve
/// without driving the loop to the edge of instability.
///
/// A consistency check on the paper's numbers: every PID rule below that
/// fixes Ti and Td from Pu alone also fixes the ratio Ti/Td (4 for the classic
/// rule, 8/3 for Pessen, 1.5 for the overshoot rules). The published
/// Kp = 5, Ti = 2.8, Td = 0.6 have Ti/Td = 4.67, so they are not a verbatim
/// table lookup; the paper itself says they come from Ziegler-Nichols *and*
/// trial and error. Nor does it say whether Ti and Td are in seconds or in
/// sample periods: samplePeriodsToSeconds() converts the latter.
#pragma once

#include <cmath>
#include <limits>

#include "omni_core/pid.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// Which row of the ultimate-gain table to use.
enum class ZieglerNicholsRule {
  kP,               ///< Kp = 0.5 Ku (no integral, no derivative)
  kPI,              ///< Kp = 0.45 Ku, Ti = Pu / 1.2
  kClassicPid,      ///< Kp = 0.6 Ku, Ti = Pu / 2, Td = Pu / 8 (the paper's method)
  kPessenIntegral,  ///< Kp = 0.7 Ku, Ti = Pu / 2.5, Td = 3 Pu / 20 (Pessen integral rule)
  kSomeOvershoot,   ///< Kp = 0.33 Ku, Ti = Pu / 2, Td = Pu / 3
  kNoOvershoot,     ///< Kp = 0.2 Ku, Ti = Pu / 2, Td = Pu / 3
};

/// Ideal-form gains from the ultimate gain `ku` [output/error] and the
/// ultimate period `pu_s` [s] by the chosen rule.
///
/// Both must be strictly positive and finite: Ku <= 0 would mean the loop
/// oscillates with no or reversed feedback, and Pu <= 0 is not a period.
/// (A reverse-acting plant is handled by negating the gain afterwards, not by
/// a negative Ku here.) Rules without integral action return ti_s = +inf,
/// rules without derivative action td_s = 0, as omni::PidIdealGains expects.
inline PidIdealGains zieglerNichols(ZieglerNicholsRule rule, double ku, double pu_s) {
  requirePositive("ku", ku);
  requireFinite("ku", ku);
  requirePositive("pu_s", pu_s);
  requireFinite("pu_s", pu_s);
  constexpr double kNoIntegral = std::numeric_limits<double>::infinity();
  switch (rule) {
    case ZieglerNicholsRule::kP:
      return PidIdealGains{0.5 * ku, kNoIntegral, 0.0};
    case ZieglerNicholsRule::kPI:
      return PidIdealGains{0.45 * ku, pu_s / 1.2, 0.0};
    case ZieglerNicholsRule::kClassicPid:
      return PidIdealGains{0.6 * ku, pu_s / 2.0, pu_s / 8.0};
    case ZieglerNicholsRule::kPessenIntegral:
      return PidIdealGains{0.7 * ku, pu_s / 2.5, 0.15 * pu_s};
    case ZieglerNicholsRule::kSomeOvershoot:
      return PidIdealGains{0.33 * ku, pu_s / 2.0, pu_s / 3.0};
    case ZieglerNicholsRule::kNoOvershoot:
      return PidIdealGains{0.2 * ku, pu_s / 2.0, pu_s / 3.0};
  }
  // Only reachable with an enum value cast from an out-of-range integer.
  failParameter("rule", "is not a ZieglerNicholsRule value");
}

/// Reinterprets Ti and Td given in sample periods as seconds.
///
/// Firmware PID loops often count time in ticks of their control period, so
/// a published "Ti = 2.8" may mean 2.8 samples. Multiplying by the sample
/// period `sample_period_s` gives the seconds omni::Pid expects. Kp is
/// unitless with respect to time and is unchanged; ti = +inf (no integral)
/// stays +inf. The inputs are validated like omni::Pid validates its gains.
inline PidIdealGains samplePeriodsToSeconds(const PidIdealGains& gains_in_samples,
                                            double sample_period_s) {
  requirePositive("sample_period_s", sample_period_s);
  requireFinite("sample_period_s", sample_period_s);
  requireInRange("ti_samples", gains_in_samples.ti_s, 0.0, Bound::kOpen,
                 std::numeric_limits<double>::infinity(), Bound::kClosed);
  requireNonNegative("td_samples", gains_in_samples.td_s);
  return PidIdealGains{gains_in_samples.kp, gains_in_samples.ti_s * sample_period_s,
                       gains_in_samples.td_s * sample_period_s};
}

}  // namespace omni
