#include "omni_serial/link_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace omni {
namespace serial {

namespace {

/// The heartbeat's 32-bit microsecond time stamp (wraps every 71.6 min; the
/// round trip is taken modulo 2^32).
std::uint32_t micros(double now_s) {
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::max(0.0, now_s) * 1e6));
}

}  // namespace

LinkSession::LinkSession(const LinkSessionOptions& options) : opt_(options) {
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("serial: ") + name + " = " + std::to_string(v) +
                                  ": allowed (0, inf)");
    }
  };
  positive("stale_timeout_s", opt_.stale_timeout_s);
  positive("heartbeat_period_s", opt_.heartbeat_period_s);
  positive("hello_retry_s", opt_.hello_retry_s);
  positive("hello_retry_max_s", opt_.hello_retry_max_s);
  positive("stop_repeat_s", opt_.stop_repeat_s);
  if (opt_.queue_capacity == 0)
    throw std::invalid_argument("serial: queue_capacity = 0: allowed >= 1");
  hello_interval_s_ = opt_.hello_retry_s;
}

// --- transport ----------------------------------------------------------------

void LinkSession::onConnected(double now_s) {
  tx_.clear();
  parser_.reset();
  st_.connected = true;
  st_.session = false;
  if (st_.device_losses > 0) ++st_.reconnects;
  hello_interval_s_ = opt_.hello_retry_s;
  next_hello_s_ = now_s;
  next_heartbeat_s_ = now_s;
}

void LinkSession::onDisconnected(const std::string& why, double now_s) {
  tx_.clear();
  st_.connected = false;
  st_.session = false;
  ++st_.device_losses;
  raiseFault("device lost (" + why + "): reconnecting", now_s);
}

void LinkSession::onBytes(const std::uint8_t* data, std::size_t size, double now_s) {
  parser_.feed(data, size, [this, now_s](const protocol::Frame& f) { onFrame(f, now_s); });
  st_.parser = parser_.counters();
}

void LinkSession::poll(double now_s) {
  if (!st_.connected) return;
  // Handshake until a session exists; while faulted keep asking, so a
  // microcontroller that reset during the outage is found (its INFO carries
  // a new boot_id).
  if ((!st_.session || st_.fault) && now_s >= next_hello_s_) {
    sendHello(now_s);
    next_hello_s_ = now_s + hello_interval_s_;
    hello_interval_s_ =
        std::min(st_.session ? 0.25 : opt_.hello_retry_max_s, hello_interval_s_ * 2.0);
  }
  if (now_s >= next_heartbeat_s_) {
    protocol::HeartbeatMsg hb;
    hb.host_time_us = micros(now_s);
    send(hb);
    ++st_.heartbeats_sent;
    next_heartbeat_s_ = now_s + opt_.heartbeat_period_s;
  }
  if (st_.session && !st_.fault && now_s - last_telemetry_s_ > opt_.stale_timeout_s) {
    ++st_.stale_events;
    char buf[128];
    std::snprintf(buf, sizeof buf, "telemetry stale (none for %.0f ms): wheels commanded to stop",
                  1e3 * (now_s - last_telemetry_s_));
    raiseFault(buf, now_s);
    hello_interval_s_ = opt_.hello_retry_s;
    next_hello_s_ = now_s;
  }
  if (st_.fault && now_s >= next_stop_repeat_s_) {
    sendStop();
    next_stop_repeat_s_ = now_s + opt_.stop_repeat_s;
  }
}

// --- transmit -------------------------------------------------------------------

template <class Msg>
std::uint16_t LinkSession::send(const Msg& msg) {
  const std::uint16_t seq = tx_seq_++;
  protocol::WireFrame w;
  if (!protocol::encodeMessage(msg, seq, w)) return seq;
  if (!st_.connected || tx_.size() + w.size + 1 > opt_.tx_capacity) {
    ++st_.tx_dropped;
    return seq;
  }
  if (tx_.empty()) tx_.push_back(0x00);  // leading delimiter: resync after a lost one
  tx_.insert(tx_.end(), w.bytes.begin(), w.bytes.begin() + static_cast<std::ptrdiff_t>(w.size));
  ++st_.frames_tx;
  return seq;
}

