/// @file parallel_runs.hpp
/// @brief Independent runs on worker threads (`omni run --jobs`, `omni
///        sweep --jobs`). Each run builds its own simulator (Bullet world,
///        plant, supervisor), so runs share nothing but read-only inputs; the
///        callers keep every result by its index, so what they print does not
///        depend on the number of threads nor on which finished first.
#pragma once

#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace omni {
namespace cli {

/// Bounds of --jobs.
inline constexpr int kMinJobs = 1;
inline constexpr int kMaxJobs = 256;

/// The default of --jobs: the processor count (std::thread::hardware_concurrency),
/// at least kMinJobs and at most kMaxJobs.
int defaultJobs();

/// --jobs TEXT: a whole number in [kMinJobs, kMaxJobs] (UsageError naming
/// the option, the value and the range); "" is defaultJobs().
int jobsOption(const std::string& text);

/// Calls run(i) once for each i in [0, count) on min(jobs, count) threads
/// (jobs 1: on this thread, in order). No index is started once
/// host::StopSignals::pending() is set, nor after a run threw; returns the
/// number of runs started, which are indices [0, started) when nothing
/// threw. If runs threw, the exception of the lowest index is rethrown
/// after every started run has returned (the one a sequential loop meets).
std::size_t runIndexed(std::size_t count, int jobs, const std::function<void(std::size_t)>& run);

/// "[#####     ] 3/10 runs" on standard error, redrawn by any thread.
class ProgressBar {
 public:
  ProgressBar(bool show, std::size_t total) : show_(show), total_(total) {}
  /// One more run finished.
  void step();

 private:
  bool show_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::mutex mutex_;
};

}  // namespace cli
}  // namespace omni
