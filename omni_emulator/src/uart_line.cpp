#include "omni_emulator/uart_line.hpp"

#include <unistd.h>

#include "omni_fw/firmware.hpp"

namespace omni {
namespace sim {

EmulatedLine::EmulatedLine(double byte_time_s, ByteFaults& faults)
    : byte_time_(
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(byte_time_s))),
      faults_(faults) {}

std::size_t EmulatedLine::write(const std::uint8_t* data, std::size_t size) {
  if (muted_ || fd_ < 0) return size;
  const Clock::time_point now = Clock::now();
  std::size_t n = size;
  if (byte_time_.count() > 0) {
    // Bytes whose start bit is due by now. An idle line (everything offered
    // before was taken) starts at once; a busy one goes on from where the
    // last byte ended.
    if (!backlog_ && free_at_ < now) free_at_ = now;
    n = 0;
    while (n < size && free_at_ <= now) {
      free_at_ += byte_time_;
      ++n;
    }
    backlog_ = n < size;
  }
  std::uint8_t out[omni_fw::Firmware::kTxBufferBytes];
  const std::size_t m = faults_.filter(data, n, out, sizeof out, true);
  // A UART shifts bytes out whether or not anyone listens: a full pty buffer loses them.
  if (m > 0) [[maybe_unused]]
    ssize_t r = ::write(fd_, out, m);
  return n;
}

}  // namespace sim
}  // namespace omni
