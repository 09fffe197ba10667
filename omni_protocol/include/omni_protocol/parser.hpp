/// @file parser.hpp
/// @brief Byte stream -> validated frames. Survives garbage, split and merged
///        frames, bit flips, oversize and unknown frames: every bad frame is
///        dropped and counted, and parsing resumes at the next 0x00 delimiter.
///        Fixed storage, no allocation, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "omni_protocol/protocol.hpp"

namespace omni {
namespace protocol {

/// Why frames were dropped (cumulative).
struct ParserCounters {
  std::uint64_t bytes = 0;         ///< bytes fed
  std::uint64_t frames_ok = 0;     ///< frames passed on
  std::uint64_t crc_errors = 0;    ///< COBS-valid, CRC mismatch
  std::uint64_t cobs_errors = 0;   ///< malformed COBS or shorter than header + CRC
  std::uint64_t oversize = 0;      ///< more than kMaxEncodedSize bytes before a delimiter
  std::uint64_t unknown_type = 0;  ///< CRC-valid, type not in the protocol
  std::uint64_t bad_size = 0;      ///< CRC-valid, payload size wrong for its type
  std::uint64_t dropped() const {
    return crc_errors + cobs_errors + oversize + unknown_type + bad_size;
  }
};

class FrameParser {
 public:
  /// Feeds bytes; calls `on_frame(const Frame&)` for every valid frame, in
  /// order. Returns the number of valid frames found in this call.
  template <class OnFrame>
  std::size_t feed(const std::uint8_t* data, std::size_t size, OnFrame&& on_frame) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < size; ++i) {
      if (push(data[i])) {
        on_frame(static_cast<const Frame&>(frame_));
        ++n;
      }
    }
    return n;
  }

  /// Feeds one byte; returns true when it completed a valid frame (frame()).
  bool push(std::uint8_t byte);
  const Frame& frame() const { return frame_; }

  const ParserCounters& counters() const { return counters_; }
  /// Drops a partial frame (after a reconnect).
  void reset() {
    length_ = 0;
    discarding_ = false;
  }

 private:
  bool finish();

  std::uint8_t buffer_[kMaxEncodedSize]{};
  std::size_t length_ = 0;
  bool discarding_ = false;
  Frame frame_{};
  ParserCounters counters_{};
};

/// Extends a 16-bit sequence number to 64 bits and counts gaps (lost frames).
class SequenceTracker {
 public:
  /// Returns the number of frames missing before `seq` (0 if in order; a
  /// repeated or older number counts as a restart and returns 0).
  std::uint32_t update(std::uint16_t seq) {
    std::uint32_t lost = 0;
    if (have_) {
      const std::uint16_t gap = static_cast<std::uint16_t>(seq - last_);
      // Forward gaps below half the range are losses; anything else is a
      // duplicate or a sender restart.
      if (gap != 0 && gap < 0x8000u) lost = gap - 1u;
    }
    last_ = seq;
    have_ = true;
    lost_ += lost;
    return lost;
  }
  void reset() { have_ = false; }
  std::uint64_t lost() const { return lost_; }

 private:
  std::uint16_t last_ = 0;
  bool have_ = false;
  std::uint64_t lost_ = 0;
};

}  // namespace protocol
}  // namespace omni
