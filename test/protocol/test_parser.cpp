// Frame parser: every failure the issue lists. Bad frames are dropped and
// counted, never passed on, and the next good frame is always recovered.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"

using namespace omni::protocol;

namespace {

std::vector<std::uint8_t> telemetryBytes(std::uint16_t seq, std::uint32_t t_us = 1000) {
  TelemetryMsg m;
  m.mcu_time_us = t_us;
  m.motor_counts = {1, 2, 3, 4};
  m.follower_counts = {5, 6, 7};
  m.flags = kFlagImuNew;
  WireFrame w;
  encodeMessage(m, seq, w);
  return std::vector<std::uint8_t>(w.bytes.begin(),
                                   w.bytes.begin() + static_cast<std::ptrdiff_t>(w.size));
}

struct Collect {
  std::vector<Frame> frames;
  void operator()(const Frame& f) { frames.push_back(f); }
};

std::vector<Frame> parseAll(FrameParser& p, const std::vector<std::uint8_t>& bytes) {
  Collect c;
  p.feed(bytes.data(), bytes.size(), c);
  return c.frames;
}

void append(std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
}

}  // namespace

TEST(Parser, GarbageBeforeBetweenAndAfterFrames) {
  std::mt19937 rng(1);
  std::vector<std::uint8_t> s;
  s.reserve(600);
  for (int i = 0; i < 500; ++i) s.push_back(static_cast<std::uint8_t>(rng()));
  s.push_back(0);  // end of garbage (the sender's leading delimiter)
  append(s, telemetryBytes(1));
  for (int i = 0; i < 37; ++i) s.push_back(static_cast<std::uint8_t>(1 + rng() % 255));
  s.push_back(0);
  append(s, telemetryBytes(2));
  for (int i = 0; i < 20; ++i) s.push_back(static_cast<std::uint8_t>(rng()));
  FrameParser p;
  const auto f = parseAll(p, s);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].seq, 1);
  EXPECT_EQ(f[1].seq, 2);
  EXPECT_GT(p.counters().dropped(), 0u);
}

TEST(Parser, SplitFramesByteByByteAndInChunks) {
  std::vector<std::uint8_t> s;
  for (int k = 0; k < 10; ++k) append(s, telemetryBytes(static_cast<std::uint16_t>(k)));
  for (std::size_t chunk :
       {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{62}, std::size_t{64}}) {
    FrameParser p;
    Collect c;
    for (std::size_t i = 0; i < s.size(); i += chunk)
      p.feed(s.data() + i, std::min(chunk, s.size() - i), c);
    ASSERT_EQ(c.frames.size(), 10u) << "chunk " << chunk;
    for (int k = 0; k < 10; ++k) EXPECT_EQ(c.frames[k].seq, k);
    EXPECT_EQ(p.counters().dropped(), 0u);
  }
}

TEST(Parser, MergedFramesInOneRead) {
  std::vector<std::uint8_t> s;
  for (int k = 0; k < 50; ++k) append(s, telemetryBytes(static_cast<std::uint16_t>(k)));
  FrameParser p;
  EXPECT_EQ(parseAll(p, s).size(), 50u);
  EXPECT_EQ(p.counters().frames_ok, 50u);
}

TEST(Parser, EverySingleBitFlipIsRejected) {
  const auto good = telemetryBytes(9);
  std::uint64_t rejected = 0;
  for (std::size_t i = 0; i + 1 < good.size(); ++i) {  // every byte except the delimiter
    for (int b = 0; b < 8; ++b) {
      auto bad = good;
      bad[i] ^= static_cast<std::uint8_t>(1u << b);
      FrameParser p;
      std::vector<std::uint8_t> s = bad;
      append(s, telemetryBytes(10));  // the next frame must still come through
      const auto f = parseAll(p, s);
      // A flip may turn a byte into 0x00 and split the frame: the pieces are
      // rejected too. Nothing but the intact frame (seq 10) is passed on.
      ASSERT_GE(f.size(), 1u);
      for (const auto& fr : f)
        EXPECT_EQ(fr.seq, 10) << "corrupt frame passed at byte " << i << " bit " << b;
      rejected += p.counters().dropped() > 0;
    }
  }
  EXPECT_EQ(rejected, (good.size() - 1) * 8);
}

