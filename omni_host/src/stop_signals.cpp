#include "omni_host/stop_signals.hpp"

#include <atomic>

namespace omni {
namespace host {

namespace {

// An atomic, not a volatile sig_atomic_t: the flag is read by every worker
// thread of a parallel sweep (omni run --jobs), and only a lock-free atomic is
// both async-signal-safe and free of data races between threads.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void onStopSignal(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);  // async-signal-safe: the first signal wins
}

}  // namespace

StopSignals::StopSignals() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int StopSignals::pending() { return g_signal.load(); }

void StopSignals::clear() { g_signal.store(0); }

}  // namespace host
}  // namespace omni
