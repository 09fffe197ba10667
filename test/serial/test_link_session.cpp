// LinkSession, the serial link's protocol state machine, driven with bytes
// and a clock by the test: no pty, no emulator process, no thread. A small
// scripted microcontroller below answers in the protocol of
// docs/serial_protocol.md.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "omni_protocol/faults.hpp"
#include "omni_protocol/protocol.hpp"
#include "omni_serial/link_session.hpp"

using namespace omni::serial;
using namespace omni::protocol;

namespace {

/// The MCU side: decodes what the host sent, encodes replies.
class ScriptedMcu {
 public:
  InfoMsg info;
  std::uint16_t seq = 0;
  std::uint32_t last_nonce = 0;
  std::uint8_t last_version = 0;
  std::uint8_t last_capabilities = 0xFF;
  int hellos = 0, heartbeats = 0;
  std::vector<SetSpeedsMsg> speeds;
  std::vector<HeartbeatMsg> beats;

  ScriptedMcu() {
    info.firmware_major = 1;
    info.firmware_minor = 4;
    info.motor_counter_bits = 32;
    info.follower_counter_bits = 16;
    info.watchdog_ms = 500;
    info.telemetry_period_us = 10000;
    info.motor_counts_per_rev = 38400;
    info.follower_counts_per_rev = 2000;
    info.boot_id = 0xB007;
  }

  /// Reads everything the host queued.
  void take(LinkSession& host) {
    const std::vector<std::uint8_t> bytes = host.txPending();
    host.txConsumed(bytes.size());
    parser_.feed(bytes.data(), bytes.size(), [this](const Frame& f) {
      switch (static_cast<MsgType>(f.type)) {
        case MsgType::kHello: {
          HelloMsg h;
          if (unpack(f, h)) {
            ++hellos;
            last_nonce = h.host_nonce;
            last_version = h.version;
            last_capabilities = h.capabilities;
          }
          break;
        }
        case MsgType::kSetSpeeds: {
          SetSpeedsMsg m;
          if (unpack(f, m)) speeds.push_back(m);
          break;
        }
        case MsgType::kHeartbeat: {
          HeartbeatMsg m;
          if (unpack(f, m)) beats.push_back(m);
          break;
        }
        default:
          break;
      }
    });
  }

  template <class Msg>
  void say(LinkSession& host, const Msg& m, double now_s) {
    WireFrame w;
    ASSERT_TRUE(encodeMessage(m, seq++, w));
    host.onBytes(w.bytes.data(), w.size, now_s);
  }

  void answerHello(LinkSession& host, double now_s) {
    InfoMsg i = info;
    i.host_nonce = last_nonce;
    say(host, i, now_s);
  }

  TelemetryMsg telemetry(std::uint32_t mcu_time_us, std::uint32_t motor,
                         std::uint16_t follower) const {
    TelemetryMsg t;
    t.mcu_time_us = mcu_time_us;
    t.motor_counts = {motor, motor, motor, motor};
    t.follower_counts = {follower, follower, follower};
    t.flags = kFlagImuNew;
    return t;
  }

 private:
  FrameParser parser_;
};

/// A connected host session after the handshake at t = 0.
struct Link {
  LinkSession host{LinkSessionOptions{}};
  ScriptedMcu mcu;
  Link() {
    host.onConnected(0.0);
    host.poll(0.0);
    mcu.take(host);
    mcu.answerHello(host, 0.001);
  }
};

}  // namespace

