/// @file relay_autotune.hpp
/// @brief Estimating the ultimate gain Ku and period Pu for Ziegler-Nichols
///        tuning: relay feedback (Astrom-Hagglund) and an analyser for the
///        classic "raise Kp until it oscillates" procedure the paper uses.
///
/// The paper (Sec. IV.A) finds Ku by raising a proportional gain until the
/// motor speed oscillates steadily. That drives the loop to the edge of
/// instability and the "steady" judgement is made by eye.
/// SustainedOscillationAnalyser makes that judgement numeric: it reports the
/// oscillation period and the ratio of successive swings, which is 1 exactly
/// at Ku, below 1 for a smaller gain and above 1 for a larger one.
///
/// RelayAutotuner replaces the procedure by a relay in the loop. With an
/// ideal relay of amplitude d, a loop whose plant has at least 180 degrees of
/// phase lag settles into a limit cycle at (approximately) the phase
/// crossover frequency w_u. The describing function of the relay, 4 d / (pi a)
/// for an oscillation of amplitude a at its input, plays the part of the
/// loop gain that just sustains the oscillation, so Ku ~ 4 d / (pi a) and
/// Pu ~ the limit-cycle period. The approximation neglects the higher
/// harmonics of the relay's square wave; for a low-pass plant they are
/// attenuated and the error is a few percent.
///
/// Both classes are O(1) per sample and keep their history in fixed-size
/// std::array ring buffers: no allocation after construction.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "omni_core/angles.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// Configuration of RelayAutotuner. Validated by its constructor.
struct RelayAutotuneConfig {
  /// Relay amplitude d [output units], (0, inf). The output switches between
  /// output_bias + d and output_bias - d. Larger d gives a larger, less
  /// noise-sensitive oscillation at the price of a larger disturbance.
  double relay_amplitude = 1.0;
  /// Output bias [output units], finite. Should be the output that holds the
  /// process at the set point; otherwise the oscillation is asymmetric and
  /// the describing-function estimate degrades.
  double output_bias = 0.0;
  /// Hysteresis h [process units], [0, inf): the error must pass +h (or -h)
  /// before the relay switches, so measurement noise smaller than h cannot
  /// chatter the relay. A hysteretic relay makes the loop oscillate where the
  /// plant's phase lag is 180 deg - asin(h/a) rather than 180 deg, i.e. below
  /// w_u, so Pu comes out long and Ku low, by amounts proportional to h/a
  /// that depend on the plant (for K/(tau s + 1)^3: Pu +0.77 h/a,
  /// Ku -1.7 h/a). Keep h small compared with the expected amplitude a.
  double hysteresis = 0.0;
  /// Number of full cycles averaged into the result, [1, kMaxCycles].
  int cycles_to_average = 4;
  /// Full cycles discarded before averaging starts, [0, 16]. The first cycle
  /// after switching the relay in starts from an arbitrary state and is not
  /// yet the limit cycle.
  int transient_cycles = 1;
  /// Largest relative spread, (max - min) / mean, of the averaged cycles'
  /// periods and amplitudes for done() to report convergence, (0, inf]; inf
  /// disables the check. A relay switched in near the set point can start
  /// with a small, fast oscillation that takes several cycles to grow into
  /// the limit cycle; this keeps such a start-up out of the result.
  double settle_tolerance = 0.02;
};

/// Result of a relay experiment.
struct RelayAutotuneResult {
  double ku = 0.0;                ///< ultimate gain estimate 4 d / (pi a) [output/process unit]
  double pu_s = 0.0;              ///< ultimate period estimate [s]
  int cycles = 0;                 ///< full cycles averaged into ku and pu_s
  double amplitude = 0.0;         ///< a: half the peak-to-peak of the measurement [process units]
  double period_spread = 0.0;     ///< (max - min) / mean of the averaged periods
  double amplitude_spread = 0.0;  ///< (max - min) / mean of the averaged amplitudes
};

/// Relay-feedback estimator of Ku and Pu.
///
/// Call update() once per control period instead of the PID controller and
/// send its return value to the actuator. The error e = setpoint - measurement
/// drives the relay (direct acting: e > +h switches it high, e < -h low). A
/// full cycle runs from one low-to-high switch to the next; its period is
/// measured between the interpolated instants at which e crossed +h, and its
/// amplitude is half the measurement's peak-to-peak within the cycle. The
/// first `transient_cycles` cycles are skipped, and the result averages the
/// most recent `cycles_to_average` cycles. done() turns true once that many
/// cycles have been measured and agree within `settle_tolerance`; the relay
/// keeps running (and the average keeps
/// following the latest cycles) until the caller stops calling update().
/// The set point must stay constant during the experiment.
///
/// Measurement noise matters twice: it can chatter the relay (choose the
/// hysteresis above the noise amplitude), and peak picking on noisy samples
/// overestimates a by up to the noise amplitude, so Ku comes out low by about
/// noise/a. Filter the measurement, or raise d, if that is not small.
class RelayAutotuner {
 public:
  /// Capacity of the cycle ring buffer.
  static constexpr int kMaxCycles = 32;

