/// @file stall_detector.hpp
/// @brief "The wheels turn but the body does not move": a robot pushing
///        against a wall, or spinning its wheels on a slick floor. Fed one
///        sample at a time from the BaseState the DriveSupervisor already
///        has (measured wheel speeds, the follower-encoder twist, the
///        bias-corrected gyro yaw rate), so it works the same on every
///        backend. It only observes: it sends nothing (the front ends
///        report it; the route's time budget and the watchdog still stop
///        the robot).
#pragma once

#include <array>

#include "omni_core/se2.hpp"
#include "omni_io/robot_io.hpp"

namespace omni {
namespace host {

struct StallConfig {
  /// A wheel measured faster than this counts as turning [rad/s] (> 0).
  double wheel_speed_rad_s = 1.0;
  /// The followers' body speed |(vx, vy)| below this counts as still [m/s]
  /// (> 0; one follower count per 10 ms sample is ~9 mm/s).
  double body_speed_m_s = 0.03;
  /// The gyro's bias-corrected |yaw rate| below this counts as still
  /// [rad/s] (> 0).
  double body_rate_rad_s = 0.05;
  /// Wheels turning and body still for longer than this is a stall [s] (> 0).
  double hold_s = 0.5;
};

/// Throws std::invalid_argument naming the field ("stall.hold_s"), its
/// value and the allowed range.
void validateStallConfig(const StallConfig& config);

class StallDetector {
 public:
  explicit StallDetector(const StallConfig& config = {});

  /// One sample at time t_s [s]. Returns true on the sample a stall starts.
  bool update(double t_s, const std::array<double, kNumWheels>& wheel_speed_rad_s,
              const Twist2& follower_twist, double yaw_rate_rad_s);
  /// Forgets the current stretch (the counters of past stalls stay).
  void clear();

  /// Wheels turning and body still for longer than hold_s, now.
  bool stalled() const { return stalled_; }
  /// How long the wheels have been turning with the body still [s] (0 if not).
  double stillForS() const { return still_ ? last_t_s_ - since_s_ : 0.0; }
  /// The fastest |measured wheel speed| of the last sample [rad/s].
  double wheelSpeedRadS() const { return wheel_speed_rad_s_; }

  /// Whether any stall happened since construction.
  bool everStalled() const { return stalls_ > 0; }
  int stalls() const { return stalls_; }
  /// Time the first stall was detected [s] (meaningful if everStalled()).
  double firstStallS() const { return first_stall_s_; }
  /// Total time of the stretches that became stalls, each counted from its
  /// start (hold_s included) [s].
  double stalledTotalS() const { return stalled_total_s_; }
  const StallConfig& config() const { return cfg_; }

 private:
  StallConfig cfg_;
  bool still_ = false;  // wheels turning and body still on the last sample
  bool stalled_ = false;
  double since_s_ = 0.0;
  double last_t_s_ = 0.0;
  double wheel_speed_rad_s_ = 0.0;
  int stalls_ = 0;
  double first_stall_s_ = 0.0;
  double stalled_total_s_ = 0.0;
};

}  // namespace host
}  // namespace omni
