/// @file serial_robot.hpp
/// @brief The host side of the serial link: omni::RobotIO over the protocol of
///        docs/serial_protocol.md, to the master microcontroller (or to
///        `omni mcu-emulator` on a pseudo-terminal).
///
/// Two parts: this file is the backend around the port (SerialPort,
/// serial_port.hpp; open and reopen with back-off, one I/O thread that polls
/// the device); the protocol state -- handshake,
/// re-basing, the stale/fault state machine, counters, RTT statistics -- is
/// the pure LinkSession (link_session.hpp), which the port feeds with bytes
/// and the time under one mutex. The control loop only touches the sample
/// queue (waitForSample) and a non-blocking write (setWheelSpeeds): it never
/// waits on the device.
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
#include "omni_serial/link_session.hpp"
#include "omni_fw/wheel_loop_check.hpp"

namespace omni {
namespace serial {

struct SerialOptions {
  std::string port;                ///< device path (a symlink is re-resolved at every reopen)
  int baud = 115200;               ///< a standard termios rate
  double connect_timeout_s = 3.0;  ///< constructor: open + handshake within this time, else throw
  double stale_timeout_s =
      0.2;  ///< no valid telemetry this long -> fault + stop (keep < the MCU watchdog)
  double heartbeat_period_s = 0.1;  ///< heartbeat (RTT measurement, link keep-alive)
  double hello_retry_s = 0.1;  ///< first handshake retry interval (doubles up to reconnect_max_s)
  double reconnect_min_s = 0.05;     ///< first reopen delay after the device disappears
  double reconnect_max_s = 1.0;      ///< back-off ceiling for reopen and handshake retries
  double stop_repeat_s = 0.1;        ///< while faulted, zero set points are re-sent this often
  std::size_t queue_capacity = 512;  ///< samples buffered for a slow caller (oldest dropped beyond)
  bool low_latency =
      true;  ///< set ASYNC_LOW_LATENCY (FTDI latency timer 1 ms) if the driver allows
  /// The robot's wheel loop (omni_config::wheelLoopPlant of robot.yaml, the
  /// firmware's tick, window and D filter): setWheelPidGains refuses gains
  /// the firmware's check would (omni_fw/wheel_loop_check.hpp). Default: the
  /// default robot, as the firmware's own default config.
  omni_fw::WheelLoopModel wheel_loop{};
};

class SerialRobot : public RobotIO {
 public:
  /// Opens the port and completes the handshake, or throws std::runtime_error
  /// naming the port and the reason.
  explicit SerialRobot(const SerialOptions& options);
  ~SerialRobot() override;
  SerialRobot(const SerialRobot&) = delete;
  SerialRobot& operator=(const SerialRobot&) = delete;

  /// Fixed once the constructor returns (the first handshake's facts).
  const RobotInfo& info() const override;
  /// Non-blocking: encodes and writes (or queues) one kSetSpeeds. Non-finite
  /// values stop all wheels. During a fault, zeros are sent instead.
  void setWheelSpeeds(const std::array<double, kNumWheels>& sp) override;
  /// Oldest undelivered sample, waiting up to timeout_s.
  bool waitForSample(SensorSample& out, double timeout_s) override;
  LinkStatus status() const override;

  SerialStats stats() const;
  /// What `omni probe` shows: versions, boot id, watchdog, RTT p50/p99, counters.
  LinkProbe probe() const;
  /// Sends the wheel PID gains (ideal form: Kp [V per rad/s], Ti, Td [s]) and
  /// waits for the MCU's kAck. Returns false (and `error`) on rejection or
  /// time-out. The MCU accepts new gains only with the wheels at rest.
  bool setWheelPidGains(double kp, double ti_s, double td_s, double timeout_s,
                        std::string* error = nullptr);
  /// Header seq of the last kSetSpeeds written (telemetry echoes the applied one).
  std::uint16_t lastSetpointSeq() const;
  /// The set point seq the MCU reported as applied in the newest sample.
  std::uint16_t lastAppliedSetpointSeq() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace serial
}  // namespace omni