  explicit RelayAutotuner(const RelayAutotuneConfig& config) : cfg_(config) {
    requirePositive("relay_amplitude", cfg_.relay_amplitude);
    requireFinite("relay_amplitude", cfg_.relay_amplitude);
    requireFinite("output_bias", cfg_.output_bias);
    requireNonNegative("hysteresis", cfg_.hysteresis);
    requireInRange("cycles_to_average", cfg_.cycles_to_average, 1.0, Bound::kClosed,
                   static_cast<double>(kMaxCycles), Bound::kClosed);
    requireInRange("transient_cycles", cfg_.transient_cycles, 0.0, Bound::kClosed, 16.0,
                   Bound::kClosed);
    requireInRange("settle_tolerance", cfg_.settle_tolerance, 0.0, Bound::kOpen,
                   std::numeric_limits<double>::infinity(), Bound::kClosed);
    reset();
  }

  /// One sample. Returns the relay output (output_bias +- relay_amplitude).
  /// dt_s <= 0 or non-finite input leaves the state untouched, is counted in
  /// rejectedUpdates() and returns the previous output.
  double update(double setpoint, double measurement, double dt_s) {
    if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !std::isfinite(setpoint) ||
        !std::isfinite(measurement)) {
      ++rejected_updates_;
      return last_output_;
    }
    const double error = setpoint - measurement;
    const double h = cfg_.hysteresis;
    if (!started_) {
      // The first sample only picks the relay's initial side; dt_s of this
      // call is the time before the experiment and is not counted.
      started_ = true;
      relay_high_ = error >= 0.0;
    } else {
      const double t_prev_s = elapsed_s_;
      elapsed_s_ += dt_s;
      cycle_max_ = std::max(cycle_max_, measurement);
      cycle_min_ = std::min(cycle_min_, measurement);
      if (!relay_high_ && error > h) {
        // e crossed +h upwards between the previous sample and this one
        // (prev_error_ <= h < error, so the fraction lies in [0, 1)).
        const double fraction = (h - prev_error_) / (error - prev_error_);
        relay_high_ = true;
        closeCycle(t_prev_s + fraction * dt_s, measurement);
      } else if (relay_high_ && error < -h) {
        relay_high_ = false;
      }
    }
    prev_error_ = error;
    last_output_ = cfg_.output_bias + (relay_high_ ? cfg_.relay_amplitude : -cfg_.relay_amplitude);
    return last_output_;
  }

  /// True once cycles_to_average cycles (after the transient) were measured
  /// and their periods and amplitudes agree within settle_tolerance.
  bool done() const {
    if (measured_cycles_ < cfg_.cycles_to_average) return false;
    const RelayAutotuneResult r = result();
    return r.period_spread <= cfg_.settle_tolerance && r.amplitude_spread <= cfg_.settle_tolerance;
  }

  /// Estimate over the most recent min(measured, cycles_to_average) cycles.
  /// All fields are zero before the first cycle has been measured.
  RelayAutotuneResult result() const {
    RelayAutotuneResult r;
    const int n = std::min(measured_cycles_, cfg_.cycles_to_average);
    if (n == 0) return r;
    double period_sum_s = 0.0;
    double amplitude_sum = 0.0;
    double period_min_s = periods_s_[0];
    double period_max_s = periods_s_[0];
    double amplitude_min = amplitudes_[0];
    double amplitude_max = amplitudes_[0];
    for (int i = 0; i < n; ++i) {
      const double period_s = periods_s_[static_cast<std::size_t>(i)];
      const double amplitude = amplitudes_[static_cast<std::size_t>(i)];
      period_sum_s += period_s;
      amplitude_sum += amplitude;
      period_min_s = std::min(period_min_s, period_s);
      period_max_s = std::max(period_max_s, period_s);
      amplitude_min = std::min(amplitude_min, amplitude);
      amplitude_max = std::max(amplitude_max, amplitude);
    }
    r.cycles = n;
    r.pu_s = period_sum_s / n;
    r.amplitude = amplitude_sum / n;
    // Periods are > 0 by construction (strictly increasing crossing times).
    r.period_spread = (period_max_s - period_min_s) / r.pu_s;
    r.amplitude_spread = r.amplitude > 0.0 ? (amplitude_max - amplitude_min) / r.amplitude
                                           : std::numeric_limits<double>::infinity();
    // a > 0 for any real oscillation; guard the division for a degenerate
    // (flat) measurement anyway.
    r.ku = r.amplitude > 0.0 ? 4.0 * cfg_.relay_amplitude / (kPi * r.amplitude) : 0.0;
    return r;
  }

  /// Full cycles completed so far, including the skipped transient ones.
  int completedCycles() const { return completed_cycles_; }
  /// Time since the first accepted sample [s].
  double elapsed_s() const { return elapsed_s_; }
  /// Output of the last accepted update (output_bias before the first).
  double lastOutput() const { return last_output_; }
  /// Updates ignored because of dt_s <= 0 or non-finite input.
  long rejectedUpdates() const { return rejected_updates_; }
  const RelayAutotuneConfig& config() const { return cfg_; }

  /// Restarts the experiment (keeps the configuration and the rejected count).
  void reset() {
    started_ = false;
    relay_high_ = true;
    prev_error_ = 0.0;
    elapsed_s_ = 0.0;
    have_edge_ = false;
    last_edge_s_ = 0.0;
    cycle_max_ = 0.0;
    cycle_min_ = 0.0;
    completed_cycles_ = 0;
    measured_cycles_ = 0;
    next_slot_ = 0;
    periods_s_.fill(0.0);
    amplitudes_.fill(0.0);
    last_output_ = cfg_.output_bias;
  }

 private:
  // A low-to-high switch at time edge_s: closes the cycle that began at the
  // previous such switch and starts a new one.
  void closeCycle(double edge_s, double measurement) {
    if (have_edge_) {
      ++completed_cycles_;
      if (completed_cycles_ > cfg_.transient_cycles) {
        const auto slot = static_cast<std::size_t>(next_slot_);
        periods_s_[slot] = edge_s - last_edge_s_;
        amplitudes_[slot] = 0.5 * (cycle_max_ - cycle_min_);
        next_slot_ = (next_slot_ + 1) % cfg_.cycles_to_average;
        measured_cycles_ = std::min(measured_cycles_ + 1, kMaxCycles);
      }
    }
    have_edge_ = true;
    last_edge_s_ = edge_s;
    cycle_max_ = measurement;
    cycle_min_ = measurement;
  }

  RelayAutotuneConfig cfg_;
  bool started_ = false;
  bool relay_high_ = true;
  double prev_error_ = 0.0;
  double elapsed_s_ = 0.0;
  bool have_edge_ = false;
  double last_edge_s_ = 0.0;
  double cycle_max_ = 0.0;
  double cycle_min_ = 0.0;
  int completed_cycles_ = 0;
  int measured_cycles_ = 0;  // saturates at kMaxCycles; only compared with <= kMaxCycles
  int next_slot_ = 0;
  std::array<double, kMaxCycles> periods_s_{};
  std::array<double, kMaxCycles> amplitudes_{};
  double last_output_ = 0.0;
  long rejected_updates_ = 0;
};