void LinkSession::txConsumed(std::size_t bytes) {
  tx_.erase(tx_.begin(), tx_.begin() + static_cast<std::ptrdiff_t>(std::min(bytes, tx_.size())));
}

void LinkSession::sendStop() {
  if (!st_.connected || !opt_.send_setpoints) return;
  last_setpoint_seq_ = send(protocol::SetSpeedsMsg{});
}

void LinkSession::sendHello(double now_s) {
  protocol::HelloMsg h;
  hello_nonce_ = micros(now_s) ^ 0x5A5A0000u ^ static_cast<std::uint32_t>(st_.handshakes);
  h.host_nonce = hello_nonce_;
  h.version = opt_.hello_version;
  if (opt_.request_faults) h.capabilities = protocol::kCapFaults;
  send(h);
}

void LinkSession::setWheelSpeeds(const std::array<double, kNumWheels>& setpoints_rad_s) {
  const std::array<double, kNumWheels>& sp = setpoints_rad_s;
  if (st_.fault) {
    ++st_.setpoints_overridden;  // zeros are being sent by the fault handling
    return;
  }
  if (!opt_.send_setpoints) return;
  protocol::SetSpeedsMsg msg;
  bool finite = true;
  for (double v : sp) finite = finite && std::isfinite(v);
  if (finite) {
    for (int i = 0; i < kNumWheels; ++i) msg.speed_raw[i] = protocol::speedToRaw(sp[i]);
  } else {
    st_.message = "non-finite wheel set point rejected: wheels stopped";
  }
  last_setpoint_seq_ = send(msg);
  ++st_.setpoints_sent;
  st_.stopped_by_host = false;
}

std::uint16_t LinkSession::sendGains(const protocol::SetGainsMsg& gains) {
  ack_wait_ = true;
  ack_have_ = false;
  ack_seq_ = send(gains);
  return ack_seq_;
}

bool LinkSession::ackReceived(protocol::AckMsg& out) const {
  if (!ack_have_) return false;
  out = ack_;
  return true;
}

// --- faults -----------------------------------------------------------------------

void LinkSession::raiseFault(const std::string& why, double now_s) {
  if (!st_.fault) fault_since_s_ = now_s;
  st_.fault = true;
  st_.stopped_by_host = true;
  st_.message = why;
  sendStop();
  next_stop_repeat_s_ = now_s + opt_.stop_repeat_s;
}

void LinkSession::clearFault(const std::string& note, double now_s) {
  if (!st_.fault) return;
  st_.fault = false;
  char buf[64];
  std::snprintf(buf, sizeof buf, " after %.0f ms", 1e3 * (now_s - fault_since_s_));
  st_.message = "recovered: " + note + buf + " (wheels held at zero until the next set point)";
}

// --- receive ------------------------------------------------------------------------

void LinkSession::onFrame(const protocol::Frame& f, double now_s) {
  rx_seq_.update(f.seq);
  st_.frames_lost = rx_seq_.lost();
  switch (static_cast<protocol::MsgType>(f.type)) {
    case protocol::MsgType::kInfo: {
      protocol::InfoMsg im;
      if (protocol::unpack(f, im)) onInfo(im, now_s);
      break;
    }
    case protocol::MsgType::kTelemetry: {
      protocol::TelemetryMsg tm;
      if (protocol::unpack(f, tm)) onTelemetry(tm, now_s);
      break;
    }
    case protocol::MsgType::kStatus: {
      protocol::StatusMsg sm;
      if (protocol::unpack(f, sm)) onStatus(sm, now_s);
      break;
    }
    case protocol::MsgType::kHeartbeatEcho: {
      protocol::HeartbeatEchoMsg e;
      if (protocol::unpack(f, e)) onHeartbeatEcho(e, now_s);
      break;
    }
    case protocol::MsgType::kAck: {
      protocol::AckMsg a;
      if (protocol::unpack(f, a)) onAck(a, now_s);
      break;
    }
    case protocol::MsgType::kFaults: {
      protocol::FaultsMsg fm;
      if (protocol::unpack(f, fm)) onFaults(fm);
      break;
    }
    default:
      break;  // host-bound types only; anything else is ignored
  }
}

