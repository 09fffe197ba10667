#include "omni_emulator/signals.hpp"

#include <csignal>

namespace omni {
namespace sim {

namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

void onSignal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

}  // namespace

void installStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

const std::atomic<bool>& stopRequested() { return g_stop; }

int stopSignal() { return static_cast<int>(g_signal); }

}  // namespace sim
}  // namespace omni