/// Analyser for the classic ultimate-gain procedure: fed one signal (the
/// measurement or the error of a P-controlled loop), it finds the signal's
/// local extrema and reports
/// - period_s(): time between the latest extremum and the previous one of
///   the same kind (maximum to maximum or minimum to minimum), and
/// - amplitudeRatio(): latest swing divided by the swing one period earlier,
///   a swing being the absolute difference between two consecutive extrema.
///
/// Swings rather than peak heights are used because the oscillation of a
/// P-controlled loop is centred on its steady-state offset, which is not the
/// set point and is not known to the analyser. For a damped sinusoid
/// c + A exp(-sigma t) cos(w t + phi) the extrema are exactly pi/w apart and
/// the ratio is exp(-sigma 2 pi / w) whatever c is: 1 for a sustained
/// oscillation (Kp = Ku), < 1 below Ku, > 1 above.
///
/// A reversal is accepted as an extremum only once the signal has moved back
/// by more than `noise_band` from it, so noise smaller than the band does not
/// create false extrema. Extremum times are sample times, so the period's
/// resolution is one sample period.
class SustainedOscillationAnalyser {
 public:
  /// `noise_band` [signal units], [0, inf).
  explicit SustainedOscillationAnalyser(double noise_band = 0.0) : noise_band_(noise_band) {
    requireNonNegative("noise_band", noise_band_);
    reset();
  }

