/// @file fake_hal.hpp
/// @brief A scripted board for the firmware core's unit tests: encoder
///        registers and the IMU are set by the test, motor commands and UART
///        output are recorded, the host's frames are parsed back with the
///        protocol library.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "omni_fw/firmware.hpp"
#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"

namespace omni_fw_test {

namespace proto = omni::protocol;

class FakeHal final : public omni_fw::Hal {
 public:
  std::array<std::uint32_t, omni_fw::kNumMotors> motor{};
  std::array<std::uint32_t, omni_fw::kNumFollowers> follower{};
  std::array<omni_fw::MotorCommand, omni_fw::kNumMotors> command{};
  omni_fw::ImuStatus imu_status = omni_fw::ImuStatus::kNoNewSample;
  omni_fw::ImuRaw imu{};
  std::uint32_t now_us = 0;
  std::size_t tx_capacity_per_call = 1u << 20;  ///< bytes uartWrite takes per call
  std::uint64_t kicks = 0;
  std::vector<std::uint8_t> tx;
  std::deque<std::uint8_t> rx;

  std::uint32_t microseconds() override { return now_us; }
  std::uint32_t motorCounter(int wheel) override { return motor[static_cast<std::size_t>(wheel)]; }
  std::uint32_t followerCounter(int k) override { return follower[static_cast<std::size_t>(k)]; }
  omni_fw::ImuStatus readImu(omni_fw::ImuRaw& out) override {
    const omni_fw::ImuStatus s = imu_status;
    if (s == omni_fw::ImuStatus::kNewSample) {
      out = imu;
      imu_status = omni_fw::ImuStatus::kNoNewSample;
    }
    return s;
  }
  void setMotor(int wheel, const omni_fw::MotorCommand& c) override {
    command[static_cast<std::size_t>(wheel)] = c;
  }
  std::size_t uartRead(std::uint8_t* out, std::size_t capacity) override {
    std::size_t n = 0;
    while (n < capacity && !rx.empty()) {
      out[n++] = rx.front();
      rx.pop_front();
    }
    return n;
  }
  std::size_t uartWrite(const std::uint8_t* data, std::size_t size) override {
    const std::size_t n = size < tx_capacity_per_call ? size : tx_capacity_per_call;
    tx.insert(tx.end(), data, data + n);
    return n;
  }
  void kickWatchdog() override { ++kicks; }
  std::uint32_t board_faults = 0;  ///< what boardFaults() reports (injected by a test)
  std::uint32_t boardFaults() override { return board_faults; }
  void setStatusLed(bool on) override {
    if (on != led) ++led_changes;
    led = on;
  }
  bool led = false;
  int led_changes = 0;

  /// Signed H-bridge output of wheel i as a fraction of the supply.
  double signedDuty(int wheel) const {
    const auto& c = command[static_cast<std::size_t>(wheel)];
    return c.reverse ? -c.duty : c.duty;
  }

  /// The host sends a message (as the host backend encodes it).
  template <class Msg>
  void hostSends(const Msg& m, std::uint16_t seq) {
    proto::WireFrame w;
    proto::encodeMessage(m, seq, w);
    rx.push_back(0x00);
    rx.insert(rx.end(), w.bytes.begin(), w.bytes.begin() + static_cast<std::ptrdiff_t>(w.size));
  }

  /// Every frame the MCU transmitted since the last call, parsed.
  std::vector<proto::Frame> framesSent() {
    std::vector<proto::Frame> out;
    host_parser.feed(tx.data(), tx.size(), [&](const proto::Frame& f) { out.push_back(f); });
    tx.clear();
    return out;
  }

  proto::FrameParser host_parser;
};

/// Frames of one type among `frames`.
inline std::vector<proto::Frame> ofType(const std::vector<proto::Frame>& frames, proto::MsgType t) {
  std::vector<proto::Frame> out;
  for (const auto& f : frames)
    if (f.type == static_cast<std::uint8_t>(t)) out.push_back(f);
  return out;
}

}  // namespace omni_fw_test
