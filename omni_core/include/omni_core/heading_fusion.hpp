/// @file heading_fusion.hpp
/// @brief Heading fusion: a complementary filter on the circle and a
///        stationary z-gyro bias estimator. (The paper's fixed 0.5/0.5 blend
///        of eq. (17) is in paper/heading_blend.hpp.)
///
/// All headings are ENU yaw in radians, CCW positive (REP-103), wrapped to
/// [-pi, pi). Nothing here allocates; every update is O(1).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>

#include "omni_core/angles.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// Parameters of ComplementaryHeadingFilter.
struct ComplementaryHeadingConfig {
  /// Crossover time constant tau [s], (0, inf). Content of the absolute
  /// heading slower than about 1/(2 pi tau) Hz wins; faster content comes
  /// from the integrated rate.
  double tau_s = 1.0;
  /// Heading before the first reset() [rad], finite.
  double initial_yaw_rad = 0.0;
};

/// First-order complementary heading filter on the circle (replaces the fixed
/// 0.5/0.5 blend of eq. (17), docs/departures.md).
///
/// Why: the integrated rate (encoder heading eq. (15)-(16), or the gyro) is
/// smooth and precise short-term but drifts; the absolute heading
/// (magnetometer eq. (11), IMU yaw) does not drift but is noisy and disturbed.
/// Each step:
///   predicted = yaw + delta
///   alpha     = tau / (tau + dt)
///   yaw       = wrap(predicted + (1 - alpha) * angleDifference(abs, predicted))
/// which is the backward-Euler discretisation of
///   yaw' = rate + (abs - yaw) / tau,
/// i.e. yaw = HighPass(integrated rate) + LowPass(abs) with the same tau.
/// Without a correction the error decays by alpha per step, so after
/// t = n dt it is (1 + dt/tau)^(-t/dt) -> exp(-t/tau) as dt -> 0. A constant
/// rate bias b [rad/s] leaves a steady-state error of exactly b * tau.
/// The correction uses the shortest signed arc, so headings on either side
/// of +-180 deg blend without a jump.
class ComplementaryHeadingFilter {
 public:
  explicit ComplementaryHeadingFilter(const ComplementaryHeadingConfig& config) : cfg_(config) {
    requirePositive("tau_s", cfg_.tau_s);  // (0, inf): also rejects inf and NaN
    requireFinite("initial_yaw_rad", cfg_.initial_yaw_rad);
    yaw_rad_ = wrapToPi(cfg_.initial_yaw_rad);
  }

  /// Shorthand for a filter with time constant tau_s starting at yaw 0.
  explicit ComplementaryHeadingFilter(double tau_s)
      : ComplementaryHeadingFilter(ComplementaryHeadingConfig{tau_s, 0.0}) {}

  /// Weight kept on the prediction for a step of dt_s: tau / (tau + dt).
  double alpha(double dt_s) const { return cfg_.tau_s / (cfg_.tau_s + dt_s); }

  /// One step.
  /// @param delta_yaw_rad     heading increment since the last step from the
  ///                          integrated rate (encoder or gyro) [rad]
  /// @param dt_s              step length [s]; only used for the correction
  /// @param absolute_yaw_rad  absolute heading at the end of the step [rad],
  ///                          any wrapping, or nullopt if none this step
  /// @return the fused heading in [-pi, pi)
  ///
  /// Run-time guards (no throw): a non-finite delta rejects the whole step;
  /// a non-finite absolute heading, or dt_s non-finite or < 0, still applies
  /// the delta (it is real motion) but skips the correction. Each is counted
  /// in rejectedInputs().
  double step(double delta_yaw_rad, double dt_s,
              std::optional<double> absolute_yaw_rad = std::nullopt) {
    if (!std::isfinite(delta_yaw_rad)) {
      ++rejected_inputs_;
      return yaw_rad_;
    }
    const double predicted = yaw_rad_ + delta_yaw_rad;
    if (!absolute_yaw_rad.has_value()) {
      yaw_rad_ = wrapToPi(predicted);
      return yaw_rad_;
    }
    if (!std::isfinite(*absolute_yaw_rad) || !std::isfinite(dt_s) || dt_s < 0.0) {
      ++rejected_inputs_;
      yaw_rad_ = wrapToPi(predicted);
      return yaw_rad_;
    }
    if (dt_s != cached_dt_s_) {  // loops run at a fixed dt: divide once
      cached_dt_s_ = dt_s;
      cached_gain_ = dt_s / (cfg_.tau_s + dt_s);  // = 1 - alpha, in [0, 1)
    }
    const double gain = cached_gain_;
    yaw_rad_ = wrapToPi(predicted + gain * angleDifference(*absolute_yaw_rad, predicted));
    return yaw_rad_;
  }

