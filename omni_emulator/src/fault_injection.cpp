#include "omni_emulator/fault_injection.hpp"

#include <algorithm>
#include <cmath>

namespace omni {
namespace sim {

ByteFaults::ByteFaults(const EmulatorOptions& o)
    : drop_rate_(o.drop_rate),
      corrupt_rate_(o.corrupt_rate),
      tx_(o.fault_dir != "rx"),
      rx_(o.fault_dir != "tx"),
      rng_(o.seed ^ 0xFA17ull) {}

bool ByteFaults::appliesTo(bool tx) const { return tx ? tx_ : rx_; }

bool ByteFaults::injure(std::uint8_t& byte, bool tx) {
  if (!appliesTo(tx)) return true;
  if (drop_rate_ > 0.0 && uni_(rng_) < drop_rate_) return false;
  if (corrupt_rate_ > 0.0 && uni_(rng_) < corrupt_rate_)
    byte ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
  return true;
}

std::size_t ByteFaults::filter(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                               std::size_t capacity, bool tx) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < size && kept < capacity; ++i) {
    std::uint8_t b = in[i];
    if (injure(b, tx)) out[kept++] = b;
  }
  return kept;
}

FaultSchedule::FaultSchedule(const EmulatorOptions& o, double period_s)
    : o_(o), period_s_(period_s) {}

bool FaultSchedule::due(double at_s, std::uint64_t tick) const {
  return at_s >= 0.0 &&
         tick == static_cast<std::uint64_t>(std::max<long long>(1, std::llround(at_s / period_s_)));
}

FaultEvents FaultSchedule::at(std::uint64_t tick) {
  const double t = static_cast<double>(tick) * period_s_;
  FaultEvents e;
  if (due(o_.silence_at_s, tick) && o_.silence_ms > 0) {
    silent_until_s_ = t + o_.silence_ms * 1e-3;
    e.silence_starts = true;
  }
  e.silence_ends = silent_ && t >= silent_until_s_;
  silent_ = t < silent_until_s_;
  e.reset = due(o_.reset_at_s, tick);
  e.unplug = due(o_.unplug_at_s, tick);
  return e;
}

}  // namespace sim
}  // namespace omni
