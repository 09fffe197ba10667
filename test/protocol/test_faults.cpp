// The FAULTS message and the fault table (omni_protocol/faults.hpp): the
// layout byte by byte, the HELLO capability byte, an old-format STATUS still
// accepted, and why FAULTS is sent only to a host that asks (what a parser
// that does not know a type does with it).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "omni_protocol/faults.hpp"
#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"

using namespace omni::protocol;

namespace {

std::vector<Frame> parse(const std::vector<std::uint8_t>& bytes, FrameParser& p) {
  std::vector<Frame> out;
  p.feed(bytes.data(), bytes.size(), [&](const Frame& f) { out.push_back(f); });
  return out;
}

/// A CRC-valid frame of any type and payload (also one this parser does not know).
std::vector<std::uint8_t> rawFrame(std::uint8_t type, std::uint16_t seq,
                                   const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> body{type, static_cast<std::uint8_t>(seq),
                                 static_cast<std::uint8_t>(seq >> 8)};
  body.insert(body.end(), payload.begin(), payload.end());
  const std::uint16_t crc = crc16Ccitt(body.data(), body.size());
  body.push_back(static_cast<std::uint8_t>(crc));
  body.push_back(static_cast<std::uint8_t>(crc >> 8));
  std::vector<std::uint8_t> enc(body.size() + 2);
  const std::size_t n = cobsEncode(body.data(), body.size(), enc.data(), enc.size());
  enc.resize(n);
  enc.insert(enc.begin(), 0x00);
  enc.push_back(0x00);
  return enc;
}

}  // namespace

TEST(FaultsMsg, LayoutIsLittleEndianSixteenBytes) {
  EXPECT_EQ(payloadSize(0x46), 16u);
  FaultsMsg m;
  m.boot_id = 0x04030201u;
  m.faults = kFaultImuMissing | kFaultRunawayWheel3;  // 0x40 | 0x4000
  m.tick_overruns = 0x0A0B0C0Du;
  m.config_error = 7;
  m.runaway_wheels = 0x04;
  std::uint8_t p[16] = {};
  pack(m, p);
  const std::uint8_t expected[16] = {0x01, 0x02, 0x03, 0x04, 0x40, 0x40, 0x00, 0x00,
                                     0x0D, 0x0C, 0x0B, 0x0A, 0x07, 0x04, 0x00, 0x00};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(p[i], expected[i]) << "byte " << i;
  WireFrame w;
  ASSERT_TRUE(encodeMessage(m, 3, w));
  FrameParser parser;
  const std::vector<Frame> f =
      parse(std::vector<std::uint8_t>(w.bytes.begin(), w.bytes.begin() + w.size), parser);
  ASSERT_EQ(f.size(), 1u);
  FaultsMsg d;
  ASSERT_TRUE(unpack(f[0], d));
  EXPECT_EQ(d.boot_id, m.boot_id);
  EXPECT_EQ(d.faults, 0x4040u);
  EXPECT_EQ(d.tick_overruns, m.tick_overruns);
  EXPECT_EQ(d.config_error, 7);
  EXPECT_EQ(d.runaway_wheels, 4);
  StatusMsg not_status;
  EXPECT_FALSE(unpack(f[0], not_status));
}

TEST(FaultsMsg, HelloCarriesTheCapabilityInTheFormerReservedByte) {
  HelloMsg h;
  h.capabilities = kCapFaults;
  h.host_nonce = 0x11223344u;
  std::uint8_t p[6] = {};
  pack(h, p);
  EXPECT_EQ(p[0], 1);  // version
  EXPECT_EQ(p[1], 1);  // capabilities: kCapFaults
  EXPECT_EQ(p[2], 0x44);
  EXPECT_EQ(sizeof(p), payloadSize(0x01));  // HELLO keeps its 6 bytes
}

