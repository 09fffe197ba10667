/// @file link_session.hpp
/// @brief The host's side of one serial link to the master microcontroller,
///        as a pure state machine: bytes and the time in, samples, frames to
///        send and counters out. No file descriptor, no thread, no lock, no
///        clock of its own, so it is unit-tested without a pty
///        (test/serial/test_link_session.cpp). SerialRobot (serial_robot.hpp)
///        is the backend around it: the port (SerialPort), open/reopen back-off,
///        the I/O thread; `omni probe` drives it over the port directly.
///
/// What it does (docs/serial_protocol.md, "Host behaviour"):
/// - handshake: kHello with a nonce until a matching kInfo arrives; checks the
///   protocol version and the robot facts (a different robot after a
///   reconnect is refused);
/// - telemetry -> SensorSample: MCU clock unwrapped, lost periods counted,
///   counters masked to their widths;
/// - MCU reset (new boot_id): counters, stamp and sequence re-based so the
///   delivered samples continue without a jump;
/// - stale telemetry for stale_timeout_s: fault, zero set points sent and
///   repeated, caller set points overridden until telemetry returns;
/// - heartbeats and their round-trip times (last, min, max, mean, p50, p99).
///
/// Time: every call takes `now_s`, seconds on any monotonic clock (the port
/// passes steady_clock; tests pass numbers).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "omni_io/robot_io.hpp"
#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"

namespace omni {
namespace serial {

/// Everything the backend counts, for reports and /diagnostics.
struct SerialStats {
  bool connected = false;  ///< device open
  bool session = false;    ///< handshake done (kInfo received)
  bool fault = false;
  bool stopped_by_host = false;  ///< the backend is holding the wheels at zero
  std::string message;           ///< current fault, or the last recovery note
  std::string port;
  std::string low_latency;  ///< what the driver did about the adapter's latency timer
  std::uint32_t boot_id = 0;
  std::uint16_t mcu_flags = 0;  ///< flags of the last telemetry
  std::uint64_t samples_received = 0;
  std::uint64_t samples_lost = 0;    ///< telemetry periods with no sample (MCU clock gaps)
  std::uint64_t frames_lost = 0;     ///< MCU frame sequence gaps (any type)
  std::uint64_t queue_overruns = 0;  ///< samples dropped because the caller did not read them
  std::uint64_t frames_tx = 0;
  std::uint64_t tx_dropped = 0;  ///< frames not written (device buffer full or closed)
  std::uint64_t setpoints_sent = 0;
  std::uint64_t setpoints_overridden = 0;  ///< caller set points replaced by zeros during a fault
  std::uint64_t reconnects = 0;            ///< successful reopens after a loss
  std::uint64_t handshakes = 0;
  std::uint64_t mcu_resets = 0;    ///< boot_id changes seen
  std::uint64_t stale_events = 0;  ///< stale-telemetry faults raised
  std::uint64_t device_losses = 0;
  protocol::ParserCounters parser{};
  double rtt_last_s = 0.0, rtt_min_s = 0.0, rtt_max_s = 0.0,
         rtt_mean_s = 0.0;  ///< heartbeat round trip
  std::uint64_t rtt_count = 0;
  std::uint64_t heartbeats_sent = 0;
  bool have_mcu_status = false;
  protocol::StatusMsg mcu_status{};  ///< last kStatus (the MCU's own counters)
  /// Last kFaults of this boot (omni_protocol/faults.hpp); have_mcu_faults
  /// false: none received (a firmware older than kFaults, or not yet).
  bool have_mcu_faults = false;
  protocol::FaultsMsg mcu_faults{};
};

/// What `omni probe` reports about the robot on the other side.
struct LinkProbe {
  bool session = false;  ///< handshake done
  int host_protocol_version = protocol::kProtocolVersion;
  int mcu_protocol_version = 0;  ///< from kInfo (0: no kInfo yet)
  int firmware_major = 0, firmware_minor = 0;
  std::uint32_t boot_id = 0;
  int watchdog_ms = 0;                      ///< MCU motor watchdog (0: not reported)
  RobotInfo robot{};                        ///< period, counter widths, counts per rev
  double rtt_p50_s = 0.0, rtt_p99_s = 0.0;  ///< over the last kRttWindow heartbeats
  std::uint64_t rtt_window = 0;             ///< heartbeats in that window
  SerialStats stats{};
};

struct LinkSessionOptions {
  double stale_timeout_s = 0.2;     ///< no valid telemetry this long -> fault + stop
  double heartbeat_period_s = 0.1;  ///< heartbeat (RTT measurement, link keep-alive)
  double hello_retry_s = 0.1;  ///< first handshake retry interval (doubles up to hello_retry_max_s)
  double hello_retry_max_s = 1.0;    ///< handshake retry ceiling
  double stop_repeat_s = 0.1;        ///< while faulted, zero set points are re-sent this often
  std::size_t queue_capacity = 512;  ///< samples buffered for a slow caller (oldest dropped beyond)
  std::size_t tx_capacity = 4096;    ///< bytes buffered for the device (frames dropped beyond)
  /// Protocol version offered in kHello (another one tests that an MCU
  /// refuses a version it does not speak: `omni probe --hello-version`).
  std::uint8_t hello_version = protocol::kProtocolVersion;
  /// false: never send wheel set points, not even the zeros of the fault
  /// handling (`omni probe` must not command the robot).
  bool send_setpoints = true;
  /// Ask the MCU for kFaults in kHello (HelloCapability kCapFaults). false
  /// behaves as a host that predates it (tests of an old host's view).
  bool request_faults = true;
};

/// Why the handshake was refused, if it was.
struct HandshakeRefusal {
  bool refused = false;
  /// The MCU answered kHello with kAck "bad version" (it does not speak the
  /// offered version).
  bool hello_refused = false;
  /// Else: the version of the MCU's kInfo, which the host does not speak.
  int mcu_version = 0;
};

class LinkSession {
 public:
  static constexpr std::size_t kRttWindow = 1024;

