#include "omni_fw/firmware.hpp"

#include <algorithm>
#include <cmath>

#include "omni_protocol/faults.hpp"

namespace omni_fw {

namespace proto = omni::protocol;

namespace {

constexpr Real kTwoPi = Real(6.283185307179586);
constexpr Real kSpeedLsb = Real(proto::kSpeedLsbRadS);

std::uint32_t maskOf(unsigned bits) { return bits >= 32 ? 0xFFFFFFFFu : ((1u << bits) - 1u); }

/// A counter difference modulo 2^bits as a signed number (the shorter way round).
std::int32_t signedDelta(std::uint32_t now, std::uint32_t before, unsigned bits) {
  const std::uint32_t d = (now - before) & maskOf(bits);
  if (bits >= 32) return static_cast<std::int32_t>(d);
  const std::uint32_t half = 1u << (bits - 1u);
  return static_cast<std::int32_t>(d ^ half) - static_cast<std::int32_t>(half);
}

}  // namespace

Firmware::Pid::Config Firmware::pidConfig(const Config& c) {
  Pid::Config pc;
  pc.gains = {c.kp_v_per_rad_s, c.ti_s, c.td_s};
  pc.derivative_filter_tau_s = c.derivative_filter_tau_s;
  pc.output_min = -c.voltage_limit_v;
  pc.output_max = c.voltage_limit_v;
  pc.anti_windup = omni::AntiWindup::kClamping;
  return pc;
}

Firmware::Firmware(Hal& hal, const Config& config)
    : hal_(hal),
      config_(config),
      config_error_(validate(config)),
      pids_{Pid(pidConfig(config)), Pid(pidConfig(config)), Pid(pidConfig(config)),
            Pid(pidConfig(config))} {
  if (config_error_ == ConfigError::kNone) {
    dt_s_ = static_cast<Real>(config_.tick_period_us) / Real(1e6);
    counts_to_rad_s_ = kTwoPi / (static_cast<Real>(config_.motor_counts_per_rev) *
                                 static_cast<Real>(config_.speed_window_ticks) * dt_s_);
    motor_mask_ = maskOf(config_.motor_counter_bits);
    follower_mask_ = maskOf(config_.follower_counter_bits);
    // In double, once at boot: a float quotient like 32.9f / 0.002f may land
    // just below the whole number it stands for.
    max_speed_raw_ = static_cast<std::int16_t>(std::floor(
        static_cast<double>(config_.max_wheel_speed_rad_s) / proto::kSpeedLsbRadS + 1e-6));
    watchdog_ticks_ =
        (static_cast<std::uint64_t>(config_.watchdog_ms) * 1000u + config_.tick_period_us - 1u) /
        config_.tick_period_us;
    led_half_period_ticks_ = std::max<std::uint32_t>(1u, 125000u / config_.tick_period_us);
    runaway_.configure(config_);
  }
  bootState();
}

void Firmware::reboot(std::uint32_t boot_id) {
  config_.boot_id = boot_id;
  bootState();
}

void Firmware::bootState() {
  ticks_ = 0;
  last_setpoint_tick_ = 0;
  session_ = false;
  watchdog_stop_ = false;
  clamped_ = false;
  setpoint_seq_ = 0;
  tx_seq_ = 0;
  telemetry_ = proto::TelemetryMsg{};
  telemetry_count_ = 0;
  telemetry_due_ = status_due_ = false;
  counters_ = Counters{};
  tick_stats_ = TickStats{};
  parser_ = proto::FrameParser{};
  tx_head_ = tx_size_ = 0;
  telemetry_countdown_ = telemetryPeriod();
  status_countdown_ = statusPeriod();
  led_countdown_ = led_half_period_ticks_;
  led_phase_ = true;
  imu_new_ = false;
  imu_fault_ = false;
  runaway_.reset();  // a latched runaway clears only here: at boot or reboot
  runaway_wheels_ = 0;
  stop_hold_ = false;
  host_wants_faults_ = false;
  faults_sent_ = 0;
  // The counters read 0 at boot, whatever the timers hold (a reset without
  // power loss keeps them counting).
  for (int i = 0; i < kNumMotors; ++i) motor_base_[i] = hal_.motorCounter(i);
  for (int k = 0; k < kNumFollowers; ++k) follower_base_[k] = hal_.followerCounter(k);
  motor_counts_ = {};
  follower_counts_ = {};
  restartLoops();
  sendStatus();
  flushTx();
}

void Firmware::restartLoops() {
  setpoint_raw_ = {};
  for (int i = 0; i < kNumMotors; ++i) {
    pids_[i].reset();
    speed_rad_s_[i] = Real(0);
    output_v_[i] = Real(0);
    count_ring_[i].fill(motor_counts_[i]);
    hal_.setMotor(i, MotorCommand{});
  }
}

void Firmware::stopAndResetLoops() {
  for (int i = 0; i < kNumMotors; ++i)
    motor_counts_[i] = (hal_.motorCounter(i) - motor_base_[i]) & motor_mask_;
  restartLoops();
}

void Firmware::stopAndCutBridges() {
  stopAndResetLoops();
  stop_hold_ = true;
}

void Firmware::tick() {
  // The frames of the previous tick, if no poll() ran since: sent before
  // ticks_ moves on, as their stamps say.
  if (telemetry_due_ || status_due_) sendPending();
  const std::uint32_t start_us = hal_.microseconds();
  ++ticks_;
  readSensors();
  if (config_error_ == ConfigError::kNone) {
    runWatchdog();
    runLoops();
  } else {
    for (int i = 0; i < kNumMotors; ++i) hal_.setMotor(i, MotorCommand{});
  }
  // Count-downs, not ticks_ % period: a 64-bit division is a library call on
  // the Cortex-M4.
  if (--telemetry_countdown_ == 0) {
    telemetry_countdown_ = telemetryPeriod();
    packTelemetry();
  }
  if (--status_countdown_ == 0) {
    status_countdown_ = statusPeriod();
    status_due_ = true;  // sendStatus() in sendPending(), before ticks_ changes
  }
  blinkLed();
  hal_.kickWatchdog();
  tick_stats_.last_us = hal_.microseconds() - start_us;
  tick_stats_.max_us = std::max(tick_stats_.max_us, tick_stats_.last_us);
}

void Firmware::readSensors() {
  for (int i = 0; i < kNumMotors; ++i)
    motor_counts_[i] = (hal_.motorCounter(i) - motor_base_[i]) & motor_mask_;
  for (int k = 0; k < kNumFollowers; ++k)
    follower_counts_[k] =
        static_cast<std::uint16_t>((hal_.followerCounter(k) - follower_base_[k]) & follower_mask_);
  ImuRaw sample;
  switch (hal_.readImu(sample)) {
    case ImuStatus::kNewSample:
      imu_ = sample;
      imu_new_ = true;
      imu_fault_ = false;
      break;
    case ImuStatus::kFault:
      imu_fault_ = true;
      break;
    case ImuStatus::kNoNewSample:
      break;
  }
}

void Firmware::runWatchdog() {
  // Only SET_SPEEDS feeds it (docs/serial_protocol.md, session 4): a host
  // whose control loop hangs while its I/O thread lives still stops the robot.
  if (ticks_ - last_setpoint_tick_ < watchdog_ticks_) return;
  bool moving = false;
  for (const std::int16_t v : setpoint_raw_) moving = moving || v != 0;
  if (moving) {
    setpoint_raw_ = {};
    ++counters_.watchdog_trips;
  }
  // From here to the next SET_SPEEDS the bridges are cut (runLoops): the
  // stop must not rest on the loops, whose gains or sensors may be wrong.
  watchdog_stop_ = true;
}

void Firmware::cutBridge(int wheel) {
  pids_[wheel].reset();
  output_v_[wheel] = Real(0);
  hal_.setMotor(wheel, MotorCommand{});
}

void Firmware::runLoops() {
  // Speed = encoder count difference over the window, as the paper's motor
  // slave measures it; the loop then runs on that estimate.
  const std::size_t window = config_.speed_window_ticks;
  ring_head_ = (ring_head_ + 1) % (window + 1);
  const std::size_t oldest = (ring_head_ + 1) % (window + 1);
  // The robot is told to stop: every set point zero, or the bridges cut.
  bool stop = true;
  for (const std::int16_t v : setpoint_raw_) stop = stop && v == 0;
  stop = stop || bridgeCut();
  for (int i = 0; i < kNumMotors; ++i) {
    count_ring_[i][ring_head_] = motor_counts_[i];
    const std::int32_t delta =
        signedDelta(motor_counts_[i], count_ring_[i][oldest], config_.motor_counter_bits);
    speed_rad_s_[i] = static_cast<Real>(delta) * counts_to_rad_s_;
    runaway_wheels_ = runaway_.update(i, static_cast<Real>(setpoint_raw_[i]) * kSpeedLsb,
                                      speed_rad_s_[i], stop);
  }
  for (int i = 0; i < kNumMotors; ++i) {
    if (bridgeCut()) {
      cutBridge(i);
      continue;
    }
    const Real u =
        pids_[i].update(static_cast<Real>(setpoint_raw_[i]) * kSpeedLsb, speed_rad_s_[i], dt_s_);
    output_v_[i] = u;
    MotorCommand cmd;
    cmd.duty = static_cast<float>(std::min(Real(1), std::abs(u) / config_.supply_voltage_v));
    cmd.reverse = u < Real(0);
    hal_.setMotor(i, cmd);
  }
}

Real Firmware::setpointRadS(int wheel) const {
  return static_cast<Real>(setpoint_raw_[static_cast<std::size_t>(wheel)]) * kSpeedLsb;
}

std::uint16_t Firmware::flags() const {
  std::uint16_t f = 0;
  if (imu_new_) f |= proto::kFlagImuNew;
  if (watchdog_stop_) f |= proto::kFlagWatchdogStop;
  if (clamped_) f |= proto::kFlagSetpointClamped;
  if (imu_fault_ || config_error_ != ConfigError::kNone) f |= proto::kFlagPlantFault;
  if (runaway_wheels_ != 0) f |= proto::kFlagPlantFault;
  return f;
}

std::uint32_t Firmware::faultWord() const {
  std::uint32_t w = hal_.boardFaults() & proto::kBoardFaultMask;
  if (imu_fault_) w |= proto::kFaultImuMissing;
  if (counters_.tick_overruns != 0) w |= proto::kFaultTickOverrun;
  if (config_error_ != ConfigError::kNone) w |= proto::kFaultConfigError;
  for (int i = 0; i < kNumMotors; ++i) {
    if ((runaway_wheels_ >> i) & 1u) w |= proto::runawayFaultBit(i);
  }
  return w;
}

void Firmware::packTelemetry() {
  proto::TelemetryMsg& t = telemetry_;
  t.mcu_time_us = mcuTimeUs();
  t.motor_counts = motor_counts_;
  t.follower_counts = follower_counts_;
  for (int i = 0; i < kNumMotors; ++i)
    t.wheel_speed_raw[i] = proto::toRaw16(speed_rad_s_[i], kSpeedLsb);
  t.accel_raw = imu_.accel;
  t.gyro_raw = imu_.gyro;
  t.mag_raw = imu_.mag;
  t.flags = flags();
  t.setpoint_seq = setpoint_seq_;
  imu_new_ = false;
  ++telemetry_count_;
  telemetry_due_ = session_;
}

void Firmware::sendPending() {
  // The order tick() sent them in: TELEMETRY, then STATUS.
  if (telemetry_due_) {
    telemetry_due_ = false;
    send(telemetry_);
    // A new fault goes out with the next TELEMETRY (10 ms), not only with
    // the 2 Hz STATUS: a runaway or a lost IMU reaches the host at once.
    if (host_wants_faults_ && faultWord() != faults_sent_) sendFaults();
  }
  if (status_due_) {
    status_due_ = false;
    sendStatus();
  }
  flushTx();
}

void Firmware::sendStatus() {
  updateRxCounters();
  proto::StatusMsg s;
  s.boot_id = config_.boot_id;
  s.mcu_time_us = mcuTimeUs();
  s.flags = static_cast<std::uint16_t>((flags() & ~proto::kFlagImuNew) |
                                       (session_ ? 0 : proto::kFlagNoSession));
  s.rx_frames_ok = counters_.rx_frames_ok;
  s.rx_crc_errors = counters_.rx_crc_errors;
  s.rx_framing_errors = counters_.rx_framing_errors;
  s.watchdog_trips = counters_.watchdog_trips;
  s.tx_overflows = counters_.tx_overflows;
  send(s);
  sendFaults();
}

void Firmware::sendFaults() {
  // Only to a host that asked (docs/serial_protocol.md, FAULTS): an older
  // host would drop the unknown type and count it as a lost frame.
  if (!session_ || !host_wants_faults_) return;
  proto::FaultsMsg m;
  m.boot_id = config_.boot_id;
  m.faults = faultWord();
  m.tick_overruns = counters_.tick_overruns;
  m.config_error = static_cast<std::uint8_t>(config_error_);
  m.runaway_wheels = runaway_wheels_;
  faults_sent_ = m.faults;
  send(m);
}

void Firmware::blinkLed() {
  // Solid on a fault; 4 Hz without a session, 1 Hz in one.
  if (--led_countdown_ == 0) {
    led_countdown_ = session_ ? 4u * led_half_period_ticks_ : led_half_period_ticks_;
    led_phase_ = !led_phase_;
  }
  const bool on = (flags() & proto::kFlagPlantFault) != 0 || led_phase_;
  if (on != led_on_) {
    led_on_ = on;
    hal_.setStatusLed(on);
  }
}

// --- commands ------------------------------------------------------------------

bool Firmware::commandSpeeds(const std::array<std::int16_t, kNumMotors>& speed_raw,
                             std::uint16_t seq) {
  bool clamped = false;
  const std::int16_t lim = max_speed_raw_;
  for (int i = 0; i < kNumMotors; ++i) {
    std::int16_t v = speed_raw[i];
    if (v > lim || v < -lim) {
      v = v > 0 ? lim : static_cast<std::int16_t>(-lim);
      clamped = true;
    }
    setpoint_raw_[i] = v;
  }
  if (config_error_ != ConfigError::kNone) setpoint_raw_ = {};
  clamped_ = clamped;
  setpoint_seq_ = seq;
  last_setpoint_tick_ = ticks_;
  watchdog_stop_ = false;
  stop_hold_ = false;
  ++counters_.setpoints_applied;
  if (clamped) ++counters_.setpoints_clamped;
  return clamped;
}

bool Firmware::atRest() const {
  for (int i = 0; i < kNumMotors; ++i) {
    if (setpoint_raw_[i] != 0 || !(std::abs(speed_rad_s_[i]) <= config_.at_rest_rad_s))
      return false;
  }
  return true;
}

proto::AckResult Firmware::setGains(Real kp, Real ti_s, Real td_s) {
  const Pid::Gains gains{kp, ti_s, td_s};
  // The one gain check (wheel_loop_check.hpp): the same the host applies.
  if (checkWheelGains(static_cast<double>(kp), static_cast<double>(ti_s),
                      static_cast<double>(td_s),
                      wheelLoopModel(config_)) != WheelGainCheck::kOk ||
      omni::checkPidGains(gains) != omni::PidParam::kNone)
    return proto::AckResult::kBadValue;
  if (config_error_ != ConfigError::kNone || !atRest()) return proto::AckResult::kBusy;
  for (Pid& pid : pids_) pid.setGains(gains);  // cannot fail: checked above
  config_.kp_v_per_rad_s = kp;
  config_.ti_s = ti_s;
  config_.td_s = td_s;
  ++counters_.gain_changes;
  return proto::AckResult::kOk;
}

// --- UART session --------------------------------------------------------------

void Firmware::poll() {
  // First the frames of the last tick: replies to the bytes read below follow
  // them on the wire, as they did when tick() sent its frames itself.
  sendPending();
  std::uint8_t buf[64];
  for (;;) {
    const std::size_t n = hal_.uartRead(buf, sizeof buf);
    if (n == 0) break;
    for (std::size_t i = 0; i < n; ++i) {
      if (parser_.push(buf[i])) handle(parser_.frame());
    }
  }
  updateRxCounters();
  flushTx();
}

void Firmware::updateRxCounters() {
  const proto::ParserCounters& c = parser_.counters();
  counters_.rx_frames_ok = static_cast<std::uint16_t>(c.frames_ok);
  counters_.rx_crc_errors = static_cast<std::uint16_t>(c.crc_errors);
  counters_.rx_framing_errors =
      static_cast<std::uint16_t>(c.cobs_errors + c.oversize + c.unknown_type + c.bad_size);
}

void Firmware::handle(const proto::Frame& f) {
  switch (static_cast<proto::MsgType>(f.type)) {
    case proto::MsgType::kHello:
      onHello(f);
      return;
    case proto::MsgType::kSetSpeeds: {
      proto::SetSpeedsMsg m;
      if (session_ && proto::unpack(f, m)) commandSpeeds(m.speed_raw, f.seq);
      return;
    }
    case proto::MsgType::kSetGains: {
      proto::SetGainsMsg g;
      if (!session_ || !proto::unpack(f, g)) return;
      const proto::AckResult r =
          setGains(static_cast<Real>(g.kp), static_cast<Real>(g.ti_s), static_cast<Real>(g.td_s));
      send(proto::AckMsg{f.type, f.seq, static_cast<std::uint8_t>(r)});
      return;
    }
    case proto::MsgType::kHeartbeat: {
      proto::HeartbeatMsg h;
      if (!proto::unpack(f, h)) return;
      send(proto::HeartbeatEchoMsg{h.host_time_us, mcuTimeUs()});
      return;
    }
    default:
      return;  // MCU -> host types are not for us
  }
}

void Firmware::onHello(const proto::Frame& f) {
  proto::HelloMsg h;
  if (!proto::unpack(f, h)) return;
  if (h.version != proto::kProtocolVersion) {
    send(proto::AckMsg{f.type, f.seq, static_cast<std::uint8_t>(proto::AckResult::kBadVersion)});
    return;
  }
  session_ = true;
  host_wants_faults_ = (h.capabilities & proto::kCapFaults) != 0;
  proto::InfoMsg im;
  im.firmware_major = kFirmwareVersionMajor;
  im.firmware_minor = kFirmwareVersionMinor;
  im.motor_counter_bits = config_.motor_counter_bits;
  im.follower_counter_bits = config_.follower_counter_bits;
  im.watchdog_ms = config_.watchdog_ms;
  im.telemetry_period_us = config_.telemetry_period_ticks * config_.tick_period_us;
  im.motor_counts_per_rev = config_.motor_counts_per_rev;
  im.follower_counts_per_rev = config_.follower_counts_per_rev;
  im.boot_id = config_.boot_id;
  im.host_nonce = h.host_nonce;
  send(im);
  sendFaults();  // at once: a host must know a fault before it drives
}

template <class Msg>
void Firmware::send(const Msg& m) {
  proto::WireFrame w;
  if (!proto::encodeMessage(m, tx_seq_++, w)) return;
  // Line idle: lead with a delimiter, so a frame whose end was lost before
  // the gap cannot swallow this one (docs/serial_protocol.md, framing).
  const std::size_t lead = tx_size_ == 0 ? 1u : 0u;
  if (tx_size_ + lead + w.size > tx_.size()) {
    ++counters_.tx_overflows;
    return;
  }
  auto put = [&](std::uint8_t b) {
    tx_[(tx_head_ + tx_size_) % tx_.size()] = b;
    ++tx_size_;
  };
  if (lead) put(0x00);
  for (std::size_t i = 0; i < w.size; ++i) put(w.bytes[i]);
}

void Firmware::flushTx() {
  while (tx_size_ > 0) {
    const std::size_t chunk = std::min(tx_size_, tx_.size() - tx_head_);
    const std::size_t n = std::min(chunk, hal_.uartWrite(tx_.data() + tx_head_, chunk));
    tx_head_ = (tx_head_ + n) % tx_.size();
    tx_size_ -= n;
    if (n < chunk) break;
  }
}

}  // namespace omni_fw
