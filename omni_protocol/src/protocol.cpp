#include "omni_protocol/protocol.hpp"

#include <cstring>
#include <limits>

namespace omni {
namespace protocol {

namespace {

// Little-endian writers/readers over a cursor.
struct Writer {
  std::uint8_t* p;
  void u8(std::uint8_t v) { *p++ = v; }
  void u16(std::uint16_t v) {
    *p++ = static_cast<std::uint8_t>(v);
    *p++ = static_cast<std::uint8_t>(v >> 8);
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void f32(float v) {
    static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "IEEE-754 float");
    std::uint32_t u = 0;
    std::memcpy(&u, &v, 4);
    u32(u);
  }
};

struct Reader {
  const std::uint8_t* p;
  std::uint8_t u8() { return *p++; }
  std::uint16_t u16() {
    const std::uint16_t v = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
    p += 2;
    return v;
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
    p += 4;
    return v;
  }
  float f32() {
    const std::uint32_t u = u32();
    float v = 0.f;
    std::memcpy(&v, &u, 4);
    return v;
  }
};

bool is(const Frame& f, MsgType t) {
  return f.type == static_cast<std::uint8_t>(t) && f.payload_size == payloadSize(f.type);
}

}  // namespace

std::size_t payloadSize(std::uint8_t type) {
  switch (static_cast<MsgType>(type)) {
    case MsgType::kHello:
      return 6;
    case MsgType::kSetSpeeds:
      return 8;
    case MsgType::kSetGains:
      return 12;
    case MsgType::kHeartbeat:
      return 4;
    case MsgType::kInfo:
      return 28;
    case MsgType::kTelemetry:
      return 56;
    case MsgType::kStatus:
      return 20;
    case MsgType::kHeartbeatEcho:
      return 8;
    case MsgType::kAck:
      return 4;
    case MsgType::kPlantSensors:
      return 12;
    case MsgType::kPlantImu:
      return 19;
    case MsgType::kPlantConfig:
    case MsgType::kPlantDuties:
      return 20;
    case MsgType::kFaults:
      return 16;
  }
  return 0;
}

std::size_t wireSize(std::uint8_t type) {
  const std::size_t body = kHeaderSize + payloadSize(type) + kCrcSize;
  return body + body / 254 + 1 + 1;
}

namespace {

/// One byte of CRC-16/CCITT (poly 0x1021, MSB first), bit by bit: the
/// definition the table below is built from.
constexpr std::uint16_t crc16CcittByteBitwise(std::uint16_t crc_in_high_byte) {
  std::uint16_t crc = crc_in_high_byte;
  for (int b = 0; b < 8; ++b) {
    crc = (crc & 0x8000u) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021u)
                          : static_cast<std::uint16_t>(crc << 1);
  }
  return crc;
}

struct Crc16Table {
  std::uint16_t entry[256];
};

constexpr Crc16Table makeCrc16Table() {
  Crc16Table t{};
  for (int i = 0; i < 256; ++i)
    t.entry[i] = crc16CcittByteBitwise(static_cast<std::uint16_t>(i << 8));
  return t;
}

// 512 bytes of flash on the MCU. Why a table: bit by bit the CRC over a
// telemetry frame's 61-byte body costs ~2,700 instructions (44 a byte) on the
// Cortex-M4, most of the 1 kHz tick that packs telemetry (docs/firmware.md);
// a table lookup per byte is ~8.
constexpr Crc16Table kCrc16Table = makeCrc16Table();

}  // namespace

std::uint16_t crc16Ccitt(const std::uint8_t* data, std::size_t size, std::uint16_t crc) {
  for (std::size_t i = 0; i < size; ++i) {
    const auto index = static_cast<std::uint8_t>((crc >> 8) ^ data[i]);
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrc16Table.entry[index]);
  }
  return crc;
}

std::uint16_t crc16CcittBitwise(const std::uint8_t* data, std::size_t size, std::uint16_t crc) {
  for (std::size_t i = 0; i < size; ++i) {
    crc = crc16CcittByteBitwise(
        static_cast<std::uint16_t>(crc ^ (static_cast<std::uint16_t>(data[i]) << 8)));
  }
  return crc;
}