  /// Throws std::invalid_argument naming a non-positive time option.
  explicit LinkSession(const LinkSessionOptions& options);

  // --- transport events ----------------------------------------------------
  /// The device was opened: a new session starts (handshake at once).
  void onConnected(double now_s);
  /// The device is gone: fault, no session until the next onConnected().
  void onDisconnected(const std::string& why, double now_s);
  /// Bytes read from the device.
  void onBytes(const std::uint8_t* data, std::size_t size, double now_s);
  /// Timers: handshake retries, heartbeats, stale detection, stop repeats.
  /// Call often (the port calls it every few milliseconds).
  void poll(double now_s);

  // --- commands --------------------------------------------------------------
  /// Queues one kSetSpeeds (non-finite values: all zero). During a fault the
  /// zeros of the fault handling are sent instead and this is counted.
  void setWheelSpeeds(const std::array<double, kNumWheels>& setpoints_rad_s);
  /// Queues zero set points (also during a fault).
  void sendStop();
  /// Queues kSetGains and waits for its kAck: see ackReceived(). Returns the frame seq.
  std::uint16_t sendGains(const protocol::SetGainsMsg& gains);
  /// The kAck of the last sendGains(), once received.
  bool ackReceived(protocol::AckMsg& out) const;
  void cancelAckWait() { ack_wait_ = false; }

  // --- outputs -----------------------------------------------------------------
  bool hasSample() const { return !queue_.empty(); }
  /// Oldest undelivered sample.
  bool popSample(SensorSample& out);
  /// Bytes for the device, oldest first; the port writes what it can and
  /// reports it with txConsumed().
  const std::vector<std::uint8_t>& txPending() const { return tx_; }
  void txConsumed(std::size_t bytes);

