/// @file uart_line.hpp
/// @brief The emulated UART transmitter between the firmware and the pty: it
///        takes a byte when the line is free (a one-byte data register),
///        shifts it out at the baud rate and writes it to the pty with the
///        byte faults applied. While the MCU is silent or the pty is
///        unplugged, bytes go into the void.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

#include "omni_emulator/fault_injection.hpp"
#include "omni_fw_sim/sim_hal.hpp"

namespace omni {
namespace sim {

class EmulatedLine : public omni_fw::UartSink {
 public:
  using Clock = std::chrono::steady_clock;

  /// `byte_time_s`: wall time of one byte on the line (10 bits at the baud
  /// rate, scaled by the emulator's speed); 0 = unlimited.
  EmulatedLine(double byte_time_s, ByteFaults& faults);

  /// The pty master to write to; -1 = unplugged.
  void connect(int fd) { fd_ = fd; }
  void setMuted(bool muted) { muted_ = muted; }
  /// When the line is free again (for the caller's wake-up schedule).
  Clock::time_point freeAt() const { return free_at_; }

  std::size_t write(const std::uint8_t* data, std::size_t size) override;

 private:
  Clock::duration byte_time_;
  ByteFaults& faults_;
  Clock::time_point free_at_{};
  bool backlog_ = false;  // the last write left bytes behind: the line is busy
  int fd_ = -1;
  bool muted_ = false;
};

}  // namespace sim
}  // namespace omni