void LinkSession::onAck(const protocol::AckMsg& a, double now_s) {
  if (a.acked_type == static_cast<std::uint8_t>(protocol::MsgType::kHello) &&
      a.result == static_cast<std::uint8_t>(protocol::AckResult::kBadVersion)) {
    refusal_.refused = refusal_.hello_refused = true;
    raiseFault("the MCU refused protocol version " + std::to_string(opt_.hello_version) +
                   " (ACK bad version)",
               now_s);
    return;
  }
  if (ack_wait_ && a.acked_seq == ack_seq_) {
    ack_ = a;
    ack_have_ = true;
  }
}

void LinkSession::onFaults(const protocol::FaultsMsg& fm) {
  // A word of another boot (a reset the host has not seen yet) is not this
  // boot's: the next kInfo/kStatus re-bases, and the new boot sends its own.
  if (have_info_ && fm.boot_id != st_.boot_id) return;
  st_.mcu_faults = fm;
  st_.have_mcu_faults = true;
}

void LinkSession::onHeartbeatEcho(const protocol::HeartbeatEchoMsg& e, double now_s) {
  const double rtt = static_cast<std::uint32_t>(micros(now_s) - e.host_time_us) * 1e-6;
  if (!(rtt < 10.0)) return;  // not one of ours (or a wrapped clock)
  st_.rtt_last_s = rtt;
  st_.rtt_min_s = st_.rtt_count == 0 ? rtt : std::min(st_.rtt_min_s, rtt);
  st_.rtt_max_s = std::max(st_.rtt_max_s, rtt);
  rtt_sum_s_ += rtt;
  ++st_.rtt_count;
  st_.rtt_mean_s = rtt_sum_s_ / static_cast<double>(st_.rtt_count);
  rtt_ring_[rtt_next_] = rtt;
  rtt_next_ = (rtt_next_ + 1) % kRttWindow;
}

void LinkSession::onInfo(const protocol::InfoMsg& im, double now_s) {
  if (im.host_nonce != hello_nonce_) return;  // a late reply to an older HELLO
  if (im.version != protocol::kProtocolVersion) {
    refusal_.refused = true;
    refusal_.mcu_version = im.version;
    raiseFault("protocol version mismatch: MCU speaks " + std::to_string(im.version) + ", host " +
                   std::to_string(protocol::kProtocolVersion),
               now_s);
    return;
  }
  if (im.motor_counter_bits < 2 || im.motor_counter_bits > 32 || im.follower_counter_bits < 2 ||
      im.follower_counter_bits > 16 || im.telemetry_period_us == 0 ||
      im.motor_counts_per_rev == 0 || im.follower_counts_per_rev == 0) {
    raiseFault("MCU reported invalid robot facts in its INFO frame", now_s);
    return;
  }
  if (!have_info_) {
    first_info_ = im;
    have_info_ = true;
    info_.backend = "serial";
    info_.sample_period_s = im.telemetry_period_us * 1e-6;
    info_.motor_counter_bits = im.motor_counter_bits;
    info_.follower_counter_bits = im.follower_counter_bits;
    info_.motor_counts_per_rev = im.motor_counts_per_rev;
    info_.follower_counts_per_rev = im.follower_counts_per_rev;
    motor_mask_ = im.motor_counter_bits == 32 ? 0xFFFFFFFFu : ((1u << im.motor_counter_bits) - 1u);
    follower_mask_ = (1u << im.follower_counter_bits) - 1u;
  } else {
    if (im.motor_counter_bits != first_info_.motor_counter_bits ||
        im.follower_counter_bits != first_info_.follower_counter_bits ||
        im.telemetry_period_us != first_info_.telemetry_period_us ||
        im.motor_counts_per_rev != first_info_.motor_counts_per_rev ||
        im.follower_counts_per_rev != first_info_.follower_counts_per_rev) {
      raiseFault(
          "a different robot answered after the reconnect (INFO differs): refusing its telemetry",
          now_s);
      return;
    }
    if (im.boot_id != st_.boot_id) noteReset(im.boot_id);
    first_info_.firmware_major = im.firmware_major;
    first_info_.firmware_minor = im.firmware_minor;
    first_info_.watchdog_ms = im.watchdog_ms;
  }
  st_.boot_id = im.boot_id;
  st_.session = true;
  ++st_.handshakes;
  last_telemetry_s_ = now_s;
  hello_interval_s_ = opt_.hello_retry_s;
}