  /// Sets the heading (e.g. to the first absolute reading). Non-finite input
  /// is ignored and counted.
  void reset(double yaw_rad) {
    if (!std::isfinite(yaw_rad)) {
      ++rejected_inputs_;
      return;
    }
    yaw_rad_ = wrapToPi(yaw_rad);
  }

  double yaw_rad() const { return yaw_rad_; }
  double tau_s() const { return cfg_.tau_s; }
  std::size_t rejectedInputs() const { return rejected_inputs_; }

 private:
  double cached_dt_s_ = 0.0;
  double cached_gain_ = 0.0;
  ComplementaryHeadingConfig cfg_;
  double yaw_rad_ = 0.0;
  std::size_t rejected_inputs_ = 0;
};

/// Parameters of GyroBiasEstimator.
struct GyroBiasConfig {
  /// Time constant of the exponential average [s], (0, inf). Longer averages
  /// more noise away but follows temperature drift more slowly.
  double tau_s = 10.0;
  /// Time the robot must have been stationary before samples are used [s],
  /// [0, inf). Lets motor braking, vibration and the body's last rotation
  /// die out after the wheels stop.
  double settle_time_s = 1.0;
  /// Time constant of the bias tracking while the robot moves [s], (0, inf];
  /// inf (the default) learns the bias at standstill only. See
  /// GyroBiasEstimator::trackMoving.
  double moving_tau_s = std::numeric_limits<double>::infinity();
  /// Largest yaw rate at which the moving bias is tracked [rad/s], (0, inf):
  /// a reference rate with a scale error e carries e * rate into the bias.
  double moving_max_rate_rad_s = 0.02;
};

/// Bias estimate and whether it can be trusted.
struct GyroBias {
  double bias_rad_s = 0.0;  ///< estimated z-gyro zero-rate output [rad/s]
  /// True once at least tau_s of settled stationary data has been averaged.
  bool valid = false;
};

/// z-gyro bias from stationary periods.
///
/// Why: the integrated gyro rate feeds ComplementaryHeadingFilter, where a
/// rate bias b becomes a steady heading error b * tau and, without an absolute
/// heading, a drift b * t. While the robot stands still (the caller decides,
/// e.g. zero encoder motion) the true yaw rate is zero, so the gyro reads its
/// bias plus noise.
///
/// A sample of length dt is averaged only if the robot had already been
/// stationary for settle_time_s when the sample began. The average is
/// exponential with time constant tau_s, w = dt / (tau + dt); until tau_s of
/// data has been seen it is a plain running mean (w = dt / T_averaged), so the
/// start-up value is not pulled towards the initial 0. While moving nothing
/// is forgotten: the estimate, its validity and the averaged time are kept,
/// and only the settle timer restarts.
class GyroBiasEstimator {
 public:
  explicit GyroBiasEstimator(const GyroBiasConfig& config) : cfg_(config) {
    requirePositive("tau_s", cfg_.tau_s);                     // (0, inf): also rejects inf and NaN
    requireNonNegative("settle_time_s", cfg_.settle_time_s);  // [0, inf)
    requireInRange("moving_tau_s", cfg_.moving_tau_s, 0.0, Bound::kOpen,
                   std::numeric_limits<double>::infinity(), Bound::kClosed);
    requirePositive("moving_max_rate_rad_s", cfg_.moving_max_rate_rad_s);
  }

