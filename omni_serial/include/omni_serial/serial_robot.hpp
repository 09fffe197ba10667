/// @file serial_robot.hpp
/// @brief The host side of the serial link: omni::RobotIO over the protocol of
///        docs/serial_protocol.md, to the master microcontroller (or to
///        `omni mcu-emulator` on a pseudo-terminal).
///
/// One I/O thread owns the port: it reads and parses, queues SensorSamples,
/// sends heartbeats and handshakes, watches telemetry freshness and reopens the
/// device with back-off. The control loop only touches a mutex-protected queue
/// (waitForSample) and a non-blocking write (setWheelSpeeds): it never waits
/// on the device.
///
/// Failure behaviour (details in docs/serial_protocol.md, "Host behaviour"):
/// - corrupt, split, merged, oversize or unknown frames: dropped and counted;
/// - telemetry stale for stale_timeout_s: status().fault, zero set points are
///   sent (and repeated) and caller set points are replaced by zeros until
///   telemetry returns; the next caller set point after that is forwarded;
/// - device gone (hang-up, EIO, ENOENT): closed, reopened with exponential
///   back-off, handshake repeated; MCU counters continue, so odometry does;
/// - MCU reset (new boot_id): the backend re-bases counters, stamp and sequence
///   so the samples it delivers continue without a jump (the motion during the
///   reset itself is lost and reported in status().message).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "omni_io/robot_io.hpp"
#include "omni_serial/parser.hpp"
#include "omni_serial/protocol.hpp"

namespace omni {
namespace serial {

struct SerialOptions {
  std::string port;                  ///< device path (a symlink is re-resolved at every reopen)
  int baud = 115200;                 ///< a standard termios rate
  double connect_timeout_s = 3.0;    ///< constructor: open + handshake within this time, else throw
  double stale_timeout_s = 0.2;      ///< no valid telemetry this long -> fault + stop (keep < the MCU watchdog)
  double heartbeat_period_s = 0.1;   ///< heartbeat (RTT measurement, link keep-alive)
  double hello_retry_s = 0.1;        ///< first handshake retry interval (doubles up to reconnect_max_s)
  double reconnect_min_s = 0.05;     ///< first reopen delay after the device disappears
  double reconnect_max_s = 1.0;      ///< back-off ceiling for reopen and handshake retries
  double stop_repeat_s = 0.1;        ///< while faulted, zero set points are re-sent this often
  std::size_t queue_capacity = 512;  ///< samples buffered for a slow caller (oldest dropped beyond)
  bool low_latency = true;           ///< set ASYNC_LOW_LATENCY (FTDI latency timer 1 ms) if the driver allows
};

/// Everything the backend counts, for reports and /diagnostics.
struct SerialStats {
  bool connected = false;        ///< device open
  bool session = false;          ///< handshake done (kInfo received)
  bool fault = false;
  bool stopped_by_host = false;  ///< the backend is holding the wheels at zero
  std::string message;           ///< current fault, or the last recovery note
  std::string port;
  std::string low_latency;       ///< what the driver did about the adapter's latency timer
  std::uint32_t boot_id = 0;
  std::uint16_t mcu_flags = 0;   ///< flags of the last telemetry
  std::uint64_t samples_received = 0;
  std::uint64_t samples_lost = 0;      ///< telemetry periods with no sample (MCU clock gaps)
  std::uint64_t frames_lost = 0;       ///< MCU frame sequence gaps (any type)
  std::uint64_t queue_overruns = 0;    ///< samples dropped because the caller did not read them
  std::uint64_t frames_tx = 0;
  std::uint64_t tx_dropped = 0;        ///< frames not written (device buffer full or closed)
  std::uint64_t setpoints_sent = 0;
  std::uint64_t setpoints_overridden = 0;  ///< caller set points replaced by zeros during a fault
  std::uint64_t reconnects = 0;        ///< successful reopens after a loss
  std::uint64_t handshakes = 0;
  std::uint64_t mcu_resets = 0;        ///< boot_id changes seen
  std::uint64_t stale_events = 0;      ///< stale-telemetry faults raised
  std::uint64_t device_losses = 0;
  ParserCounters parser{};
  double rtt_last_s = 0.0, rtt_min_s = 0.0, rtt_max_s = 0.0, rtt_mean_s = 0.0;  ///< heartbeat round trip
  std::uint64_t rtt_count = 0;
  bool have_mcu_status = false;
  StatusMsg mcu_status{};              ///< last kStatus (the MCU's own counters)
};

class SerialRobot : public RobotIO {
 public:
  /// Opens the port and completes the handshake, or throws std::runtime_error
  /// naming the port and the reason.
  explicit SerialRobot(const SerialOptions& options);
  ~SerialRobot() override;
  SerialRobot(const SerialRobot&) = delete;
  SerialRobot& operator=(const SerialRobot&) = delete;

  const RobotInfo& info() const override { return info_; }
  /// Non-blocking: encodes and writes (or queues) one kSetSpeeds. Non-finite
  /// values stop all wheels. During a fault, zeros are sent instead.
  void setWheelSpeeds(const std::array<double, kNumWheels>& sp) override;
  /// Oldest undelivered sample, waiting up to timeout_s.
  bool waitForSample(SensorSample& out, double timeout_s) override;
  LinkStatus status() const override;

  SerialStats stats() const;
  /// Sends the wheel PID gains (ideal form: Kp [V per rad/s], Ti, Td [s]) and
  /// waits for the MCU's kAck. Returns false (and `error`) on rejection or
  /// time-out. The MCU accepts new gains only with the wheels at rest.
  bool setWheelPidGains(double kp, double ti_s, double td_s, double timeout_s, std::string* error = nullptr);
  /// Header seq of the last kSetSpeeds written (telemetry echoes the applied one).
  std::uint16_t lastSetpointSeq() const;
  /// The set point seq the MCU reported as applied in the newest sample.
  std::uint16_t lastAppliedSetpointSeq() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RobotInfo info_;
};

/// termios speed constant for a standard rate; 0 if not standard.
unsigned baudConstant(int baud);

}  // namespace serial
}  // namespace omni
