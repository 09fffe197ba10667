/// @file motor_odometry.hpp
/// @brief Odometry from the N motor (wheel) encoders: wheel angle increments
///        -> least-squares body increment through the kinematics' pseudo-inverse.
///
/// With four wheels and three unknowns the fit is overdetermined; the
/// residual (OmniKinematics::residual) exposes wheel slip.
#pragma once

#include <array>
#include <cstdint>
#include <utility>

#include "omni_core/encoder.hpp"
#include "omni_core/kinematics.hpp"
#include "omni_core/se2.hpp"

namespace omni {

template <int N>
class MotorOdometry {
 public:
  /// counts_per_wheel_rev: encoder counts per revolution of the wheel (after
  /// the gearbox); counter_bits: width of the raw counters.
  MotorOdometry(const OmniKinematics<N>& kinematics, double counts_per_wheel_rev, int counter_bits)
      : kinematics_(kinematics), trackers_(makeTrackers(counts_per_wheel_rev, counter_bits)) {}

  /// Feeds one set of raw counter readings; returns the body increment since
  /// the previous call (zero on the first call, which only initialises).
  BodyDelta update(const std::array<std::uint32_t, N>& raw_counts) {
    WheelVector<N> angles;
    for (int i = 0; i < N; ++i)
      angles[i] = trackers_[i].countsToRad(trackers_[i].update(raw_counts[i]));
    last_wheel_deltas_rad_ = angles;
    return kinematics_.forwardDelta(angles);
  }

  /// Wheel angle increments [rad] of the last update.
  const WheelVector<N>& lastWheelDeltasRad() const { return last_wheel_deltas_rad_; }
  /// Forgets the last readings (after a link reset); no jump follows.
  void reset() {
    for (auto& t : trackers_) t.reset();
  }

 private:
  static std::array<EncoderTracker, N> makeTrackers(double cpr, int bits) {
    return makeTrackersImpl(cpr, bits, std::make_index_sequence<N>{});
  }
  template <std::size_t... I>
  static std::array<EncoderTracker, N> makeTrackersImpl(double cpr, int bits,
                                                        std::index_sequence<I...>) {
    return {{(static_cast<void>(I), EncoderTracker(cpr, bits, "motor_encoder"))...}};
  }

  OmniKinematics<N> kinematics_;
  std::array<EncoderTracker, N> trackers_;
  WheelVector<N> last_wheel_deltas_rad_ = WheelVector<N>::Zero();
};

}  // namespace omni