TEST(LinkSession, HandshakeGivesTheRobotFactsAndWhatProbeShows) {
  LinkSession host{LinkSessionOptions{}};
  ScriptedMcu mcu;
  EXPECT_FALSE(host.sessionUp());
  host.onConnected(10.0);
  host.poll(10.0);
  mcu.take(host);
  ASSERT_EQ(mcu.hellos, 1);
  // A reply to an older HELLO (wrong nonce) is ignored.
  InfoMsg stale = mcu.info;
  stale.host_nonce = mcu.last_nonce ^ 1u;
  mcu.say(host, stale, 10.001);
  EXPECT_FALSE(host.sessionUp());
  mcu.answerHello(host, 10.002);
  ASSERT_TRUE(host.sessionUp());
  ASSERT_TRUE(host.infoKnown());
  EXPECT_EQ(host.robotInfo().backend, "serial");
  EXPECT_DOUBLE_EQ(host.robotInfo().sample_period_s, 0.01);
  EXPECT_EQ(host.robotInfo().follower_counter_bits, 16);
  EXPECT_DOUBLE_EQ(host.robotInfo().motor_counts_per_rev, 38400.0);

  const LinkProbe p = host.probe();
  EXPECT_TRUE(p.session);
  EXPECT_EQ(p.mcu_protocol_version, kProtocolVersion);
  EXPECT_EQ(p.host_protocol_version, kProtocolVersion);
  EXPECT_EQ(p.firmware_major, 1);
  EXPECT_EQ(p.firmware_minor, 4);
  EXPECT_EQ(p.boot_id, 0xB007u);
  EXPECT_EQ(p.watchdog_ms, 500);
  EXPECT_EQ(p.stats.handshakes, 1u);
}