std::size_t cobsEncode(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                       std::size_t out_capacity) {
  const std::size_t cap = out_capacity;
  if (cap < size + size / 254 + 1) return 0;
  std::size_t code_at = 0;  // where the current block's code byte goes
  std::size_t o = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < size; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    } else {
      out[o++] = in[i];
      if (++code == 0xFF) {
        out[code_at] = code;
        code_at = o++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return o;
}

std::size_t cobsDecode(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                       std::size_t out_capacity) {
  const std::size_t cap = out_capacity;
  std::size_t i = 0, o = 0;
  while (i < size) {
    const std::uint8_t code = in[i++];
    if (code == 0) return 0;
    if (i + (code - 1u) > size) return 0;  // block runs past the end
    for (std::uint8_t k = 1; k < code; ++k) {
      if (in[i] == 0 || o >= cap) return 0;
      out[o++] = in[i++];
    }
    // A zero follows every block except the last and except after a 0xFF block.
    if (code != 0xFF && i < size) {
      if (o >= cap) return 0;
      out[o++] = 0;
    }
  }
  return o;
}

bool encodeFrame(std::uint8_t type, std::uint16_t seq, const std::uint8_t* payload,
                 std::size_t payload_size, WireFrame& out) {
  const std::size_t expected = payloadSize(type);
  if (expected == 0 || payload_size != expected) return false;
  std::uint8_t body[kMaxBodySize];
  body[0] = type;
  body[1] = static_cast<std::uint8_t>(seq);
  body[2] = static_cast<std::uint8_t>(seq >> 8);
  std::memcpy(body + kHeaderSize, payload, payload_size);
  const std::size_t n = kHeaderSize + payload_size;
  const std::uint16_t crc = crc16Ccitt(body, n);
  body[n] = static_cast<std::uint8_t>(crc);
  body[n + 1] = static_cast<std::uint8_t>(crc >> 8);
  const std::size_t enc = cobsEncode(body, n + kCrcSize, out.bytes.data(), out.bytes.size() - 1);
  if (enc == 0) return false;
  out.bytes[enc] = 0x00;
  out.size = enc + 1;
  return true;
}

// --- pack -------------------------------------------------------------------
void pack(const HelloMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u8(m.version);
  w.u8(m.capabilities);
  w.u32(m.host_nonce);
}
void pack(const SetSpeedsMsg& m, std::uint8_t* p) {
  Writer w{p};
  for (auto v : m.speed_raw) w.i16(v);
}
void pack(const SetGainsMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.f32(m.kp);
  w.f32(m.ti_s);
  w.f32(m.td_s);
}
void pack(const HeartbeatMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u32(m.host_time_us);
}
void pack(const InfoMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u8(m.version);
  w.u8(m.firmware_major);
  w.u8(m.firmware_minor);
  w.u8(m.motor_counter_bits);
  w.u8(m.follower_counter_bits);
  w.u8(m.reserved);
  w.u16(m.watchdog_ms);
  w.u32(m.telemetry_period_us);
  w.u32(m.motor_counts_per_rev);
  w.u32(m.follower_counts_per_rev);
  w.u32(m.boot_id);
  w.u32(m.host_nonce);
}
void pack(const TelemetryMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u32(m.mcu_time_us);
  for (auto v : m.motor_counts) w.u32(v);
  for (auto v : m.follower_counts) w.u16(v);
  for (auto v : m.wheel_speed_raw) w.i16(v);
  for (auto v : m.accel_raw) w.i16(v);
  for (auto v : m.gyro_raw) w.i16(v);
  for (auto v : m.mag_raw) w.i16(v);
  w.u16(m.flags);
  w.u16(m.setpoint_seq);
}
void pack(const StatusMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u32(m.boot_id);
  w.u32(m.mcu_time_us);
  w.u16(m.flags);
  w.u16(m.rx_frames_ok);
  w.u16(m.rx_crc_errors);
  w.u16(m.rx_framing_errors);
  w.u16(m.watchdog_trips);
  w.u16(m.tx_overflows);
}
void pack(const HeartbeatEchoMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u32(m.host_time_us);
  w.u32(m.mcu_time_us);
}
void pack(const FaultsMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u32(m.boot_id);
  w.u32(m.faults);
  w.u32(m.tick_overruns);
  w.u8(m.config_error);
  w.u8(m.runaway_wheels);
  w.u16(m.reserved);
}
void pack(const AckMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u8(m.acked_type);
  w.u16(m.acked_seq);
  w.u8(m.result);
}

void pack(const PlantSensorsMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u8(m.tick_low);
  for (auto v : m.motor_delta) w.i16(v);
  for (auto v : m.follower_delta) w.u8(static_cast<std::uint8_t>(v));
}
void pack(const PlantImuMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u8(m.tick_low);
  for (auto v : m.accel_raw) w.i16(v);
  for (auto v : m.gyro_raw) w.i16(v);
  for (auto v : m.mag_raw) w.i16(v);
}
void pack(const PlantConfigMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.f32(m.kp_v_per_rad_s);
  w.f32(m.ti_s);
  w.f32(m.td_s);
  w.f32(m.derivative_filter_tau_s);
  w.f32(m.max_wheel_speed_rad_s);
}
void pack(const PlantDutiesMsg& m, std::uint8_t* p) {
  Writer w{p};
  w.u32(m.tick);
  for (auto v : m.duty) w.f32(v);
}

// --- unpack -----------------------------------------------------------------
bool unpack(const Frame& f, HelloMsg& m) {
  if (!is(f, MsgType::kHello)) return false;
  Reader r{f.payload.data()};
  m.version = r.u8();
  m.capabilities = r.u8();
  m.host_nonce = r.u32();
  return true;
}
bool unpack(const Frame& f, SetSpeedsMsg& m) {
  if (!is(f, MsgType::kSetSpeeds)) return false;
  Reader r{f.payload.data()};
  for (auto& v : m.speed_raw) v = r.i16();
  return true;
}
bool unpack(const Frame& f, SetGainsMsg& m) {
  if (!is(f, MsgType::kSetGains)) return false;
  Reader r{f.payload.data()};
  m.kp = r.f32();
  m.ti_s = r.f32();
  m.td_s = r.f32();
  return true;
}
bool unpack(const Frame& f, HeartbeatMsg& m) {
  if (!is(f, MsgType::kHeartbeat)) return false;
  Reader r{f.payload.data()};
  m.host_time_us = r.u32();
  return true;
}
bool unpack(const Frame& f, InfoMsg& m) {
  if (!is(f, MsgType::kInfo)) return false;
  Reader r{f.payload.data()};
  m.version = r.u8();
  m.firmware_major = r.u8();
  m.firmware_minor = r.u8();
  m.motor_counter_bits = r.u8();
  m.follower_counter_bits = r.u8();
  m.reserved = r.u8();
  m.watchdog_ms = r.u16();
  m.telemetry_period_us = r.u32();
  m.motor_counts_per_rev = r.u32();
  m.follower_counts_per_rev = r.u32();
  m.boot_id = r.u32();
  m.host_nonce = r.u32();
  return true;
}
bool unpack(const Frame& f, TelemetryMsg& m) {
  if (!is(f, MsgType::kTelemetry)) return false;
  Reader r{f.payload.data()};
  m.mcu_time_us = r.u32();
  for (auto& v : m.motor_counts) v = r.u32();
  for (auto& v : m.follower_counts) v = r.u16();
  for (auto& v : m.wheel_speed_raw) v = r.i16();
  for (auto& v : m.accel_raw) v = r.i16();
  for (auto& v : m.gyro_raw) v = r.i16();
  for (auto& v : m.mag_raw) v = r.i16();
  m.flags = r.u16();
  m.setpoint_seq = r.u16();
  return true;
}
bool unpack(const Frame& f, StatusMsg& m) {
  if (!is(f, MsgType::kStatus)) return false;
  Reader r{f.payload.data()};
  m.boot_id = r.u32();
  m.mcu_time_us = r.u32();
  m.flags = r.u16();
  m.rx_frames_ok = r.u16();
  m.rx_crc_errors = r.u16();
  m.rx_framing_errors = r.u16();
  m.watchdog_trips = r.u16();
  m.tx_overflows = r.u16();
  return true;
}
bool unpack(const Frame& f, FaultsMsg& m) {
  if (!is(f, MsgType::kFaults)) return false;
  Reader r{f.payload.data()};
  m.boot_id = r.u32();
  m.faults = r.u32();
  m.tick_overruns = r.u32();
  m.config_error = r.u8();
  m.runaway_wheels = r.u8();
  m.reserved = r.u16();
  return true;
}
bool unpack(const Frame& f, HeartbeatEchoMsg& m) {
  if (!is(f, MsgType::kHeartbeatEcho)) return false;
  Reader r{f.payload.data()};
  m.host_time_us = r.u32();
  m.mcu_time_us = r.u32();
  return true;
}
bool unpack(const Frame& f, AckMsg& m) {
  if (!is(f, MsgType::kAck)) return false;
  Reader r{f.payload.data()};
  m.acked_type = r.u8();
  m.acked_seq = r.u16();
  m.result = r.u8();
  return true;
}

bool unpack(const Frame& f, PlantSensorsMsg& m) {
  if (!is(f, MsgType::kPlantSensors)) return false;
  Reader r{f.payload.data()};
  m.tick_low = r.u8();
  for (auto& v : m.motor_delta) v = r.i16();
  for (auto& v : m.follower_delta) v = static_cast<std::int8_t>(r.u8());
  return true;
}
bool unpack(const Frame& f, PlantImuMsg& m) {
  if (!is(f, MsgType::kPlantImu)) return false;
  Reader r{f.payload.data()};
  m.tick_low = r.u8();
  for (auto& v : m.accel_raw) v = r.i16();
  for (auto& v : m.gyro_raw) v = r.i16();
  for (auto& v : m.mag_raw) v = r.i16();
  return true;
}
bool unpack(const Frame& f, PlantConfigMsg& m) {
  if (!is(f, MsgType::kPlantConfig)) return false;
  Reader r{f.payload.data()};
  m.kp_v_per_rad_s = r.f32();
  m.ti_s = r.f32();
  m.td_s = r.f32();
  m.derivative_filter_tau_s = r.f32();
  m.max_wheel_speed_rad_s = r.f32();
  return true;
}
bool unpack(const Frame& f, PlantDutiesMsg& m) {
  if (!is(f, MsgType::kPlantDuties)) return false;
  Reader r{f.payload.data()};
  m.tick = r.u32();
  for (auto& v : m.duty) v = r.f32();
  return true;
}

}  // namespace protocol
}  // namespace omni
