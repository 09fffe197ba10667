// Shared helpers for odometry tests: synthesise encoder counts from a known
// body motion, with the quantisation a real counter has.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "omni_core/follower_odometry.hpp"
#include "omni_core/se2.hpp"

namespace omni_test {

/// Accumulates the exact contact-point travel of three followers and emits
/// integer count increments (floor of the running total, so no drift).
class FollowerCountSynth {
 public:
  explicit FollowerCountSynth(const omni::FollowerOdometry& model) : model_(model) {}

  std::array<std::int64_t, 3> step(const omni::BodyDelta& d) {
    const Eigen::Vector3d s = model_.distancesFromDelta(d);
    std::array<std::int64_t, 3> out{};
    for (int k = 0; k < 3; ++k) {
      travel_m_[k] += s[k];
      const auto counts =
          static_cast<std::int64_t>(std::floor(travel_m_[k] / model_.metresPerCount(k)));
      out[k] = counts - emitted_[k];
      emitted_[k] = counts;
    }
    return out;
  }

 private:
  const omni::FollowerOdometry& model_;
  std::array<double, 3> travel_m_{};
  std::array<std::int64_t, 3> emitted_{};
};

}  // namespace omni_test
