// The one arena-fit rule (omni_core/arena.hpp): the chassis disc about
// base_link must lie inside the rectangle of the walls.
#include "omni_core/arena.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

// The paper's arena (2.4 x 2.4 m) and a chassis of footprint radius 0.275 m:
// base_link may be anywhere with |x|, |y| <= 1.2 - 0.275 = 0.925 m.
const omni::Arena kArena{1.2, 1.2};
constexpr double kFootprintM = 0.275;

TEST(Arena, RoomIsTheArenaShrunkByTheFootprint) {
  const omni::ArenaRoom room = omni::arenaRoom(omni::Arena{1.2, 0.8}, kFootprintM);
  EXPECT_DOUBLE_EQ(room.half_x_m, 0.925);
  EXPECT_DOUBLE_EQ(room.half_y_m, 0.525);
}

TEST(Arena, FitsUpToTheRoomsEdgeAndNotBeyond) {
  EXPECT_TRUE(omni::footprintFits(kArena, kFootprintM, 0.0, 0.0));
  EXPECT_TRUE(omni::footprintFits(kArena, kFootprintM, 0.925, -0.925));  // corner of the room
  EXPECT_FALSE(omni::footprintFits(kArena, kFootprintM, 0.926, 0.0));    // 1 mm into the wall
  EXPECT_FALSE(omni::footprintFits(kArena, kFootprintM, 0.0, -0.926));
  // The centre inside the walls but the chassis not: refused.
  EXPECT_FALSE(omni::footprintFits(kArena, kFootprintM, 1.1, 0.0));
}

TEST(Arena, AFootprintWiderThanTheArenaFitsNowhere) {
  EXPECT_FALSE(omni::footprintFits(omni::Arena{0.2, 0.2}, kFootprintM, 0.0, 0.0));
}

TEST(Arena, NonFinitePositionsDoNotFit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(omni::footprintFits(kArena, kFootprintM, nan, 0.0));
  EXPECT_FALSE(omni::footprintFits(kArena, kFootprintM, 0.0, inf));
}

}  // namespace
