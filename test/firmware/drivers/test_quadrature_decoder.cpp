// Software x4 quadrature decoding of followers 2 and 3 (EXTI edges).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "omni_fw/drivers/quadrature_decoder.hpp"

using omni_fw::drivers::QuadratureDecoder;

namespace {
// Line levels (A, B) of the four Gray-code states, in the counting-up order.
constexpr bool kA[4] = {false, true, true, false};
constexpr bool kB[4] = {false, false, true, true};
}  // namespace

TEST(QuadratureDecoder, OneForwardCycleIsFourCounts) {
  QuadratureDecoder q;
  q.reset(false, false);
  for (int i = 1; i <= 4; ++i) q.update(kA[i % 4], kB[i % 4]);
  EXPECT_EQ(q.count(), 4);
  EXPECT_EQ(q.missed(), 0u);
}

TEST(QuadratureDecoder, ReverseCountsDownAndWrapsAt16Bits) {
  QuadratureDecoder q;
  q.reset(false, false);
  // Three states backwards from 00: 01, 11, 10.
  for (int i = 3; i >= 1; --i) q.update(kA[i], kB[i]);
  EXPECT_EQ(q.count(), 65533);  // -3 mod 2^16, as the protocol's 16-bit follower counter
}

TEST(QuadratureDecoder, AnEdgeWithoutChangeIsIgnored) {
  QuadratureDecoder q;
  q.reset(true, false);
  q.update(true, false);  // a bounce that settled back before the read
  EXPECT_EQ(q.count(), 0);
  EXPECT_EQ(q.missed(), 0u);
}

TEST(QuadratureDecoder, ASkippedStateIsCountedNotGuessed) {
  QuadratureDecoder q;
  q.reset(false, false);
  q.update(true, true);  // 00 -> 11: an edge was missed, direction unknown
  EXPECT_EQ(q.count(), 0);
  EXPECT_EQ(q.missed(), 1u);
  q.update(false, true);  // 11 -> 01: a valid step up again
  EXPECT_EQ(q.count(), 1);
}

TEST(QuadratureDecoder, SeededRandomWalkTracksTheTruth) {
  std::mt19937 rng(1215);
  std::bernoulli_distribution forward(0.55);
  QuadratureDecoder q;
  q.reset(false, false);
  int state = 0;
  std::int64_t truth = 0;
  for (int i = 0; i < 200000; ++i) {
    const int step = forward(rng) ? 1 : -1;
    state = (state + step + 4) % 4;
    truth += step;
    q.update(kA[state], kB[state]);
    ASSERT_EQ(q.count(), static_cast<std::uint16_t>(truth & 0xFFFF)) << "step " << i;
  }
  EXPECT_EQ(q.missed(), 0u);
}
