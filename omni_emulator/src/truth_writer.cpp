#include "omni_emulator/truth_writer.hpp"

#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <stdexcept>

namespace omni {
namespace sim {

// A stream (a trace read while the emulator runs), so not an OutputFile;
// options.cpp has already refused anything but a regular file at the path.
TruthWriter::TruthWriter(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
  if (!file_)
    throw std::runtime_error("mcu-emulator: cannot write --truth-out " + path + ": " +
                             std::strerror(errno));
  std::fprintf(file_,
               "# kind plant_time_s x_m y_m yaw_rad vx_m_s vy_m_s wz_rad_s watchdog_trips "
               "setpoints_rx resets\n");
}

TruthWriter::~TruthWriter() {
  if (file_) std::fclose(file_);
}

void TruthWriter::write(char kind, const TruthRecord& r) {
  const GroundTruth& g = r.truth;
  std::fprintf(file_, "%c %.4f %.6f %.6f %.6f %.5f %.5f %.5f %u %" PRIu64 " %u\n", kind,
               r.plant_time_s, g.pose.x_m, g.pose.y_m, g.pose.yaw_rad, g.twist_world.vx_m_s,
               g.twist_world.vy_m_s, g.twist_world.wz_rad_s, r.watchdog_trips, r.setpoints_rx,
               r.resets);
  std::fflush(file_);
}

}  // namespace sim
}  // namespace omni
