// encoder.hpp: wrap-around of 16- and 32-bit counters, tracking, validation.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>

#include "omni_core/encoder.hpp"

using namespace omni;

TEST(EncoderWrap, SixteenBitForwardAcrossZero) {
  // 65530 -> 4 is +10 counts on a 16-bit counter.
  EXPECT_EQ(wrappedCountDelta(4, 65530, 16), 10);
  EXPECT_EQ(wrappedCountDelta(65530, 4, 16), -10);
}

TEST(EncoderWrap, ThirtyTwoBitAcrossZero) {
  EXPECT_EQ(wrappedCountDelta(5u, 0xFFFFFFF0u, 32), 21);
  EXPECT_EQ(wrappedCountDelta(0xFFFFFFF0u, 5u, 32), -21);
  EXPECT_EQ(wrappedCountDelta(0x80000000u, 0x7FFFFFFFu, 32), 1);
}

TEST(EncoderWrap, HalfRangeIsTheLimit) {
  // +32767 is representable, +32768 is read as -32768 (ambiguous by construction).
  EXPECT_EQ(wrappedCountDelta(32767, 0, 16), 32767);
  EXPECT_EQ(wrappedCountDelta(32768, 0, 16), -32768);
}

TEST(EncoderWrap, HighBitsAboveWidthAreIgnored) {
  // A 16-bit counter delivered in a 32-bit field with garbage above bit 15.
  EXPECT_EQ(wrappedCountDelta(0xABCD0003u, 0x1234FFFFu, 16), 4);
}

TEST(EncoderTracker, RandomWalkMatchesUnwrappedTruth) {
  for (int bits : {16, 24, 32}) {
    std::mt19937_64 rng(1000 + bits);
    std::uniform_int_distribution<std::int64_t> step(-20000, 20000);
    EncoderTracker t(2000.0, bits, "follower");
    std::int64_t truth = 123456789;
    const std::uint64_t mask = (bits == 32) ? 0xFFFFFFFFull : ((1ull << bits) - 1);
    t.update(static_cast<std::uint32_t>(static_cast<std::uint64_t>(truth) & mask));
    const std::int64_t start = truth;
    for (int i = 0; i < 100000; ++i) {
      const std::int64_t d = step(rng);
      truth += d;
      const std::int64_t got =
          t.update(static_cast<std::uint32_t>(static_cast<std::uint64_t>(truth) & mask));
      if (got != d) {
        FAIL() << "bits " << bits << " seed " << 1000 + bits << " step " << i << ": delta " << d
               << " read as " << got;
      }
    }
    EXPECT_EQ(t.totalCounts(), truth - start) << "bits " << bits;
  }
}

TEST(EncoderTracker, FirstReadingOnlyInitialisesAndResetAvoidsJumps) {
  EncoderTracker t(1000.0, 16);
  EXPECT_EQ(t.update(40000), 0);
  EXPECT_EQ(t.update(40010), 10);
  t.reset();  // link dropped; the device came back with another count
  EXPECT_EQ(t.update(5), 0);
  EXPECT_EQ(t.update(6), 1);
  EXPECT_NEAR(t.countsToRad(250), kPi / 2.0, 1e-15);  // a quarter of 1000 counts
}

TEST(EncoderTracker, Validation) {
  try {
    EncoderTracker t(0.0, 16, "motor_encoder");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motor_encoder.counts_per_rev"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(EncoderTracker(100.0, 33), std::invalid_argument);
  EXPECT_THROW(EncoderTracker(100.0, 1), std::invalid_argument);
}
