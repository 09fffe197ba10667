/// @file arena.hpp
/// @brief The one rule for "the robot fits the arena", used by every front
///        end that places the robot (route placement, the calibration
///        routine, the emulator's start pose, the driver's initial pose).
///
/// The arena is a rectangle centred on the world origin, walls at
/// x = +-half_x_m and y = +-half_y_m. The robot's chassis is taken as the
/// disc of its footprint radius about base_link, since it may turn anywhere
/// on a route. The robot fits at (x, y) when that disc lies inside the
/// rectangle, so its centre may occupy the arena shrunk by the radius on
/// every side: the "room".
#pragma once

#include <cmath>

namespace omni {

/// The arena's extent in the world frame [m].
struct Arena {
  double half_x_m = 1.2;  ///< walls at x = +-half_x_m
  double half_y_m = 1.2;  ///< walls at y = +-half_y_m
};

/// Where base_link may be: |x| <= half_x_m, |y| <= half_y_m [m]. Negative
/// when the footprint is wider than the arena (nothing fits).
struct ArenaRoom {
  double half_x_m = 0.0;
  double half_y_m = 0.0;
};

/// The arena shrunk by the footprint radius on every side.
inline ArenaRoom arenaRoom(const Arena& arena, double footprint_radius_m) {
  return {arena.half_x_m - footprint_radius_m, arena.half_y_m - footprint_radius_m};
}

/// Slack on the room's edge [m]: a route whose extreme waypoint lies exactly
/// on the edge (after placement arithmetic) still fits.
constexpr double kArenaFitSlackM = 1e-9;

/// true if the chassis disc about (x_m, y_m) lies inside the arena; false for
/// a non-finite position.
inline bool footprintFits(const Arena& arena, double footprint_radius_m, double x_m, double y_m) {
  const ArenaRoom room = arenaRoom(arena, footprint_radius_m);
  return std::abs(x_m) <= room.half_x_m + kArenaFitSlackM &&
         std::abs(y_m) <= room.half_y_m + kArenaFitSlackM;
}

}  // namespace omni
