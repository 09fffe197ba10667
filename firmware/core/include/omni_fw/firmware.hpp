/// @file firmware.hpp
/// @brief The master microcontroller's behaviour, in one portable object:
///        four wheel speed loops (omni::BasicPid<Real>, ideal form), set-point
///        clamping, the motor watchdog, counters with their widths, telemetry
///        and status scheduling, and the MCU side of protocol v1
///        (docs/serial_protocol.md). The STM32 board, the simulator
///        (omni::sim::SimRobot) and the emulator (`omni mcu-emulator`) run it
///        through their Hal.
///
/// C++17, no heap, no exceptions, no RTTI; all storage is inside the object.
///
/// Use:
///   omni_fw::Firmware fw(hal, config);   // boots: motors off, counters at 0
///   every tick_period_us:  fw.tick();    // timer interrupt or paced main loop
///   in the main loop:      fw.poll();    // the tick's frames, then UART bytes -> frames -> replies
///   (a board without a UART session: fw.sendPending() after each fw.tick())
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "omni_core/basic_pid.hpp"
#include "omni_fw/config.hpp"
#include "omni_fw/hal.hpp"
#include "omni_fw/runaway_detector.hpp"
#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"

namespace omni_fw {

/// Counters of the MCU since boot (wrapping as the protocol's STATUS fields).
struct Counters {
  std::uint16_t rx_frames_ok = 0;
  std::uint16_t rx_crc_errors = 0;
  std::uint16_t rx_framing_errors = 0;  ///< COBS, oversize, unknown type, wrong size
  std::uint16_t watchdog_trips = 0;     ///< times the watchdog stopped moving wheels
  std::uint16_t tx_overflows = 0;       ///< frames dropped: the TX buffer was full
  std::uint32_t setpoints_applied = 0;  ///< SET_SPEEDS (or direct commands) taken
  std::uint32_t setpoints_clamped = 0;  ///< of those, how many had a wheel clamped
  std::uint32_t gain_changes = 0;       ///< SET_GAINS accepted
  std::uint32_t tick_overruns = 0;      ///< ticks the board's main loop dropped (noteMissedTicks)
};

/// Execution figures of tick() (Hal::microseconds()).
struct TickStats {
  std::uint32_t last_us = 0;
  std::uint32_t max_us = 0;
};

class Firmware {
 public:
  /// Boots with `config`. An invalid config (validate() != kNone) leaves the
  /// motors off for good and reports PLANT_FAULT; configError() says which.
  Firmware(Hal& hal, const Config& config);
  Firmware(const Firmware&) = delete;
  Firmware& operator=(const Firmware&) = delete;

  /// One control period: reads the encoders and the IMU, runs the watchdog
  /// and the four loops, drives the motors, fills the TELEMETRY snapshot and
  /// marks TELEMETRY/STATUS due, kicks the hardware watchdog, blinks the LED.
  /// It encodes no frame (CRC, COBS and the TX copy of a TELEMETRY cost
  /// ~3,600 instructions on the Cortex-M4, ~5,200 with a STATUS; see
  /// docs/firmware.md): the next poll() or sendPending() does, with the
  /// tick's time stamps. Only if neither ran since the last tick does tick()
  /// send the frames still due first, so none is lost.
  void tick();
  /// Sends what the last tick() marked due (TELEMETRY in a session, then
  /// STATUS, as tick() used to), then takes the UART bytes the Hal has,
  /// handles every complete frame, flushes the TX buffer. Cheap when there is
  /// nothing to do. The board's main loop runs it after every tick().
  void poll();
  /// Encodes and queues the frames the last tick() marked due and flushes
  /// the TX buffer, without reading the UART: for a board that runs tick()
  /// alone (the simulator's SITL calls it right after each tick()).
  void sendPending();
  /// The board's main loop dropped `n` ticks (it ran too late to catch up);
  /// counted in counters().tick_overruns.
  void noteMissedTicks(std::uint32_t n) { counters_.tick_overruns += n; }
  /// An MCU reset without power loss: RAM state cleared, `boot_id` new,
  /// session closed, counters and clock restart at 0 (as at power-up).
  void reboot(std::uint32_t boot_id);

