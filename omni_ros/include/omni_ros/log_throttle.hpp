/// @file log_throttle.hpp
/// @brief One driver's log throttling: at most one line per period for each
///        kind of line. roscpp's *_THROTTLE macros keep their last time in a
///        static per source line, shared by every driver in the process, so
///        one robot's warnings would silence another's.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace omni {
namespace ros_driver {

class LogThrottle {
 public:
  /// Whether a line of kind `key` may be logged now (the steady clock):
  /// true at most once per `period_s`. Thread-safe.
  bool due(const std::string& key, double period_s) {
    const auto now = std::chrono::steady_clock::now();
    const std::lock_guard<std::mutex> l(mutex_);
    const auto it = last_.find(key);
    if (it != last_.end() && std::chrono::duration<double>(now - it->second).count() < period_s)
      return false;
    last_[key] = now;
    return true;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::chrono::steady_clock::time_point> last_;
};

}  // namespace ros_driver
}  // namespace omni