TEST(LinkSession, HandshakeIsRetriedWithBackOff) {
  LinkSession host{LinkSessionOptions{}};  // retry 0.1 s doubling, ceiling 1.0 s
  ScriptedMcu mcu;
  host.onConnected(0.0);
  std::vector<double> sent_at;
  for (int ms = 0; ms <= 3200; ++ms) {
    host.poll(ms * 1e-3);
    const int before = mcu.hellos;
    mcu.take(host);
    if (mcu.hellos > before) sent_at.push_back(ms * 1e-3);
  }
  // 0, +0.1, +0.2, +0.4, +0.8, +1.0 (ceiling): 0, 0.1, 0.3, 0.7, 1.5, 2.5
  const std::vector<double> expected = {0.0, 0.1, 0.3, 0.7, 1.5, 2.5};
  ASSERT_EQ(sent_at.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(sent_at[i], expected[i], 5e-3)
        << i;  // each retry fires up to 1 ms late (1 ms polling)
}

TEST(LinkSession, ProtocolVersionMismatchIsAFaultNamingBothVersions) {
  LinkSession host{LinkSessionOptions{}};
  ScriptedMcu mcu;
  host.onConnected(0.0);
  host.poll(0.0);
  mcu.take(host);
  mcu.info.version = kProtocolVersion + 1;
  mcu.answerHello(host, 0.001);
  EXPECT_FALSE(host.sessionUp());
  EXPECT_TRUE(host.stats().fault);
  EXPECT_NE(host.stats().message.find("MCU speaks 2, host 1"), std::string::npos)
      << host.stats().message;
}

TEST(LinkSession, AVersionMismatchIsARefusalWithTheMcuVersion) {
  LinkSession host{LinkSessionOptions{}};
  ScriptedMcu mcu;
  host.onConnected(0.0);
  host.poll(0.0);
  mcu.take(host);
  EXPECT_FALSE(host.refusal().refused);
  mcu.info.version = kProtocolVersion + 1;
  mcu.answerHello(host, 0.001);
  EXPECT_TRUE(host.refusal().refused);
  EXPECT_FALSE(host.refusal().hello_refused);
  EXPECT_EQ(host.refusal().mcu_version, kProtocolVersion + 1);
}

// What `omni probe` asks of the session: another HELLO version, no set points
// (not even the fault handling's zeros), and the MCU's ACK "bad version" as a
// refusal.
TEST(LinkSession, AProbeSessionOffersItsVersionSendsNoSetPointsAndSeesARefusal) {
  LinkSessionOptions o;
  o.hello_version = 2;
  o.send_setpoints = false;
  LinkSession host{o};
  ScriptedMcu mcu;
  host.onConnected(0.0);
  host.poll(0.0);
  host.setWheelSpeeds({1.0, 1.0, 1.0, 1.0});
  host.sendStop();
  mcu.take(host);
  ASSERT_EQ(mcu.hellos, 1);
  EXPECT_EQ(mcu.last_version, 2);
  EXPECT_EQ(host.stats().heartbeats_sent, 1u);
  mcu.say(host,
          AckMsg{static_cast<std::uint8_t>(MsgType::kHello), 0,
                 static_cast<std::uint8_t>(AckResult::kBadVersion)},
          0.001);
  EXPECT_TRUE(host.refusal().refused);
  EXPECT_TRUE(host.refusal().hello_refused);
  EXPECT_FALSE(host.sessionUp());
  EXPECT_TRUE(host.stats().fault);
  EXPECT_NE(host.stats().message.find("refused protocol version 2"), std::string::npos)
      << host.stats().message;
  for (int ms = 1; ms <= 500; ++ms) host.poll(ms * 1e-3);  // fault handling runs
  mcu.take(host);
  EXPECT_TRUE(mcu.speeds.empty());
}

TEST(LinkSession, TelemetryBecomesSamplesAndGapsAreCountedAsLost) {
  Link l;
  l.mcu.say(l.host, l.mcu.telemetry(5'000'000, 100, 7), 0.01);
  l.mcu.say(l.host, l.mcu.telemetry(5'010'000, 200, 8), 0.02);
  l.mcu.say(l.host, l.mcu.telemetry(5'040'000, 500, 9), 0.05);  // 2 periods missing
  omni::SensorSample s;
  ASSERT_TRUE(l.host.popSample(s));
  EXPECT_DOUBLE_EQ(s.stamp_s, 5.0);
  EXPECT_EQ(s.sequence, 0u);
  EXPECT_EQ(s.motor_counts[0], 100u);
  EXPECT_TRUE(s.imu_valid);
  ASSERT_TRUE(l.host.popSample(s));
  EXPECT_EQ(s.sequence, 1u);
  ASSERT_TRUE(l.host.popSample(s));
  EXPECT_EQ(s.sequence, 4u);  // the sequence counts the lost periods
  EXPECT_NEAR(s.stamp_s, 5.04, 1e-12);
  EXPECT_EQ(s.follower_counts[2], 9u);
  EXPECT_FALSE(l.host.popSample(s));
  EXPECT_EQ(l.host.stats().samples_received, 3u);
  EXPECT_EQ(l.host.stats().samples_lost, 2u);
  // A duplicate (same MCU time) is never delivered.
  l.mcu.say(l.host, l.mcu.telemetry(5'040'000, 500, 9), 0.06);
  EXPECT_FALSE(l.host.popSample(s));
}

TEST(LinkSession, StaleTelemetryFaultsStopsTheWheelsAndRecovers) {
  Link l;  // stale_timeout 0.2 s, stop repeat 0.1 s
  l.mcu.say(l.host, l.mcu.telemetry(1'000'000, 0, 0), 0.01);
  l.host.setWheelSpeeds({1.0, 1.0, 1.0, 1.0});
  l.mcu.take(l.host);
  ASSERT_EQ(l.mcu.speeds.size(), 1u);
  EXPECT_EQ(l.mcu.speeds.back().speed_raw[0], 500);  // 1.0 rad/s / 0.002
  l.host.poll(0.20);
  EXPECT_FALSE(l.host.stats().fault);  // 0.19 s: not yet
  l.host.poll(0.22);
  ASSERT_TRUE(l.host.stats().fault);
  EXPECT_EQ(l.host.stats().stale_events, 1u);
  EXPECT_NE(l.host.stats().message.find("telemetry stale"), std::string::npos);
  l.mcu.take(l.host);
  EXPECT_EQ(l.mcu.speeds.back().speed_raw[0], 0);  // zeros sent at once
  // Caller set points are overridden while faulted; zeros repeat every 0.1 s.
  l.host.setWheelSpeeds({2.0, 2.0, 2.0, 2.0});
  EXPECT_EQ(l.host.stats().setpoints_overridden, 1u);
  const std::size_t n = l.mcu.speeds.size();
  l.host.poll(0.33);
  l.mcu.take(l.host);
  EXPECT_EQ(l.mcu.speeds.size(), n + 1);
  for (const auto& m : l.mcu.speeds) EXPECT_LE(m.speed_raw[0], 500);
  EXPECT_EQ(l.mcu.speeds.back().speed_raw[0], 0);
  // Telemetry returns: the fault clears; the next caller set point goes out.
  l.mcu.say(l.host, l.mcu.telemetry(1'350'000, 0, 0), 0.35);
  EXPECT_FALSE(l.host.stats().fault);
  EXPECT_NE(l.host.stats().message.find("recovered"), std::string::npos);
  l.host.setWheelSpeeds({0.5, 0.5, 0.5, 0.5});
  l.mcu.take(l.host);
  EXPECT_EQ(l.mcu.speeds.back().speed_raw[0], 250);
  EXPECT_EQ(l.host.stats().stale_events, 1u);
}

TEST(LinkSession, McuResetIsReBasedWithoutAJump) {
  Link l;
  l.mcu.say(l.host, l.mcu.telemetry(9'000'000, 40'000, 1'000), 0.01);
  l.mcu.say(l.host, l.mcu.telemetry(9'010'000, 40'100, 1'010), 0.02);
  omni::SensorSample s;
  while (l.host.popSample(s)) {
  }
  // The MCU reboots: new boot id, counters and clock from 0.
  l.mcu.info.boot_id = 0xB008;
  l.host.poll(0.3);    // stale -> fault
  l.host.poll(0.301);  // -> HELLO again
  l.mcu.take(l.host);
  l.mcu.answerHello(l.host, 0.31);
  EXPECT_EQ(l.host.stats().mcu_resets, 1u);
  l.mcu.say(l.host, l.mcu.telemetry(0, 5, 2), 0.32);
  ASSERT_TRUE(l.host.popSample(s));
  // Counters continue from the last delivered values (+ the motion since boot).
  EXPECT_EQ(s.motor_counts[0], 40'105u);
  EXPECT_EQ(s.follower_counts[0], 1'012u);
  EXPECT_NEAR(s.stamp_s, 9.02, 1e-9);  // one period after the last sample
  EXPECT_EQ(s.sequence, 2u);
  EXPECT_EQ(l.host.probe().boot_id, 0xB008u);
}

TEST(LinkSession, FollowerCountersAreMaskedToTheirWidth) {
  Link l;
  l.mcu.info.follower_counter_bits = 12;  // facts are fixed at the first INFO: new session
  LinkSession host{LinkSessionOptions{}};
  host.onConnected(0.0);
  host.poll(0.0);
  l.mcu.take(host);
  l.mcu.answerHello(host, 0.001);
  ASSERT_TRUE(host.sessionUp());
  l.mcu.say(host, l.mcu.telemetry(1'000, 0, 0xFFFF), 0.01);
  omni::SensorSample s;
  ASSERT_TRUE(host.popSample(s));
  EXPECT_EQ(s.follower_counts[0], 0x0FFFu);
}

TEST(LinkSession, RoundTripTimesGiveP50AndP99) {
  Link l;
  // 100 heartbeats echoed after 1, 2, ..., 100 ms.
  for (int i = 1; i <= 100; ++i) {
    const double t = 1.0 * i;
    l.host.poll(t);
    l.mcu.take(l.host);
    ASSERT_FALSE(l.mcu.beats.empty());
    HeartbeatEchoMsg e;
    e.host_time_us = l.mcu.beats.back().host_time_us;
    l.mcu.say(l.host, e, t + 1e-3 * i);
  }
  const LinkProbe p = l.host.probe();
  EXPECT_EQ(p.rtt_window, 100u);
  EXPECT_NEAR(p.rtt_p50_s, 0.050, 2e-6);  // nearest rank: the 50th of 100
  EXPECT_NEAR(p.rtt_p99_s, 0.099, 2e-6);
  EXPECT_NEAR(p.stats.rtt_min_s, 0.001, 2e-6);
  EXPECT_NEAR(p.stats.rtt_max_s, 0.100, 2e-6);
  EXPECT_NEAR(p.stats.rtt_mean_s, 0.0505, 2e-6);
}

TEST(LinkSession, CorruptBytesAreDroppedAndCounted) {
  Link l;
  WireFrame w;
  ASSERT_TRUE(encodeMessage(l.mcu.telemetry(1'000, 1, 1), 77, w));
  w.bytes[5] ^= 0x40;  // one flipped bit
  l.host.onBytes(w.bytes.data(), w.size, 0.01);
  omni::SensorSample s;
  EXPECT_FALSE(l.host.popSample(s));
  EXPECT_GE(l.host.stats().parser.dropped(), 1u);
  const omni::LinkStatus st = l.host.status();
  bool found = false;
  for (int i = 0; i < st.num_counters; ++i) {
    if (std::string(st.counters[i].name) == "crc_errors" ||
        std::string(st.counters[i].name) == "cobs_errors")
      found = found || st.counters[i].value >= 1u;
  }
  EXPECT_TRUE(found);
}

TEST(LinkSession, DeviceLossFaultsAndAReconnectIsCounted) {
  Link l;
  l.host.onDisconnected("hang-up", 1.0);
  EXPECT_FALSE(l.host.connected());
  EXPECT_TRUE(l.host.stats().fault);
  EXPECT_NE(l.host.stats().message.find("device lost (hang-up)"), std::string::npos);
  EXPECT_TRUE(l.host.txPending().empty());  // nothing queued for a closed device
  l.host.setWheelSpeeds({1, 1, 1, 1});
  EXPECT_TRUE(l.host.txPending().empty());
  l.host.onConnected(1.5);
  EXPECT_EQ(l.host.stats().device_losses, 1u);
  EXPECT_EQ(l.host.stats().reconnects, 1u);
  l.host.poll(1.5);
  l.mcu.take(l.host);
  l.mcu.answerHello(l.host, 1.51);
  EXPECT_TRUE(l.host.sessionUp());
  EXPECT_EQ(l.host.stats().mcu_resets, 0u);  // same boot id: the MCU kept counting
}

TEST(LinkSession, NonFiniteSetPointStopsTheWheels) {
  Link l;
  l.host.setWheelSpeeds({1.0, NAN, 1.0, 1.0});
  l.mcu.take(l.host);
  ASSERT_FALSE(l.mcu.speeds.empty());
  for (auto v : l.mcu.speeds.back().speed_raw) EXPECT_EQ(v, 0);
  EXPECT_NE(l.host.stats().message.find("non-finite"), std::string::npos);
}

TEST(LinkSession, BadOptionsAreRefusedByName) {
  LinkSessionOptions o;
  o.stale_timeout_s = 0.0;
  try {
    LinkSession s(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stale_timeout_s"), std::string::npos);
  }
}

// FAULTS (docs/serial_protocol.md): HELLO asks for it; the word of this boot
// is exposed (mcuFaults(), LinkStatus::mcu_faults, stats()); a word of another
// boot is not taken; a reset forgets the old boot's word.
TEST(LinkSession, TheMcuFaultWordIsAskedForAndExposedPerBoot) {
  Link l;
  EXPECT_EQ(l.mcu.last_capabilities, kCapFaults);
  EXPECT_FALSE(l.host.faultsKnown());
  EXPECT_FALSE(l.host.status().mcu_faults_known);
  FaultsMsg fm;
  fm.boot_id = 0xB007;
  fm.faults = kFaultImuMissing | kFaultHseTimeout;  // 0x41
  fm.tick_overruns = 3;
  l.mcu.say(l.host, fm, 0.002);
  ASSERT_TRUE(l.host.faultsKnown());
  EXPECT_EQ(l.host.mcuFaults(), 0x41u);
  const omni::LinkStatus st = l.host.status();
  EXPECT_TRUE(st.mcu_faults_known);
  EXPECT_EQ(st.mcu_faults, 0x41u);
  EXPECT_EQ(l.host.stats().mcu_faults.tick_overruns, 3u);
  EXPECT_FALSE(st.fault);  // an MCU fault is not a link fault: the link is fine
  FaultsMsg other = fm;
  other.boot_id = 0xB008;
  other.faults = kFaultConfigError;
  l.mcu.say(l.host, other, 0.003);
  EXPECT_EQ(l.host.mcuFaults(), 0x41u);
  // The MCU reboots: the old word is forgotten until the new boot sends its own.
  l.mcu.info.boot_id = 0xB008;
  l.host.poll(0.3);
  l.host.poll(0.301);
  l.mcu.take(l.host);
  l.mcu.answerHello(l.host, 0.31);
  EXPECT_FALSE(l.host.faultsKnown());
  EXPECT_EQ(l.host.mcuFaults(), 0u);
  l.mcu.say(l.host, other, 0.311);
  EXPECT_EQ(l.host.mcuFaults(), static_cast<std::uint32_t>(kFaultConfigError));
}

TEST(LinkSession, AHostThatDoesNotAskSendsTheOldHello) {
  LinkSessionOptions o;
  o.request_faults = false;
  LinkSession host{o};
  ScriptedMcu mcu;
  host.onConnected(0.0);
  host.poll(0.0);
  mcu.take(host);
  ASSERT_EQ(mcu.hellos, 1);
  EXPECT_EQ(mcu.last_capabilities, 0);
}