void LinkSession::noteReset(std::uint32_t new_boot) {
  ++st_.mcu_resets;
  st_.have_mcu_faults = false;  // the new boot reports its own word

  rebase_pending_ = true;
  st_.boot_id = new_boot;
  char buf[96];
  std::snprintf(buf, sizeof buf, "microcontroller reset detected (boot_id %08x): counters re-based",
                new_boot);
  st_.message = buf;
}

void LinkSession::onStatus(const protocol::StatusMsg& sm, double now_s) {
  st_.mcu_status = sm;
  st_.have_mcu_status = true;
  if (have_info_ && sm.boot_id != st_.boot_id) {
    // Reset without the host noticing a gap: start a new session.
    noteReset(sm.boot_id);
    st_.session = false;
    next_hello_s_ = now_s;
  }
  if ((sm.flags & protocol::kFlagNoSession) && st_.session) {
    st_.session = false;
    next_hello_s_ = now_s;
  }
}

void LinkSession::onTelemetry(const protocol::TelemetryMsg& tm, double now_s) {
  if (!st_.session) return;
  const std::uint32_t period_us = first_info_.telemetry_period_us;
  // MCU clock, unwrapped (32-bit microseconds; a step backwards is ignored).
  if (rebase_pending_ || !have_stamp_) {
    mcu_time_us_ = tm.mcu_time_us;
  } else {
    const auto delta = static_cast<std::int32_t>(tm.mcu_time_us - last_mcu_time_raw_);
    if (delta <= 0) return;  // duplicate or time going backwards: never delivered
    mcu_time_us_ += static_cast<std::uint64_t>(delta);
  }
  last_mcu_time_raw_ = tm.mcu_time_us;

  std::uint32_t steps = 1;
  if (rebase_pending_ && have_stamp_) {
    // The MCU restarted its counters and clock at 0 at boot. Continue from
    // the last delivered values, taking the boot to be one period after the
    // last sample received: counters, stamp and sequence go on without a
    // jump; only motion between that sample and the boot is lost.
    for (int i = 0; i < kNumWheels; ++i) motor_offset_[i] = last_motor_[i];
    for (int k = 0; k < kNumFollowers; ++k) follower_offset_[k] = last_follower_[k];
    stamp_offset_us_ = last_stamp_us_ + period_us;
    const std::int64_t d =
        static_cast<std::int64_t>(mcu_time_us_) + stamp_offset_us_ - last_stamp_us_;
    steps = static_cast<std::uint32_t>(std::max<std::int64_t>(1, (d + period_us / 2) / period_us));
    rebase_pending_ = false;
  } else if (rebase_pending_) {
    rebase_pending_ = false;
  } else if (have_stamp_) {
    const std::int64_t stamp = static_cast<std::int64_t>(mcu_time_us_) + stamp_offset_us_;
    const std::int64_t d = stamp - last_stamp_us_;
    steps = static_cast<std::uint32_t>(std::max<std::int64_t>(1, (d + period_us / 2) / period_us));
  }
  if (have_stamp_) st_.samples_lost += steps - 1;

  SensorSample s;
  const std::int64_t stamp = static_cast<std::int64_t>(mcu_time_us_) + stamp_offset_us_;
  s.stamp_s = stamp * 1e-6;
  host_seq_ = have_stamp_ ? host_seq_ + steps : 0;
  s.sequence = host_seq_;
  for (int i = 0; i < kNumWheels; ++i) {
    s.motor_counts[i] = (tm.motor_counts[i] + motor_offset_[i]) & motor_mask_;
    s.wheel_speed_rad_s[i] = protocol::rawToSpeed(tm.wheel_speed_raw[i]);
    last_motor_[i] = s.motor_counts[i];
  }
  for (int k = 0; k < kNumFollowers; ++k) {
    s.follower_counts[k] = (tm.follower_counts[k] + follower_offset_[k]) & follower_mask_;
    last_follower_[k] = s.follower_counts[k];
  }
  for (int a = 0; a < 3; ++a) {
    s.imu.accel_m_s2[a] = tm.accel_raw[a] * protocol::kAccelLsbMs2;
    s.imu.gyro_rad_s[a] = tm.gyro_raw[a] * protocol::kGyroLsbRadS;
    s.imu.mag_tesla[a] = tm.mag_raw[a] * protocol::kMagLsbTesla;
  }
  s.imu_valid = (tm.flags & protocol::kFlagImuNew) != 0;
  last_stamp_us_ = stamp;
  have_stamp_ = true;
  last_telemetry_s_ = now_s;
  st_.mcu_flags = tm.flags;
  applied_setpoint_seq_ = tm.setpoint_seq;
  ++st_.samples_received;
  if (queue_.size() >= opt_.queue_capacity) {
    queue_.pop_front();
    ++st_.queue_overruns;
  }
  queue_.push_back(s);
  if (st_.fault && st_.connected) clearFault("telemetry resumed", now_s);
}

