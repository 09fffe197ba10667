/// @file pid.hpp
/// @brief Discrete PID controller in the ideal (ISA) form used by the paper:
///        the double-precision omni::Pid of the host, which validates its
///        configuration by throwing. The algorithm is omni::BasicPid
///        (basic_pid.hpp), shared with the firmware's float build.
///
/// u = Kp * ( e + (1/Ti) * integral(e) dt - Td * d(y_f)/dt )
///
/// - The paper quotes Kp = 5, Ti = 2.8, Td = 0.6 (Sec. IV.A) in this form; it
///   does not say whether Ti and Td are in seconds or sample periods. Here they
///   are always in seconds.
/// - The derivative acts on the (filtered) measurement y_f, not on the error,
///   so set point steps do not kick the output ("derivative on measurement").
///   The filter is first order with time constant `derivative_filter_tau_s`,
///   discretised with backward Euler.
/// - The integral uses forward Euler, applied after the output is computed.
/// - Anti-windup: kClamping stops integrating while the output is saturated
///   and the error would drive it further into saturation (conditional
///   integration); kBackCalculation feeds (u_sat - u) / Tt back into the
///   integrator (Astrom & Hagglund, tracking time Tt).
/// - Bumpless reset: reset(measurement, output) preloads the state so that the
///   next output equals `output` for zero error.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "omni_core/basic_pid.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// Ideal (ISA) form gains. ti_s = +inf disables the integral; td_s = 0 the derivative.
using PidIdealGains = BasicPidIdealGains<double>;

/// Parallel form gains: u = kp e + ki integral(e) + kd de/dt.
struct PidParallelGains {
  double kp = 1.0;  ///< [output/error]
  double ki = 0.0;  ///< [output/(error*s)]
  double kd = 0.0;  ///< [output*s/error]
};

/// Ideal -> parallel: ki = Kp/Ti, kd = Kp*Td.
inline PidParallelGains toParallel(const PidIdealGains& g) {
  return PidParallelGains{g.kp, std::isinf(g.ti_s) ? 0.0 : g.kp / g.ti_s, g.kp * g.td_s};
}

/// Parallel -> ideal. Requires kp != 0 (the ideal form cannot express kp = 0).
inline PidIdealGains toIdeal(const PidParallelGains& g) {
  if (g.kp == 0.0) failParameter("kp", "= 0 cannot be expressed in the ideal form (Ti = Kp/Ki)");
  return PidIdealGains{g.kp, g.ki == 0.0 ? std::numeric_limits<double>::infinity() : g.kp / g.ki,
                       g.kd / g.kp};
}

/// Full PID configuration. Validated by Pid's constructor.
using PidConfig = BasicPidConfig<double>;

/// Discrete PID in double precision. The constructor throws
/// std::invalid_argument naming the parameter, its value and the allowed
/// range; update() is allocation-free and O(1).
class Pid : public BasicPid<double> {
 public:
  explicit Pid(const PidConfig& config) : BasicPid<double>(validated(config)) {}

 private:
  static const PidConfig& validated(const PidConfig& c) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    switch (checkPidConfig(c)) {
      case PidParam::kNone:
        break;
      case PidParam::kKp:
        requireInRange("kp", c.gains.kp, -kInf, Bound::kOpen, kInf, Bound::kOpen);
        break;
      case PidParam::kTi:
        requireInRange("ti_s", c.gains.ti_s, 0.0, Bound::kOpen, kInf, Bound::kClosed);
        break;
      case PidParam::kTd:
        requireNonNegative("td_s", c.gains.td_s);
        break;
      case PidParam::kDerivativeFilterTau:
        requireNonNegative("derivative_filter_tau_s", c.derivative_filter_tau_s);
        break;
      case PidParam::kOutputLimits:
        failParameter("output_min",
                      "must be < output_max (got output_min = " + std::to_string(c.output_min) +
                          ", output_max = " + std::to_string(c.output_max) + ")");
      case PidParam::kTrackingTime:
        requireNonNegative("tracking_time_s", c.tracking_time_s);
        break;
    }
    return c;
  }
};

}  // namespace omni
