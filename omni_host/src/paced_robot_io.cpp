#include "omni_host/paced_robot_io.hpp"

#include <thread>
#include <utility>

namespace omni {
namespace host {

namespace {

PacedRobotIO::Clock::duration toDuration(double seconds) {
  return std::chrono::duration_cast<PacedRobotIO::Clock::duration>(
      std::chrono::duration<double>(seconds));
}

}  // namespace

PacedRobotIO::PacedRobotIO(std::unique_ptr<RobotIO> inner, bool realtime, double wait_margin_s)
    : inner_(std::move(inner)),
      realtime_(realtime),
      period_(toDuration(inner_->info().sample_period_s)),
      margin_(toDuration(wait_margin_s)) {}

void PacedRobotIO::setWheelSpeeds(const std::array<double, kNumWheels>& setpoints_rad_s) {
  const std::lock_guard<std::mutex> l(mutex_);
  inner_->setWheelSpeeds(setpoints_rad_s);
}

LinkStatus PacedRobotIO::status() const {
  const std::lock_guard<std::mutex> l(mutex_);
  return inner_->status();
}

void PacedRobotIO::setPacing(bool realtime) {
  const std::lock_guard<std::mutex> l(mutex_);
  realtime_ = realtime;
  grid_started_ = false;
}

bool PacedRobotIO::waitForSample(SensorSample& out, double timeout_s) {
  bool realtime = false;
  {
    const std::lock_guard<std::mutex> l(mutex_);
    realtime = realtime_;
    if (realtime && !grid_started_) {
      grid_ = Clock::now();
      grid_started_ = true;
    }
  }
  if (realtime) std::this_thread::sleep_until(grid_ - margin_);
  bool got = false;
  {
    const std::lock_guard<std::mutex> l(mutex_);
    got = inner_->waitForSample(out, timeout_s);
  }
  if (realtime) {
    // The next grid point, one period on (so the loop cannot drift behind
    // the backend's schedule); re-anchored after a stall of more than a period.
    const Clock::time_point now = Clock::now();
    grid_ += period_;
    if (grid_ < now - period_) grid_ = now;
  }
  return got;
}

}  // namespace host
}  // namespace omni
