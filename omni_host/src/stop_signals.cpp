#include "omni_host/stop_signals.hpp"

namespace omni {
namespace host {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void onStopSignal(int sig) {
  if (g_signal == 0) g_signal = sig;  // async-signal-safe: one store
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

int StopSignals::pending() { return static_cast<int>(g_signal); }

void StopSignals::clear() { g_signal = 0; }

}  // namespace host
}  // namespace omni
