/// @file truth_writer.hpp
/// @brief The emulator's ground-truth trace (--truth-out, evaluation only):
///        a header line, 'T' lines while it runs, one 'F' line at the end.
///        Columns: kind plant_time_s x_m y_m yaw_rad vx_m_s vy_m_s wz_rad_s
///        watchdog_trips setpoints_rx resets.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "omni_sim/plant.hpp"

namespace omni {
namespace sim {

/// One line of the trace: the plant's truth and the MCU's counters summed
/// over its resets.
struct TruthRecord {
  double plant_time_s = 0.0;
  GroundTruth truth{};
  unsigned watchdog_trips = 0;
  std::uint64_t setpoints_rx = 0;
  unsigned resets = 0;
};

class TruthWriter {
 public:
  /// Creates `path` and writes the header. Throws std::runtime_error naming
  /// the file and the errno text.
  explicit TruthWriter(const std::string& path);
  ~TruthWriter();
  TruthWriter(const TruthWriter&) = delete;
  TruthWriter& operator=(const TruthWriter&) = delete;

  /// One line of `kind` ('T' running, 'F' final), flushed.
  void write(char kind, const TruthRecord& r);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace sim
}  // namespace omni