TEST(Parser, RandomMultiBitCorruptionNeverPassesACorruptValue) {
  // CRC-16/CCITT has Hamming distance 4 up to 32751 data bits: every 1-3 bit
  // error in a body is detected. A flip in a COBS code byte re-frames the body
  // (a multi-byte error), caught by the CRC with probability 1 - 2^-16. A
  // frame that does pass (two flips cancelling) must be the original, byte for byte.
  const auto original = telemetryBytes(42, 123456);
  FrameParser ref;
  const auto ref_frames = parseAll(ref, original);
  ASSERT_EQ(ref_frames.size(), 1u);
  std::mt19937 rng(3);
  int corrupt_passed = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    auto bad = original;
    const int flips = 2 + static_cast<int>(rng() % 2);
    for (int k = 0; k < flips; ++k)
      bad[rng() % (bad.size() - 1)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    FrameParser p;
    for (const auto& f : parseAll(p, bad)) {
      const bool same = f.type == ref_frames[0].type && f.seq == ref_frames[0].seq &&
                        f.payload_size == ref_frames[0].payload_size &&
                        f.payload == ref_frames[0].payload;
      corrupt_passed += !same;
    }
  }
  EXPECT_EQ(corrupt_passed, 0);
}

TEST(Parser, OversizeFrameIsDroppedAndCountedOnce) {
  std::vector<std::uint8_t> s(1000, 0x55);
  s.push_back(0);
  append(s, telemetryBytes(3));
  FrameParser p;
  const auto f = parseAll(p, s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].seq, 3);
  EXPECT_EQ(p.counters().oversize, 1u);
}

TEST(Parser, UnknownTypeWithValidCrcIsDroppedAndCounted) {
  std::uint8_t body[8] = {0x7E, 0x01, 0x00, 0xAA, 0xBB, 0xCC};
  const std::uint16_t crc = crc16Ccitt(body, 6);
  body[6] = static_cast<std::uint8_t>(crc);
  body[7] = static_cast<std::uint8_t>(crc >> 8);
  std::uint8_t enc[16];
  const std::size_t n = cobsEncode(body, 8, enc, sizeof enc);
  std::vector<std::uint8_t> s(enc, enc + n);
  s.push_back(0);
  append(s, telemetryBytes(4));
  FrameParser p;
  const auto f = parseAll(p, s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(p.counters().unknown_type, 1u);
}

TEST(Parser, KnownTypeWithWrongSizeIsDroppedAndCounted) {
  std::uint8_t body[3 + 55 + 2] = {0x42, 0x05, 0x00};  // telemetry one byte short
  const std::uint16_t crc = crc16Ccitt(body, 58);
  body[58] = static_cast<std::uint8_t>(crc);
  body[59] = static_cast<std::uint8_t>(crc >> 8);
  std::uint8_t enc[80];
  const std::size_t n = cobsEncode(body, sizeof body, enc, sizeof enc);
  std::vector<std::uint8_t> s(enc, enc + n);
  s.push_back(0);
  FrameParser p;
  EXPECT_TRUE(parseAll(p, s).empty());
  EXPECT_EQ(p.counters().bad_size, 1u);
}

TEST(Parser, TruncatedFrameCostsOnlyItselfThanksToLeadingDelimiters) {
  auto first = telemetryBytes(5);
  first.resize(30);  // lost its tail and its delimiter
  std::vector<std::uint8_t> s = first;
  s.push_back(0);  // the next frame's leading delimiter (sender after an idle gap)
  append(s, telemetryBytes(6));
  FrameParser p;
  const auto f = parseAll(p, s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].seq, 6);
  EXPECT_EQ(p.counters().dropped(), 1u);
}

TEST(Parser, EmptyFramesAndTooShortFrames) {
  std::vector<std::uint8_t> s = {0, 0, 0, 0x02, 0x11, 0x00, 0x01, 0x00};
  FrameParser p;
  EXPECT_TRUE(parseAll(p, s).empty());
  EXPECT_EQ(p.counters().cobs_errors, 2u);  // 1-byte and 0-byte bodies after decoding
  EXPECT_EQ(p.counters().crc_errors, 0u);
}

TEST(Parser, ResetDropsPartialFrame) {
  const auto f = telemetryBytes(8);
  FrameParser p;
  Collect c;
  p.feed(f.data(), 20, c);
  p.reset();
  p.feed(f.data(), f.size(), c);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(p.counters().dropped(), 0u);
}