  // --- the commands of the protocol session, for a direct caller too --------
  // (the simulator drives the core through these, the UART session calls
  // them for SET_SPEEDS and SET_GAINS: one behaviour, one place).

  /// New wheel set points in protocol units (LSB 0.002 rad/s). Clamps each to
  /// +-max_wheel_speed_rad_s (flag SETPOINT_CLAMPED until the next set
  /// point), feeds the watchdog, clears WATCHDOG_STOP. `seq` is reported back
  /// in TELEMETRY.setpoint_seq. Returns true if any wheel was clamped.
  bool commandSpeeds(const std::array<std::int16_t, kNumMotors>& speed_raw, std::uint16_t seq);
  /// New gains for all four loops, kept across the loops' state (nothing is
  /// rebuilt). kBadValue unless checkWheelGains accepts them on this config's
  /// wheel model (a loop stable with margin: omni_fw/wheel_loop_check.hpp);
  /// kBusy unless every set point is 0 and every wheel is at rest.
  omni::protocol::AckResult setGains(Real kp_v_per_rad_s, Real ti_s, Real td_s);
  /// Stops the wheels at once and clears the loops (set points 0, integrators
  /// and speed windows reset at the current counts); counters keep counting.
  /// The simulator calls it when it moves the robot (SimRobot::resetPose: the
  /// robot is put down at rest and the loops hold it there).
  void stopAndResetLoops();
  /// The stop: stopAndResetLoops(), and the bridges stay at duty 0 until the
  /// next SET_SPEEDS (the loops do not brake: a stop must not rest on their
  /// gains). The emulator's stop (SIGTERM, end of --duration) uses it.
  void stopAndCutBridges();

  // --- state -------------------------------------------------------------------
  /// The last TELEMETRY packed (every telemetry_period_ticks, in a session or
  /// not) and how many have been packed since boot.
  const omni::protocol::TelemetryMsg& lastTelemetry() const { return telemetry_; }
  std::uint32_t telemetryCount() const { return telemetry_count_; }
  /// Current flags (protocol Flags bits; IMU_NEW refers to the next telemetry).
  std::uint16_t flags() const;
  /// The fault word of FAULTS (omni_protocol/faults.hpp): the board's bits
  /// (Hal::boardFaults()), IMU missing, tick overruns, configuration error,
  /// runaway wheels.
  std::uint32_t faultWord() const;
  /// The host's kHello asked for FAULTS (HelloCapability kCapFaults).
  bool hostWantsFaults() const { return host_wants_faults_; }
  std::uint64_t ticks() const { return ticks_; }
  std::uint32_t mcuTimeUs() const {
    return static_cast<std::uint32_t>(ticks_ * config_.tick_period_us);
  }
  bool inSession() const { return session_; }
  std::uint32_t bootId() const { return config_.boot_id; }
  const Counters& counters() const { return counters_; }
  const TickStats& tickStats() const { return tick_stats_; }
  ConfigError configError() const { return config_error_; }
  const Config& config() const { return config_; }
  /// Set point in force (after clamping and the watchdog) and the loops'
  /// speed estimate, wheel i [rad/s].
  Real setpointRadS(int wheel) const;
  Real measuredRadS(int wheel) const { return speed_rad_s_[static_cast<std::size_t>(wheel)]; }
  /// Last loop output, wheel i [V] (signed; the Hal got duty and direction).
  Real outputV(int wheel) const { return output_v_[static_cast<std::size_t>(wheel)]; }

  /// Wheels whose runaway fault is latched (bit i: wheel i; RunawayDetector).
  /// Non-zero: all four bridges at duty 0 and PLANT_FAULT until reboot.
  std::uint8_t runawayWheels() const { return runaway_wheels_; }
  /// True while the bridges are cut whatever the loops say: the watchdog has
  /// tripped (until the next SET_SPEEDS) or a runaway is latched.
  bool bridgeCut() const { return watchdog_stop_ || stop_hold_ || runaway_wheels_ != 0; }

  /// Bytes waiting in the TX buffer for the UART.
  std::size_t txQueued() const { return tx_size_; }

  static constexpr std::size_t kTxBufferBytes = 512;  ///< as a UART TX ring on the MCU