  // --- state -------------------------------------------------------------------
  bool connected() const { return st_.connected; }
  bool sessionUp() const { return st_.session; }
  /// The robot's facts are known (first kInfo accepted).
  bool infoKnown() const { return have_info_; }
  const RobotInfo& robotInfo() const { return info_; }
  /// The first accepted kInfo (the robot's facts as the MCU sent them).
  const protocol::InfoMsg& mcuInfo() const { return first_info_; }
  /// The handshake's refusal (a protocol version mismatch), if any.
  const HandshakeRefusal& refusal() const { return refusal_; }
  const SerialStats& stats() const { return st_; }
  LinkStatus status() const;
  LinkProbe probe() const;
  std::uint16_t lastSetpointSeq() const { return last_setpoint_seq_; }
  std::uint16_t appliedSetpointSeq() const { return applied_setpoint_seq_; }
  /// The MCU's fault word (omni_protocol/faults.hpp), 0 until a kFaults
  /// arrived; faultsKnown() says whether one did (this boot).
  std::uint32_t mcuFaults() const { return st_.have_mcu_faults ? st_.mcu_faults.faults : 0u; }
  bool faultsKnown() const { return st_.have_mcu_faults; }

 private:
  template <class Msg>
  std::uint16_t send(const Msg& msg);
  void sendHello(double now_s);
  void raiseFault(const std::string& why, double now_s);
  void clearFault(const std::string& note, double now_s);
  void onFrame(const protocol::Frame& f, double now_s);
  void onInfo(const protocol::InfoMsg& im, double now_s);
  void onStatus(const protocol::StatusMsg& sm, double now_s);
  void onTelemetry(const protocol::TelemetryMsg& tm, double now_s);
  void onHeartbeatEcho(const protocol::HeartbeatEchoMsg& e, double now_s);
  void onAck(const protocol::AckMsg& a, double now_s);
  void onFaults(const protocol::FaultsMsg& fm);
  void noteReset(std::uint32_t new_boot);

  LinkSessionOptions opt_;
  RobotInfo info_{};
  SerialStats st_{};
  std::vector<std::uint8_t> tx_;
  std::uint16_t tx_seq_ = 0;
  std::uint16_t last_setpoint_seq_ = 0;
  std::uint16_t applied_setpoint_seq_ = 0;
  std::deque<SensorSample> queue_;

  // Handshake
  bool have_info_ = false;
  protocol::InfoMsg first_info_{};
  std::uint32_t hello_nonce_ = 0;
  double next_hello_s_ = 0.0;
  double hello_interval_s_ = 0.1;

  // Telemetry bookkeeping
  protocol::FrameParser parser_;
  protocol::SequenceTracker rx_seq_;
  double last_telemetry_s_ = 0.0;
  std::uint32_t last_mcu_time_raw_ = 0;
  std::uint64_t mcu_time_us_ = 0;     // unwrapped (this boot)
  std::int64_t stamp_offset_us_ = 0;  // reported stamp = mcu_time_us + offset
  std::int64_t last_stamp_us_ = 0;
  bool have_stamp_ = false;
  std::uint32_t host_seq_ = 0;
  std::array<std::uint32_t, kNumWheels> motor_offset_{};
  std::array<std::uint32_t, kNumFollowers> follower_offset_{};
  std::array<std::uint32_t, kNumWheels> last_motor_{};
  std::array<std::uint32_t, kNumFollowers> last_follower_{};
  bool rebase_pending_ = false;  // MCU reset: continue counters from the last reported values
  std::uint32_t motor_mask_ = 0xFFFFFFFFu, follower_mask_ = 0xFFFFu;

  // Faults, heartbeats
  double fault_since_s_ = 0.0;
  double next_stop_repeat_s_ = 0.0;
  double next_heartbeat_s_ = 0.0;
  double rtt_sum_s_ = 0.0;
  std::array<double, kRttWindow> rtt_ring_{};
  std::size_t rtt_next_ = 0;

  // Gains ack
  bool ack_wait_ = false;
  std::uint16_t ack_seq_ = 0;
  bool ack_have_ = false;
  protocol::AckMsg ack_{};
  HandshakeRefusal refusal_{};
};

}  // namespace serial
}  // namespace omni
