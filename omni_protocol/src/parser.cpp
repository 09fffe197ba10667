#include "omni_protocol/parser.hpp"

#include <cstring>

namespace omni {
namespace protocol {

bool FrameParser::push(std::uint8_t byte) {
  ++counters_.bytes;
  if (byte != 0x00) {
    if (discarding_) return false;
    if (length_ == kMaxEncodedSize) {  // no delimiter in time: oversize, skip to the next 0x00
      ++counters_.oversize;
      discarding_ = true;
      length_ = 0;
      return false;
    }
    buffer_[length_++] = byte;
    return false;
  }
  // Delimiter.
  if (discarding_) {
    discarding_ = false;
    length_ = 0;
    return false;
  }
  if (length_ == 0) return false;  // empty frame: idle/resync filler, not an error
  const bool ok = finish();
  length_ = 0;
  return ok;
}

bool FrameParser::finish() {
  std::uint8_t body[kMaxBodySize];
  const std::size_t n = cobsDecode(buffer_, length_, body, sizeof body);
  if (n < kHeaderSize + kCrcSize) {
    ++counters_.cobs_errors;
    return false;
  }
  const std::size_t covered = n - kCrcSize;
  const std::uint16_t crc = static_cast<std::uint16_t>(body[covered] | (body[covered + 1] << 8));
  if (crc16Ccitt(body, covered) != crc) {
    ++counters_.crc_errors;
    return false;
  }
  const std::size_t expected = payloadSize(body[0]);
  if (expected == 0) {
    ++counters_.unknown_type;
    return false;
  }
  const std::size_t payload = covered - kHeaderSize;
  if (payload != expected) {
    ++counters_.bad_size;
    return false;
  }
  frame_.type = body[0];
  frame_.seq = static_cast<std::uint16_t>(body[1] | (body[2] << 8));
  frame_.payload_size = static_cast<std::uint8_t>(payload);
  std::memcpy(frame_.payload.data(), body + kHeaderSize, payload);
  ++counters_.frames_ok;
  return true;
}

}  // namespace protocol
}  // namespace omni