 private:
  using Pid = omni::BasicPid<Real>;

  void bootState();
  void readSensors();
  void runWatchdog();
  void runLoops();
  void packTelemetry();
  void sendStatus();
  void sendFaults();
  void blinkLed();
  void handle(const omni::protocol::Frame& frame);
  void onHello(const omni::protocol::Frame& frame);
  template <class Msg>
  void send(const Msg& message);
  void flushTx();
  void updateRxCounters();
  void restartLoops();
  void cutBridge(int wheel);
  bool atRest() const;
  /// Schedule periods; a configuration fault keeps STATUS (and a telemetry
  /// for a direct reader) going at the defaults.
  std::uint32_t telemetryPeriod() const {
    return config_error_ == ConfigError::kNone ? config_.telemetry_period_ticks : 10u;
  }
  std::uint32_t statusPeriod() const {
    return config_error_ == ConfigError::kNone ? config_.status_period_ticks : 500u;
  }
  static Pid::Config pidConfig(const Config& c);

  Hal& hal_;
  Config config_;
  ConfigError config_error_ = ConfigError::kNone;
  Real dt_s_ = Real(0.001);
  Real counts_to_rad_s_ = Real(0);  // 2 pi / (counts_per_rev * window * dt)
  std::uint32_t motor_mask_ = 0xFFFFFFFFu;
  std::uint32_t follower_mask_ = 0xFFFFu;
  std::int16_t max_speed_raw_ = 0;
  std::uint64_t watchdog_ticks_ = 500;
  std::uint32_t led_half_period_ticks_ = 500;
  std::uint32_t telemetry_countdown_ = 1;  // ticks to the next TELEMETRY
  std::uint32_t status_countdown_ = 1;     // ticks to the next STATUS
  std::uint32_t led_countdown_ = 1;        // ticks to the next LED toggle
  bool led_phase_ = true;
  bool led_on_ = false;

  // Loops.
  std::array<Pid, kNumMotors> pids_;
  std::array<std::int16_t, kNumMotors> setpoint_raw_{};
  std::array<Real, kNumMotors> speed_rad_s_{};
  std::array<Real, kNumMotors> output_v_{};
  static constexpr std::size_t kMaxWindow = 64;
  std::array<std::array<std::uint32_t, kMaxWindow + 1>, kNumMotors> count_ring_{};
  std::size_t ring_head_ = 0;
  RunawayDetector runaway_{};
  std::uint8_t runaway_wheels_ = 0;
  bool stop_hold_ = false;  // stopAndCutBridges() until the next SET_SPEEDS

  // Sensors (masked to their widths; counted from the values at boot).
  std::array<std::uint32_t, kNumMotors> motor_base_{};
  std::array<std::uint32_t, kNumFollowers> follower_base_{};
  std::array<std::uint32_t, kNumMotors> motor_counts_{};
  std::array<std::uint16_t, kNumFollowers> follower_counts_{};
  ImuRaw imu_{};
  bool imu_new_ = false;
  bool imu_fault_ = false;
  bool host_wants_faults_ = false;   // the session's kHello set kCapFaults
  std::uint32_t faults_sent_ = 0;    // the fault word of the last FAULTS sent

  // Session and schedule.
  std::uint64_t ticks_ = 0;
  std::uint64_t last_setpoint_tick_ = 0;
  bool session_ = false;
  bool watchdog_stop_ = false;
  bool clamped_ = false;
  std::uint16_t setpoint_seq_ = 0;
  std::uint16_t tx_seq_ = 0;
  omni::protocol::TelemetryMsg telemetry_{};
  std::uint32_t telemetry_count_ = 0;
  bool telemetry_due_ = false;  // telemetry_ still to be sent (tick() -> sendPending())
  bool status_due_ = false;     // a STATUS still to be sent, stamped at ticks_
  Counters counters_{};
  TickStats tick_stats_{};

  // UART.
  omni::protocol::FrameParser parser_{};
  std::array<std::uint8_t, kTxBufferBytes> tx_{};
  std::size_t tx_head_ = 0;  // next byte to send
  std::size_t tx_size_ = 0;  // bytes queued
};

}  // namespace omni_fw
