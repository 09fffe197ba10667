/// @file paced_robot_io.hpp
/// @brief A RobotIO in front of one that is not thread-safe and has no clock
///        of its own (the simulator): every call is serialised, and
///        waitForSample() is paced on a fixed wall-clock grid of sample
///        periods.
///
/// Why the pacing is here and not in the simulator: the simulator's own
/// pacing sleeps inside waitForSample(), i.e. inside the lock, so a thread
/// sending set points (a ROS callback) would wait for up to a sample period.
/// Here the sleep comes first, outside the lock, and the lock is held only
/// for the physics step (~0.1 ms).
#pragma once

#include <chrono>
#include <memory>
#include <mutex>

#include "omni_io/robot_io.hpp"

namespace omni {
namespace host {

class PacedRobotIO final : public RobotIO {
 public:
  using Clock = std::chrono::steady_clock;

  /// `inner` must not pace itself. realtime: pace waitForSample() to the
  /// wall clock, returning wait_margin_s before each grid point (so a
  /// consumer's own work lands on the grid); false: as fast as possible.
  PacedRobotIO(std::unique_ptr<RobotIO> inner, bool realtime, double wait_margin_s);

  const RobotInfo& info() const override { return inner_->info(); }
  void setWheelSpeeds(const std::array<double, kNumWheels>& setpoints_rad_s) override;
  /// Sleeps until the next grid point (less the margin) outside the lock,
  /// then steps the inner backend under it. Called from one thread.
  bool waitForSample(SensorSample& out, double timeout_s) override;
  LinkStatus status() const override;

  /// true: pace to the wall clock (the grid restarts at the next sample).
  void setPacing(bool realtime);

  /// Holds the lock for the caller: other calls into the inner backend (the
  /// simulator's ground truth, placing) are serialised with the RobotIO ones.
  std::unique_lock<std::mutex> lock() const { return std::unique_lock<std::mutex>(mutex_); }

 private:
  std::unique_ptr<RobotIO> inner_;
  mutable std::mutex mutex_;
  bool realtime_;              ///< under mutex_
  bool grid_started_ = false;  ///< under mutex_ (setPacing restarts the grid)
  // waitForSample's thread only:
  Clock::duration period_;
  Clock::duration margin_;
  Clock::time_point grid_{};  ///< the grid point of the next sample
};

}  // namespace host
}  // namespace omni