  /// Feeds one gyro sample.
  /// @param gyro_z_rad_s  raw z rate (FLU, CCW positive) [rad/s]
  /// @param stationary    true if the robot did not move during this sample
  /// @param dt_s          sample length [s], > 0
  /// Non-finite rate or dt, or dt <= 0: the sample is ignored and counted;
  /// a rejected sample does not restart the settle timer.
  GyroBias update(double gyro_z_rad_s, bool stationary, double dt_s) {
    if (!std::isfinite(gyro_z_rad_s) || !std::isfinite(dt_s) || !(dt_s > 0.0)) {
      ++rejected_samples_;
      return bias();
    }
    if (!stationary) {
      stationary_time_s_ = 0.0;
      return bias();
    }
    const bool settled = stationary_time_s_ >= cfg_.settle_time_s;
    stationary_time_s_ += dt_s;
    if (!settled) return bias();
    averaged_time_s_ += dt_s;
    const double weight = dt_s / std::min(averaged_time_s_, cfg_.tau_s + dt_s);
    bias_rad_s_ += weight * (gyro_z_rad_s - bias_rad_s_);
    return bias();
  }

  /// Tracks the bias while the robot moves, against a reference yaw rate
  /// that does not drift with time (the followers': their error grows with
  /// distance, not time). Why: the bias walks (MPU-9250: about 5e-5
  /// rad/s/sqrt(s), docs/simulator.md), and a standstill estimate of a few
  /// seconds leaves 1e-4 rad/s, so a slow route that stays in motion for a
  /// minute drifts by a degree on the gyro alone. The reference is averaged
  /// over moving_tau_s (its count quantisation and slip average out), and
  /// only while the gyro says the robot turns slower than
  /// moving_max_rate_rad_s (the gate is on the gyro, so the followers' own
  /// noise does not select the samples). Off while moving_tau_s is inf, or
  /// until the standstill estimate is valid.
  /// @param gyro_z_rad_s          raw z rate [rad/s]
  /// @param reference_raw_rad_s   the reference yaw rate in the gyro's units
  ///                              (times the gyro's scale factor) [rad/s]
  /// @param dt_s                  sample length [s]
  void trackMoving(double gyro_z_rad_s, double reference_raw_rad_s, double dt_s) {
    if (std::isinf(cfg_.moving_tau_s) || averaged_time_s_ < cfg_.tau_s) return;
    if (!std::isfinite(gyro_z_rad_s) || !std::isfinite(reference_raw_rad_s) ||
        !std::isfinite(dt_s) || !(dt_s > 0.0))
      return;
    if (!(std::abs(gyro_z_rad_s - bias_rad_s_) <= cfg_.moving_max_rate_rad_s)) return;
    const double weight = dt_s / (cfg_.moving_tau_s + dt_s);
    bias_rad_s_ += weight * ((gyro_z_rad_s - reference_raw_rad_s) - bias_rad_s_);
    ++moving_updates_;
  }

  GyroBias bias() const { return GyroBias{bias_rad_s_, averaged_time_s_ >= cfg_.tau_s}; }
  /// Samples taken by trackMoving since construction.
  std::size_t movingUpdates() const { return moving_updates_; }

  /// Rate with the bias removed if the estimate is valid, else unchanged.
  double corrected(double gyro_z_rad_s) const {
    return averaged_time_s_ >= cfg_.tau_s ? gyro_z_rad_s - bias_rad_s_ : gyro_z_rad_s;
  }

  /// Forgets the estimate (e.g. after a sensor restart).
  void reset() {
    bias_rad_s_ = 0.0;
    averaged_time_s_ = 0.0;
    stationary_time_s_ = 0.0;
  }

  double stationaryTime_s() const { return stationary_time_s_; }
  double averagedTime_s() const { return averaged_time_s_; }
  std::size_t rejectedSamples() const { return rejected_samples_; }

 private:
  GyroBiasConfig cfg_;
  double bias_rad_s_ = 0.0;
  double stationary_time_s_ = 0.0;
  double averaged_time_s_ = 0.0;
  std::size_t rejected_samples_ = 0;
  std::size_t moving_updates_ = 0;
};

}  // namespace omni