bool LinkSession::popSample(SensorSample& out) {
  if (queue_.empty()) return false;
  out = queue_.front();
  queue_.pop_front();
  return true;
}

// --- reports ----------------------------------------------------------------------------

LinkStatus LinkSession::status() const {
  LinkStatus s;
  s.connected = st_.connected && st_.session;
  s.fault = st_.fault;
  s.message = st_.message;
  s.samples_received = st_.samples_received;
  s.samples_lost = st_.samples_lost;
  s.mcu_faults = mcuFaults();
  s.mcu_faults_known = st_.have_mcu_faults;
  const protocol::ParserCounters& pc = parser_.counters();
  s.addCounter("frames_ok", pc.frames_ok);
  s.addCounter("crc_errors", pc.crc_errors);
  s.addCounter("cobs_errors", pc.cobs_errors);
  s.addCounter("oversize_frames", pc.oversize);
  s.addCounter("unknown_type_frames", pc.unknown_type);
  s.addCounter("bad_size_frames", pc.bad_size);
  s.addCounter("frames_lost", st_.frames_lost);
  s.addCounter("queue_overruns", st_.queue_overruns);
  s.addCounter("tx_dropped", st_.tx_dropped);
  s.addCounter("setpoints_overridden", st_.setpoints_overridden);
  s.addCounter("stale_events", st_.stale_events);
  s.addCounter("device_losses", st_.device_losses);
  s.addCounter("reconnects", st_.reconnects);
  s.addCounter("mcu_resets", st_.mcu_resets);
  return s;
}

LinkProbe LinkSession::probe() const {
  LinkProbe p;
  p.session = st_.session;
  if (have_info_) {
    p.mcu_protocol_version = first_info_.version;
    p.firmware_major = first_info_.firmware_major;
    p.firmware_minor = first_info_.firmware_minor;
    p.watchdog_ms = first_info_.watchdog_ms;
  }
  p.boot_id = st_.boot_id;
  p.robot = info_;
  p.stats = st_;
  // Nearest-rank percentiles over the window (not the update path: a copy
  // and a sort of at most kRttWindow values).
  const std::size_t n =
      static_cast<std::size_t>(std::min<std::uint64_t>(st_.rtt_count, kRttWindow));
  p.rtt_window = n;
  if (n > 0) {
    std::vector<double> v(rtt_ring_.begin(), rtt_ring_.begin() + static_cast<std::ptrdiff_t>(n));
    std::sort(v.begin(), v.end());
    auto rank = [&](double q) {
      return v[static_cast<std::size_t>(std::ceil(q * static_cast<double>(n))) - 1];
    };
    p.rtt_p50_s = rank(0.50);
    p.rtt_p99_s = rank(0.99);
  }
  return p;
}

}  // namespace serial
}  // namespace omni
