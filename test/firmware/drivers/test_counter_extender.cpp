// 16-bit encoder timer -> 32-bit motor counter across wrap (TIM3/TIM4).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "omni_fw/drivers/counter_extender.hpp"

using omni_fw::drivers::CounterExtender16;

TEST(CounterExtender16, StartsAtZeroWhateverTheTimerHolds) {
  CounterExtender16 e(1000);
  EXPECT_EQ(e.update(1000), 0u);
  EXPECT_EQ(e.update(1003), 3u);
}

TEST(CounterExtender16, ForwardAcrossTheTimerWrap) {
  // Timer at 65530, the wheel turns 10 counts forward: the timer reads 4.
  CounterExtender16 e(65530);
  EXPECT_EQ(e.update(65535), 5u);
  EXPECT_EQ(e.update(4), 10u);
  // Then 180,000 counts forward in steps of 30,000: the timer wraps twice more.
  std::uint16_t raw = 4;
  for (int i = 0; i < 6; ++i) {
    raw = static_cast<std::uint16_t>(raw + 30000);
    e.update(raw);
  }
  EXPECT_EQ(e.value(), 10u + 180000u);
}

TEST(CounterExtender16, BackwardBelowZeroWrapsThe32BitCountAsTheProtocolSays) {
  // Reversing 5 counts from the start gives 2^32 - 5 (the host unwraps mod 2^32).
  CounterExtender16 e(2);
  EXPECT_EQ(e.update(65533), 0xFFFFFFFBu);
  EXPECT_EQ(static_cast<std::int32_t>(e.update(65530)), -8);
}

TEST(CounterExtender16, LargestStepEachWayIsExact) {
  CounterExtender16 e(0);
  EXPECT_EQ(e.update(32767), 32767u);  // +32767: the largest forward step
  EXPECT_EQ(e.update(0), 0u);          // -32767 back
  EXPECT_EQ(static_cast<std::int32_t>(e.update(32768)), -32768);  // 2^15 is read as backwards
}

TEST(CounterExtender16, SeededRandomWalkMatchesA64BitReference) {
  // Any sequence of steps below 2^15 between reads must track the true count
  // modulo 2^32, including many timer and 32-bit wraps.
  std::mt19937_64 rng(20261215);
  std::uniform_int_distribution<int> step(-32767, 32767);
  std::int64_t truth = 0;
  CounterExtender16 e(0);
  for (int i = 0; i < 200000; ++i) {
    truth += step(rng) * 1000LL % 32768;  // mix of large and small steps, both signs
    const auto raw = static_cast<std::uint16_t>(static_cast<std::uint64_t>(truth) & 0xFFFFu);
    ASSERT_EQ(e.update(raw),
              static_cast<std::uint32_t>(static_cast<std::uint64_t>(truth) & 0xFFFFFFFFu))
        << "step " << i;
  }
}
