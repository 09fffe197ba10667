/// @file basic_pid.hpp
/// @brief The project's discrete PID (ideal / ISA form), templated on the
///        scalar so that the microcontroller runs it in single precision
///        (the Cortex-M4F's FPU has no double unit) and the host in double.
///        No exceptions, no allocation, no Eigen: this header also compiles
///        with arm-none-eabi-g++ -fno-exceptions -fno-rtti (firmware/core).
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
///
/// Validation without exceptions: checkPidConfig() returns which parameter is
/// wrong (PidParam); omni::Pid (pid.hpp) turns that into the project's
/// exception with the value and range, the firmware into a refusal (ACK "bad
/// value") or a configuration fault.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace omni {

/// Ideal (ISA) form gains. ti_s = +inf disables the integral; td_s = 0 the derivative.
template <class T>
struct BasicPidIdealGains {
  T kp = T(1);                                  ///< proportional gain [output/error]
  T ti_s = std::numeric_limits<T>::infinity();  ///< integral time [s], (0, inf]
  T td_s = T(0);                                ///< derivative time [s], [0, inf)
};

enum class AntiWindup {
  kNone,             ///< integrate always (for tests and comparison only)
  kClamping,         ///< conditional integration while saturated
  kBackCalculation,  ///< integrator tracks the saturated output with time Tt
};

/// Full PID configuration, checked by checkPidConfig().
template <class T>
struct BasicPidConfig {
  BasicPidIdealGains<T> gains{};
  T derivative_filter_tau_s = T(0);  ///< measurement filter for the D term [s], [0, inf)
  T output_min = -std::numeric_limits<T>::infinity();  ///< lower output limit
  T output_max = std::numeric_limits<T>::infinity();   ///< upper output limit
  AntiWindup anti_windup = AntiWindup::kClamping;
  T tracking_time_s = T(0);  ///< Tt for back-calculation [s]; 0 picks sqrt(Ti*Td) or Ti
};

/// The parameter a check found wrong (kNone: all valid).
enum class PidParam { kNone, kKp, kTi, kTd, kDerivativeFilterTau, kOutputLimits, kTrackingTime };

/// Name of the parameter as the configuration files and messages spell it.
constexpr const char* pidParamName(PidParam p) {
  switch (p) {
    case PidParam::kNone:
      return "";
    case PidParam::kKp:
      return "kp";
    case PidParam::kTi:
      return "ti_s";
    case PidParam::kTd:
      return "td_s";
    case PidParam::kDerivativeFilterTau:
      return "derivative_filter_tau_s";
    case PidParam::kOutputLimits:
      return "output_min";
    case PidParam::kTrackingTime:
      return "tracking_time_s";
  }
  return "";
}

/// Gains: kp finite, ti_s in (0, inf], td_s in [0, inf).
template <class T>
constexpr PidParam checkPidGains(const BasicPidIdealGains<T>& g) {
  if (!std::isfinite(g.kp)) return PidParam::kKp;
  if (!(g.ti_s > T(0))) return PidParam::kTi;  // NaN fails too; +inf allowed
  if (!(g.td_s >= T(0)) || !std::isfinite(g.td_s)) return PidParam::kTd;
  return PidParam::kNone;
}

template <class T>
constexpr PidParam checkPidConfig(const BasicPidConfig<T>& c) {
  const PidParam g = checkPidGains(c.gains);
  if (g != PidParam::kNone) return g;
  if (!(c.derivative_filter_tau_s >= T(0)) || !std::isfinite(c.derivative_filter_tau_s))
    return PidParam::kDerivativeFilterTau;
  if (std::isnan(c.output_min) || std::isnan(c.output_max) || !(c.output_min < c.output_max))
    return PidParam::kOutputLimits;
  if (!(c.tracking_time_s >= T(0)) || !std::isfinite(c.tracking_time_s))
    return PidParam::kTrackingTime;
  return PidParam::kNone;
}

/// Discrete PID. update() is allocation-free and O(1). The configuration must
/// pass checkPidConfig() (a precondition: omni::Pid enforces it by throwing,
/// the firmware by refusing to start the loops).
template <class T>
class BasicPid {
 public:
  using Config = BasicPidConfig<T>;
  using Gains = BasicPidIdealGains<T>;

  explicit BasicPid(const Config& config)
      : cfg_(config), configured_tracking_time_s_(config.tracking_time_s) {
    applyGains();
  }

  /// Replaces the gains of a running loop without rebuilding it (SET_GAINS).
  /// Invalid gains are refused (returned, nothing changes); valid ones take
  /// effect at the next update, with the integral and filter state kept.
  PidParam setGains(const Gains& gains) {
    const PidParam bad = checkPidGains(gains);
    if (bad != PidParam::kNone) return bad;
    cfg_.gains = gains;
    cfg_.tracking_time_s = configured_tracking_time_s_;  // a default Tt follows the new gains
    applyGains();
    return PidParam::kNone;
  }

