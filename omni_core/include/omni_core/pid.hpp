/// @file pid.hpp
/// @brief Discrete PID controller in the ideal (ISA) form used by the paper.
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

#include <algorithm>
#include <cmath>
#include <limits>

#include "omni_core/validation.hpp"

namespace omni {

/// Ideal (ISA) form gains. ti_s = +inf disables the integral; td_s = 0 the derivative.
struct PidIdealGains {
  double kp = 1.0;                                          ///< proportional gain [output/error]
  double ti_s = std::numeric_limits<double>::infinity();    ///< integral time [s], (0, inf]
  double td_s = 0.0;                                        ///< derivative time [s], [0, inf)
};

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

enum class AntiWindup {
  kNone,              ///< integrate always (for tests and comparison only)
  kClamping,          ///< conditional integration while saturated
  kBackCalculation,   ///< integrator tracks the saturated output with time Tt
};

/// Full PID configuration. Validated by Pid's constructor.
struct PidConfig {
  PidIdealGains gains{};
  double derivative_filter_tau_s = 0.0;  ///< measurement filter for the D term [s], [0, inf)
  double output_min = -std::numeric_limits<double>::infinity();  ///< lower output limit
  double output_max = std::numeric_limits<double>::infinity();   ///< upper output limit
  AntiWindup anti_windup = AntiWindup::kClamping;
  double tracking_time_s = 0.0;  ///< Tt for back-calculation [s]; 0 picks sqrt(Ti*Td) or Ti
};

/// Discrete PID. update() is allocation-free and O(1).
class Pid {
 public:
  explicit Pid(const PidConfig& config) : cfg_(config) {
    requireInRange("kp", cfg_.gains.kp, -std::numeric_limits<double>::infinity(), Bound::kOpen,
                   std::numeric_limits<double>::infinity(), Bound::kOpen);
    requireInRange("ti_s", cfg_.gains.ti_s, 0.0, Bound::kOpen,
                   std::numeric_limits<double>::infinity(), Bound::kClosed);
    requireNonNegative("td_s", cfg_.gains.td_s);
    requireNonNegative("derivative_filter_tau_s", cfg_.derivative_filter_tau_s);
    if (std::isnan(cfg_.output_min) || std::isnan(cfg_.output_max) ||
        !(cfg_.output_min < cfg_.output_max)) {
      failParameter("output_min", "must be < output_max (got output_min = " +
                                      std::to_string(cfg_.output_min) +
                                      ", output_max = " + std::to_string(cfg_.output_max) + ")");
    }
    requireNonNegative("tracking_time_s", cfg_.tracking_time_s);
    if (cfg_.anti_windup == AntiWindup::kBackCalculation && cfg_.tracking_time_s == 0.0) {
      const bool has_i = !std::isinf(cfg_.gains.ti_s);
      cfg_.tracking_time_s = has_i ? (cfg_.gains.td_s > 0.0
                                          ? std::sqrt(cfg_.gains.ti_s * cfg_.gains.td_s)
                                          : cfg_.gains.ti_s)
                                   : 1.0;
    }
    const PidParallelGains p = toParallel(cfg_.gains);
    ki_ = p.ki;
    kd_ = p.kd;
    inv_tracking_time_ = cfg_.tracking_time_s > 0.0 ? 1.0 / cfg_.tracking_time_s : 0.0;
  }

  /// One control step. Returns the saturated output. dt_s <= 0 or non-finite
  /// input (or a set point and measurement whose difference overflows) leaves
  /// the state untouched and returns the last output.
  double update(double setpoint, double measurement, double dt_s) {
    const double error = setpoint - measurement;
    // One finiteness test covers both inputs: NaN or inf in either makes the
    // difference non-finite.
    if (!(dt_s > 0.0 && dt_s < std::numeric_limits<double>::infinity()) || !std::isfinite(error)) {
      ++rejected_updates_;
      return last_output_;
    }

    // Derivative on the filtered measurement (backward Euler low-pass). The
    // dt-dependent coefficients are cached: control loops run at a fixed dt.
    double derivative = 0.0;
    if (kd_ != 0.0) {
      if (initialized_) {
        if (dt_s != cached_dt_s_) {
          cached_dt_s_ = dt_s;
          alpha_ = cfg_.derivative_filter_tau_s / (cfg_.derivative_filter_tau_s + dt_s);
          inv_dt_ = 1.0 / dt_s;
        }
        const double filtered = alpha_ * filtered_measurement_ + (1.0 - alpha_) * measurement;
        derivative = (filtered - filtered_measurement_) * inv_dt_;
        filtered_measurement_ = filtered;
      } else {
        filtered_measurement_ = measurement;
      }
    }
    initialized_ = true;

    const double unsaturated = cfg_.gains.kp * error + integral_ - kd_ * derivative;
    const double output = std::clamp(unsaturated, cfg_.output_min, cfg_.output_max);

    // Integrator update after the output (forward Euler), with anti-windup.
    const double integral_step = ki_ * error * dt_s;
    switch (cfg_.anti_windup) {
      case AntiWindup::kNone:
        integral_ += integral_step;
        break;
      case AntiWindup::kClamping: {
        const bool pushing_up = unsaturated > cfg_.output_max && integral_step > 0.0;
        const bool pushing_down = unsaturated < cfg_.output_min && integral_step < 0.0;
        if (!pushing_up && !pushing_down) integral_ += integral_step;
        break;
      }
      case AntiWindup::kBackCalculation:
        // Without integral action there is no integrator to unwind; tracking
        // would turn the saturation excess into a permanent output offset.
        if (ki_ != 0.0) {
          integral_ += integral_step + (output - unsaturated) * dt_s * inv_tracking_time_;
        }
        break;
    }
    last_output_ = output;
    return output;
  }

  /// Clears all state (integral, derivative filter, last output).
  void reset() {
    integral_ = 0.0;
    filtered_measurement_ = 0.0;
    initialized_ = false;
    last_output_ = 0.0;
  }

  /// Bumpless reset: the next update with setpoint == measurement returns
  /// `output` (clamped to the limits), and no derivative kick follows.
  void reset(double measurement, double output) {
    last_output_ = std::clamp(output, cfg_.output_min, cfg_.output_max);
    integral_ = last_output_;
    filtered_measurement_ = measurement;
    initialized_ = true;
  }

  double integral() const { return integral_; }              ///< integral term, output units
  double lastOutput() const { return last_output_; }         ///< last returned output
  long rejectedUpdates() const { return rejected_updates_; } ///< updates ignored (bad dt/input)
  const PidConfig& config() const { return cfg_; }

 private:
  PidConfig cfg_;
  double ki_ = 0.0;
  double kd_ = 0.0;
  double inv_tracking_time_ = 0.0;
  double cached_dt_s_ = 0.0;  // dt of the cached coefficients below
  double alpha_ = 0.0;
  double inv_dt_ = 0.0;
  double integral_ = 0.0;
  double filtered_measurement_ = 0.0;
  bool initialized_ = false;
  double last_output_ = 0.0;
  long rejected_updates_ = 0;
};

}  // namespace omni