// A STATUS as a firmware before FAULTS sends it (20 bytes, written out here by
// hand) is still a STATUS: the type and its size did not change.
TEST(FaultsMsg, AnOldFormatStatusIsStillAccepted) {
  const std::vector<std::uint8_t> payload = {0x07, 0xB0, 0x00, 0x00,  // boot_id 0xB007
                                             0x20, 0xA1, 0x07, 0x00,  // mcu_time_us 500000
                                             0x08, 0x00,              // flags PLANT_FAULT
                                             0x05, 0x00, 0x01, 0x00, 0x02,
                                             0x00, 0x03, 0x00, 0x04, 0x00};
  FrameParser parser;
  const std::vector<Frame> f = parse(rawFrame(0x43, 9, payload), parser);
  ASSERT_EQ(f.size(), 1u);
  StatusMsg s;
  ASSERT_TRUE(unpack(f[0], s));
  EXPECT_EQ(s.boot_id, 0xB007u);
  EXPECT_EQ(s.mcu_time_us, 500000u);
  EXPECT_EQ(s.flags, kFlagPlantFault);
  EXPECT_EQ(s.rx_frames_ok, 5);
  EXPECT_EQ(s.tx_overflows, 4);
  // A longer STATUS (appended bytes) would be dropped as "bad size" by every
  // parser, old or new: the reason the fault word is its own message.
  std::vector<std::uint8_t> longer = payload;
  longer.insert(longer.end(), 4, 0x00);
  EXPECT_TRUE(parse(rawFrame(0x43, 10, longer), parser).empty());
  EXPECT_EQ(parser.counters().bad_size, 1u);
}

// What a host that predates FAULTS would do with one: its parser does not
// know the type (emulated here with a type this parser does not know either,
// of FAULTS' size), drops it as unknown and the sequence tracker sees a gap,
// i.e. a "lost frame". Hence the MCU sends FAULTS only after a HELLO with
// kCapFaults (test/firmware: an old HELLO gets no FAULTS at all).
TEST(FaultsMsg, AnUnknownTypeIsDroppedAndLooksLikeALostFrameToAnOldHost) {
  FrameParser parser;
  SequenceTracker seq;
  std::vector<std::uint8_t> bytes = rawFrame(0x43, 1, std::vector<std::uint8_t>(20, 0x01));
  const std::vector<std::uint8_t> unknown = rawFrame(0x47, 2, std::vector<std::uint8_t>(16, 0x02));
  const std::vector<std::uint8_t> next = rawFrame(0x43, 3, std::vector<std::uint8_t>(20, 0x01));
  bytes.insert(bytes.end(), unknown.begin(), unknown.end());
  bytes.insert(bytes.end(), next.begin(), next.end());
  const std::vector<Frame> f = parse(bytes, parser);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(parser.counters().unknown_type, 1u);
  std::uint32_t lost = 0;
  for (const Frame& fr : f) lost += seq.update(fr.seq);
  EXPECT_EQ(lost, 1u);
}

TEST(FaultTable, EveryBitOnceWithANameAndASentence) {
  std::set<std::uint32_t> bits;
  std::set<std::string> names;
  for (const FaultInfo& f : kFaultTable) {
    EXPECT_EQ(f.bit & (f.bit - 1), 0u) << f.name << ": one bit";
    EXPECT_TRUE(bits.insert(f.bit).second) << f.name;
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_GT(std::string(f.message).size(), 20u) << f.name;
    EXPECT_EQ(faultInfo(f.bit), &f);
  }
  EXPECT_EQ(std::string(faultInfo(kFaultImuMissing)->message),
            "the microcontroller reports no IMU (MPU-9250 did not answer)");
  EXPECT_EQ(runawayFaultBit(0), static_cast<std::uint32_t>(kFaultRunawayWheel1));
  EXPECT_EQ(runawayFaultBit(3), static_cast<std::uint32_t>(kFaultRunawayWheel4));
  EXPECT_EQ(faultInfo(1u << 31), nullptr);
}

TEST(FaultTable, BlockingFaultsIncludeTheImuAndUnknownBitsNotTheClockNotes) {
  EXPECT_EQ(blockingFaults(kFaultImuMissing | kFaultHseTimeout), kFaultImuMissing);
  EXPECT_EQ(blockingFaults(kFaultHseTimeout | kFaultPllTimeout | kFaultTickOverrun), 0u);
  EXPECT_EQ(blockingFaults(1u << 31), 1u << 31);  // a bit the host cannot name is not waved through
  EXPECT_EQ(blockingFaults(kFaultRunawayWheel2), kFaultRunawayWheel2);
  EXPECT_EQ(blockingFaults(kFaultConfigError), kFaultConfigError);
}