  /// Feeds one sample taken dt_s after the previous one. Returns true when
  /// this sample confirmed a new extremum. dt_s <= 0 or non-finite input is
  /// ignored and counted in rejectedUpdates().
  bool update(double value, double dt_s) {
    if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !std::isfinite(value)) {
      ++rejected_updates_;
      return false;
    }
    if (!started_) {
      // Time starts at the first sample; its dt_s is not counted.
      started_ = true;
      candidate_ = value;
      candidate_s_ = 0.0;
      low_since_start_ = value;
      high_since_start_ = value;
      return false;
    }
    time_s_ += dt_s;
    switch (direction_) {
      case Direction::kUnknown:
        // Wait until the signal has moved by more than the band in one
        // direction; the starting value itself is not an extremum.
        low_since_start_ = std::min(low_since_start_, value);
        high_since_start_ = std::max(high_since_start_, value);
        if (value - low_since_start_ > noise_band_) {
          direction_ = Direction::kRising;
          candidate_ = value;
          candidate_s_ = time_s_;
        } else if (high_since_start_ - value > noise_band_) {
          direction_ = Direction::kFalling;
          candidate_ = value;
          candidate_s_ = time_s_;
        }
        return false;
      case Direction::kRising:
        if (value > candidate_) {
          candidate_ = value;
          candidate_s_ = time_s_;
        } else if (candidate_ - value > noise_band_) {
          pushExtremum();
          direction_ = Direction::kFalling;
          candidate_ = value;
          candidate_s_ = time_s_;
          return true;
        }
        return false;
      case Direction::kFalling:
        if (value < candidate_) {
          candidate_ = value;
          candidate_s_ = time_s_;
        } else if (value - candidate_ > noise_band_) {
          pushExtremum();
          direction_ = Direction::kRising;
          candidate_ = value;
          candidate_s_ = time_s_;
          return true;
        }
        return false;
    }
    return false;
  }

  /// Extrema confirmed so far.
  long extremaCount() const { return extrema_count_; }
  /// True once three extrema (one full period) were seen.
  bool hasPeriod() const { return extrema_count_ >= 3; }
  /// True once four extrema (two swings one period apart) were seen.
  bool hasRatio() const { return extrema_count_ >= 4; }
  /// Latest full period [s]; 0 until hasPeriod().
  double period_s() const {
    if (!hasPeriod()) return 0.0;
    return extremumTime(0) - extremumTime(2);
  }
  /// Latest swing over the swing one period earlier; 0 until hasRatio().
  double amplitudeRatio() const {
    if (!hasRatio()) return 0.0;
    const double earlier = std::abs(extremumValue(2) - extremumValue(3));
    const double latest = std::abs(extremumValue(0) - extremumValue(1));
    return earlier > 0.0 ? latest / earlier : 0.0;
  }
  /// Value of the latest extremum (0 if none yet).
  double lastExtremum() const { return extrema_count_ > 0 ? extremumValue(0) : 0.0; }
  /// Updates ignored because of dt_s <= 0 or non-finite input.
  long rejectedUpdates() const { return rejected_updates_; }

  /// Forgets all extrema (keeps the noise band and the rejected count).
  void reset() {
    started_ = false;
    direction_ = Direction::kUnknown;
    time_s_ = 0.0;
    candidate_ = 0.0;
    candidate_s_ = 0.0;
    low_since_start_ = 0.0;
    high_since_start_ = 0.0;
    values_.fill(0.0);
    times_s_.fill(0.0);
    extrema_count_ = 0;
  }

 private:
  enum class Direction { kUnknown, kRising, kFalling };
  static constexpr std::size_t kHistory = 4;  // enough for two swings one period apart

  void pushExtremum() {
    const auto slot = static_cast<std::size_t>(extrema_count_ % static_cast<long>(kHistory));
    values_[slot] = candidate_;
    times_s_[slot] = candidate_s_;
    ++extrema_count_;
  }
  // age 0 = latest extremum, 1 = the one before, ...; requires age < count.
  std::size_t slotOf(long age) const {
    return static_cast<std::size_t>((extrema_count_ - 1 - age) % static_cast<long>(kHistory));
  }
  double extremumValue(long age) const { return values_[slotOf(age)]; }
  double extremumTime(long age) const { return times_s_[slotOf(age)]; }

  double noise_band_;
  bool started_ = false;
  Direction direction_ = Direction::kUnknown;
  double time_s_ = 0.0;
  double candidate_ = 0.0;
  double candidate_s_ = 0.0;
  double low_since_start_ = 0.0;
  double high_since_start_ = 0.0;
  std::array<double, kHistory> values_{};
  std::array<double, kHistory> times_s_{};
  long extrema_count_ = 0;
  long rejected_updates_ = 0;
};

}  // namespace omni
