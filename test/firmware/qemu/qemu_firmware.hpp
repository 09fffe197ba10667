/// @file qemu_firmware.hpp
/// @brief Test helpers: the firmware image booted in QEMU (firmware/run_qemu.sh,
///        whose first stdout line is the pty of USART1), and a minimal
///        protocol v1 client on that pty that keeps every frame with the time
///        it arrived. Rates and delays are judged on the MCU's own clock
///        (mcu_time_us), never on the host's: the machine is shared and QEMU
///        may be descheduled.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"
#include "omni_test/pty_process.hpp"

namespace omni_fw_test {

namespace ps = omni::protocol;
using Clock = std::chrono::steady_clock;

/// firmware/run_qemu.sh booting the image (it and QEMU in one process group,
/// stopped together); its first stdout line is the pty of USART1.
class QemuFirmware {
 public:
  QemuFirmware() : process_(checkedArgv(), "run_qemu.sh (is qemu-system-arm installed?)") {}
  const std::string& pty() const { return process_.pty(); }

 private:
  static std::vector<std::string> checkedArgv() {
    if (access(OMNI_FIRMWARE_ELF, R_OK) != 0) {
      throw std::runtime_error(std::string("no firmware image ") + OMNI_FIRMWARE_ELF +
                               " (make firmware builds it)");
    }
    return {OMNI_RUN_QEMU, OMNI_FIRMWARE_ELF};
  }

  omni_test::PtyProcess process_;
};

/// A frame as received.
struct Received {
  ps::Frame frame;
  Clock::time_point at;
};

class McuClient {
 public:
  explicit McuClient(const std::string& pty) {
    fd_ = open(pty.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("cannot open " + pty);
    termios t{};
    tcgetattr(fd_, &t);
    cfmakeraw(&t);
    tcsetattr(fd_, TCSANOW, &t);
  }
  ~McuClient() { close(fd_); }
  McuClient(const McuClient&) = delete;
  McuClient& operator=(const McuClient&) = delete;

  void sendBytes(const std::uint8_t* data, std::size_t n) {
    if (write(fd_, data, n) != static_cast<ssize_t>(n))
      throw std::runtime_error("short write to the pty");
  }
  /// Sends one message (leading 0x00 delimiter + frame); returns its seq.
  template <class Msg>
  std::uint16_t send(const Msg& m) {
    ps::WireFrame w;
    ps::encodeMessage(m, seq_, w);
    const std::uint8_t zero = 0;
    sendBytes(&zero, 1);
    sendBytes(w.bytes.data(), w.size);
    return seq_++;
  }
  /// Collects frames until `done(frame)` returns true or `timeout_s` of host
  /// time passes (a generous bound, not a measurement). Returns whether done.
  bool waitFor(double timeout_s, const std::function<bool(const ps::Frame&)>& done) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s));
    while (Clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      std::uint8_t buf[512];
      const ssize_t n = read(fd_, buf, sizeof buf);
      if (n <= 0) continue;
      bool finished = false;
      for (ssize_t i = 0; i < n; ++i) {
        if (!parser_.push(buf[i])) continue;
        frames_.push_back({parser_.frame(), Clock::now()});
        if (!finished && done(parser_.frame())) finished = true;
      }
      if (finished) return true;
    }
    return false;
  }
  /// HELLO until INFO with our nonce (retrying every 0.2 s).
  bool handshake(ps::InfoMsg& info, double timeout_s = 20.0) {
    ps::HelloMsg hello;
    hello.host_nonce = 0x5EED0000u + seq_;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s));
    while (Clock::now() < deadline) {
      send(hello);
      if (waitFor(0.2, [&](const ps::Frame& f) {
            return ps::unpack(f, info) && info.host_nonce == hello.host_nonce;
          })) {
        return true;
      }
    }
    return false;
  }
  const ps::ParserCounters& counters() const { return parser_.counters(); }
  std::vector<Received>& frames() { return frames_; }

 private:
  int fd_ = -1;
  std::uint16_t seq_ = 0;
  ps::FrameParser parser_;
  std::vector<Received> frames_;
};

}  // namespace omni_fw_test