  /// One control step. Returns the saturated output. dt_s <= 0 or non-finite
  /// input (or a set point and measurement whose difference overflows) leaves
  /// the state untouched and returns the last output.
  T update(T setpoint, T measurement, T dt_s) {
    const T error = setpoint - measurement;
    // One finiteness test covers both inputs: NaN or inf in either makes the
    // difference non-finite.
    if (!(dt_s > T(0) && dt_s < std::numeric_limits<T>::infinity()) || !std::isfinite(error)) {
      ++rejected_updates_;
      return last_output_;
    }

    // Derivative on the filtered measurement (backward Euler low-pass). The
    // dt-dependent coefficients are cached: control loops run at a fixed dt.
    T derivative = T(0);
    if (kd_ != T(0)) {
      if (initialized_) {
        if (dt_s != cached_dt_s_) {
          cached_dt_s_ = dt_s;
          alpha_ = cfg_.derivative_filter_tau_s / (cfg_.derivative_filter_tau_s + dt_s);
          inv_dt_ = T(1) / dt_s;
        }
        const T filtered = alpha_ * filtered_measurement_ + (T(1) - alpha_) * measurement;
        derivative = (filtered - filtered_measurement_) * inv_dt_;
        filtered_measurement_ = filtered;
      } else {
        filtered_measurement_ = measurement;
      }
    }
    initialized_ = true;

    const T unsaturated = cfg_.gains.kp * error + integral_ - kd_ * derivative;
    const T output = std::clamp(unsaturated, cfg_.output_min, cfg_.output_max);

    // Integrator update after the output (forward Euler), with anti-windup.
    const T integral_step = ki_ * error * dt_s;
    switch (cfg_.anti_windup) {
      case AntiWindup::kNone:
        integral_ += integral_step;
        break;
      case AntiWindup::kClamping: {
        const bool pushing_up = unsaturated > cfg_.output_max && integral_step > T(0);
        const bool pushing_down = unsaturated < cfg_.output_min && integral_step < T(0);
        if (!pushing_up && !pushing_down) integral_ += integral_step;
        break;
      }
      case AntiWindup::kBackCalculation:
        // Without integral action there is no integrator to unwind; tracking
        // would turn the saturation excess into a permanent output offset.
        if (ki_ != T(0)) {
          integral_ += integral_step + (output - unsaturated) * dt_s * inv_tracking_time_;
        }
        break;
    }
    last_output_ = output;
    return output;
  }

  /// Clears all state (integral, derivative filter, last output).
  void reset() {
    integral_ = T(0);
    filtered_measurement_ = T(0);
    initialized_ = false;
    last_output_ = T(0);
  }

  /// Bumpless reset: the next update with setpoint == measurement returns
  /// `output` (clamped to the limits), and no derivative kick follows.
  void reset(T measurement, T output) {
    last_output_ = std::clamp(output, cfg_.output_min, cfg_.output_max);
    integral_ = last_output_;
    filtered_measurement_ = measurement;
    initialized_ = true;
  }

  T integral() const { return integral_; }                    ///< integral term, output units
  T lastOutput() const { return last_output_; }               ///< last returned output
  long rejectedUpdates() const { return rejected_updates_; }  ///< updates ignored (bad dt/input)
  const Config& config() const { return cfg_; }

 private:
  /// Derives the parallel coefficients (ki = Kp/Ti, kd = Kp*Td) and the
  /// default tracking time from the ideal gains.
  void applyGains() {
    if (cfg_.anti_windup == AntiWindup::kBackCalculation && cfg_.tracking_time_s == T(0)) {
      const bool has_i = !std::isinf(cfg_.gains.ti_s);
      cfg_.tracking_time_s =
          has_i ? (cfg_.gains.td_s > T(0) ? std::sqrt(cfg_.gains.ti_s * cfg_.gains.td_s)
                                          : cfg_.gains.ti_s)
                : T(1);
    }
    ki_ = std::isinf(cfg_.gains.ti_s) ? T(0) : cfg_.gains.kp / cfg_.gains.ti_s;
    kd_ = cfg_.gains.kp * cfg_.gains.td_s;
    inv_tracking_time_ = cfg_.tracking_time_s > T(0) ? T(1) / cfg_.tracking_time_s : T(0);
  }

  Config cfg_;
  T configured_tracking_time_s_ = T(0);  // as given (0 = derived from the gains)
  T ki_ = T(0);
  T kd_ = T(0);
  T inv_tracking_time_ = T(0);
  T cached_dt_s_ = T(0);  // dt of the cached coefficients below
  T alpha_ = T(0);
  T inv_dt_ = T(0);
  T integral_ = T(0);
  T filtered_measurement_ = T(0);
  bool initialized_ = false;
  T last_output_ = T(0);
  long rejected_updates_ = 0;
};

}  // namespace omni
