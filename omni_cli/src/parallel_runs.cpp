#include "omni_cli/parallel_runs.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <thread>
#include <vector>

#include "omni_config/args.hpp"
#include "omni_host/stop_signals.hpp"

namespace omni {
namespace cli {

int defaultJobs() {
  const unsigned n = std::thread::hardware_concurrency();  // 0: unknown
  return std::clamp(static_cast<int>(std::min(n, 1024U)), kMinJobs, kMaxJobs);
}

int jobsOption(const std::string& text) {
  if (text.empty()) return defaultJobs();
  return static_cast<int>(Args::count("--jobs", text, kMinJobs, kMaxJobs));
}

namespace {

/// The shared state of one runIndexed call.
struct IndexQueue {
  std::size_t count = 0;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors;  // by index; each slot written by its one runner

  /// The next index to run, or count when there is none (all taken, a
  /// signal, a failure). Checked before taking, so every index taken is run
  /// and the started ones are a prefix [0, n).
  std::size_t take() {
    if (host::StopSignals::pending() != 0 || failed.load()) return count;
    const std::size_t i = next.fetch_add(1);
    return i < count ? i : count;
  }
};

void worker(IndexQueue& q, const std::function<void(std::size_t)>& run) {
  for (std::size_t i = q.take(); i < q.count; i = q.take()) {
    try {
      run(i);
    } catch (...) {
      q.errors[i] = std::current_exception();
      q.failed.store(true);
    }
  }
}

}  // namespace

std::size_t runIndexed(std::size_t count, int jobs, const std::function<void(std::size_t)>& run) {
  IndexQueue q;
  q.count = count;
  q.errors.resize(count);
  const std::size_t threads =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(jobs, 1)), count);
  if (threads <= 1) {
    worker(q, run);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back(worker, std::ref(q), std::cref(run));
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& e : q.errors) {
    if (e) std::rethrow_exception(e);
  }
  return std::min(q.next.load(), count);
}

void ProgressBar::step() {
  if (!show_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  const std::size_t width = 30;
  const std::size_t filled = total_ > 0 ? width * done_ / total_ : width;
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu runs", static_cast<int>(filled),
               "##############################", static_cast<int>(width - filled), "", done_,
               total_);
  if (done_ == total_) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace cli
}  // namespace omni
