/// @file protocol.hpp
/// @brief The host <-> master microcontroller serial protocol, version 1
///        (docs/serial_protocol.md is the specification; this library is its
///        reference implementation, shared by the host backend (omni_serial)
///        and the firmware (firmware/core), which runs on the STM32 and, for
///        the simulator and the emulator, on the host).
///
/// No dependencies, no allocation, no exceptions, no iostream, fixed buffers:
/// it compiles with arm-none-eabi-g++ -fno-exceptions -fno-rtti.
///
/// Wire format of one frame:  COBS( type u8 | seq u16 | payload | crc16 ) 0x00
/// Little-endian integers, CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no
/// reflection, no final xor) over type|seq|payload, sent little-endian.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace omni {
namespace protocol {

inline constexpr std::uint8_t kProtocolVersion = 1;

/// Largest decoded body (type + seq + payload + crc) the protocol defines.
inline constexpr std::size_t kMaxBodySize = 64;
/// Largest COBS-encoded frame without its 0x00 delimiter (kMaxBodySize + 1
/// overhead byte, since a body is shorter than 254 bytes).
inline constexpr std::size_t kMaxEncodedSize = kMaxBodySize + 1;
inline constexpr std::size_t kHeaderSize = 3;  ///< type + seq
inline constexpr std::size_t kCrcSize = 2;

/// Message types. 0x01..0x3F host -> MCU, 0x40..0x7F MCU -> host.
enum class MsgType : std::uint8_t {
  kHello = 0x01,          ///< host: start a session (handshake)
  kSetSpeeds = 0x02,      ///< host: four wheel speed set points
  kSetGains = 0x03,       ///< host: wheel PID gains (all four loops)
  kHeartbeat = 0x04,      ///< host: link keep-alive, echoed by the MCU
  kInfo = 0x41,           ///< MCU: handshake reply (robot facts)
  kTelemetry = 0x42,      ///< MCU: one sensor sample
  kStatus = 0x43,         ///< MCU: fault flags and link counters (2 Hz)
  kHeartbeatEcho = 0x44,  ///< MCU: reply to kHeartbeat
  kAck = 0x45,            ///< MCU: result of kSetGains (and rejected kHello)
  // The plant link of the processor-in-the-loop image (USART2 in QEMU,
  // docs/firmware.md "Processor in the loop"); never on the host link.
  kPlantSensors = 0x20,  ///< plant: encoder and follower counts gained in one tick
  kPlantImu = 0x21,      ///< plant: a new IMU reading (register units)
  kPlantConfig = 0x22,   ///< plant: the wheel loops' settings, once at boot
  kPlantDuties = 0x60,   ///< PIL MCU: the four signed duties after one tick, stamped with it
  kFaults = 0x46,         ///< MCU: fault word, after each kStatus (only if kHello asked)
};

/// Payload size of each type (fixed; a frame of another size is rejected).
/// Returns 0 for unknown types.
std::size_t payloadSize(std::uint8_t type);

// ---------------------------------------------------------------------------
// Scale factors of the fixed-point fields.
// ---------------------------------------------------------------------------
inline constexpr double kSpeedLsbRadS = 0.002;            ///< wheel speeds, i16: +-65.534 rad/s
inline constexpr double kAccelLsbMs2 = 9.80665 / 8192.0;  ///< +-4 g full scale, i16
// pi written out: omni_protocol depends on nothing, not even omni_core (omni::kPi).
inline constexpr double kGyroLsbRadS =
    (3.14159265358979323846 / 180.0) / 131.0;    ///< +-250 deg/s, i16
inline constexpr double kMagLsbTesla = 0.15e-6;  ///< 0.15 uT (AK8963 16-bit), i16

/// Telemetry and status flag bits.
enum Flags : std::uint16_t {
  kFlagImuNew = 1u << 0,           ///< telemetry: IMU produced a new reading for this sample
  kFlagWatchdogStop = 1u << 1,     ///< motors stopped by the MCU watchdog (no set point in time)
  kFlagSetpointClamped = 1u << 2,  ///< a set point was outside the MCU's limit and was clamped
  kFlagPlantFault = 1u << 3,       ///< the motor/sensor side reports a fault
  kFlagNoSession = 1u << 4,        ///< status: no host session (no kHello since boot)
};

/// HelloMsg::capabilities bits: what the host understands beyond the first
/// protocol v1. An MCU sends a message only to a host that asked for it, so
/// an older host (capabilities 0) sees exactly the stream it was written for.
enum HelloCapability : std::uint8_t {
  kCapFaults = 1u << 0,  ///< send kFaults after every kStatus and after kInfo
};

/// Results in kAck.
enum class AckResult : std::uint8_t { kOk = 0, kBadValue = 1, kBusy = 2, kBadVersion = 3 };

// ---------------------------------------------------------------------------
// Messages (decoded, host units where the field is fixed point on the wire).
// ---------------------------------------------------------------------------
struct HelloMsg {  // 6 bytes
  std::uint8_t version = kProtocolVersion;
  /// HelloCapability bits (was "reserved, 0": a firmware that predates them
  /// ignores the byte, so a newer host still gets its session).
  std::uint8_t capabilities = 0;
  std::uint32_t host_nonce = 0;  ///< echoed in kInfo to pair request and reply
};

struct SetSpeedsMsg {  // 8 bytes: i16[4], LSB kSpeedLsbRadS
  std::array<std::int16_t, 4> speed_raw{};
};

struct SetGainsMsg {  // 12 bytes: f32 kp [V per rad/s], ti [s], td [s] (ideal form)
  float kp = 0.f, ti_s = 0.f, td_s = 0.f;
};

struct HeartbeatMsg {  // 4 bytes
  std::uint32_t host_time_us = 0;
};

struct InfoMsg {  // 28 bytes
  std::uint8_t version = kProtocolVersion;
  std::uint8_t firmware_major = 0, firmware_minor = 0;
  std::uint8_t motor_counter_bits = 32;
  std::uint8_t follower_counter_bits = 16;
  std::uint8_t reserved = 0;
  std::uint16_t watchdog_ms = 0;              ///< motor watchdog time-out
  std::uint32_t telemetry_period_us = 10000;  ///< period of kTelemetry
  std::uint32_t motor_counts_per_rev = 0;     ///< counts per wheel revolution
  std::uint32_t follower_counts_per_rev = 0;  ///< counts per follower wheel revolution
  std::uint32_t boot_id = 0;                  ///< changes at every MCU boot/reset
  std::uint32_t host_nonce = 0;               ///< copied from kHello
};

struct TelemetryMsg {                              // 56 bytes
  std::uint32_t mcu_time_us = 0;                   ///< MCU clock, wraps at 2^32 us (71.6 min)
  std::array<std::uint32_t, 4> motor_counts{};     ///< raw, modulo 2^motor_counter_bits
  std::array<std::uint16_t, 3> follower_counts{};  ///< raw, modulo 2^follower_counter_bits (<= 16)
  std::array<std::int16_t, 4> wheel_speed_raw{};   ///< LSB kSpeedLsbRadS
  std::array<std::int16_t, 3> accel_raw{};         ///< LSB kAccelLsbMs2, body axes
  std::array<std::int16_t, 3> gyro_raw{};          ///< LSB kGyroLsbRadS
  std::array<std::int16_t, 3> mag_raw{};           ///< LSB kMagLsbTesla
  std::uint16_t flags = 0;                         ///< Flags
  std::uint16_t setpoint_seq = 0;                  ///< header seq of the last kSetSpeeds applied
};

struct StatusMsg {  // 20 bytes
  std::uint32_t boot_id = 0;
  std::uint32_t mcu_time_us = 0;
  std::uint16_t flags = 0;
  std::uint16_t rx_frames_ok = 0;       ///< cumulative, wraps
  std::uint16_t rx_crc_errors = 0;      ///< cumulative, wraps
  std::uint16_t rx_framing_errors = 0;  ///< COBS/size/unknown-type errors, cumulative, wraps
  std::uint16_t watchdog_trips = 0;     ///< cumulative, wraps
  std::uint16_t tx_overflows = 0;       ///< frames the MCU could not queue, cumulative, wraps
};

/// The MCU's fault word (omni_protocol/faults.hpp names every bit). Sent
/// right after kInfo and after every kStatus to a host whose kHello set
/// kCapFaults.
struct FaultsMsg {                  // 16 bytes
  std::uint32_t boot_id = 0;        ///< as kStatus: the word belongs to this boot
  std::uint32_t faults = 0;         ///< FaultBit bits, latched since boot
  std::uint32_t tick_overruns = 0;  ///< 1 kHz ticks the MCU missed since boot, cumulative
  std::uint8_t config_error = 0;    ///< the firmware's ConfigError code (0 = none)
  std::uint8_t runaway_wheels = 0;  ///< bit i: wheel i's runaway fault (also in `faults`)
  std::uint16_t reserved = 0;
};

struct HeartbeatEchoMsg {          // 8 bytes
  std::uint32_t host_time_us = 0;  ///< copied from kHeartbeat
  std::uint32_t mcu_time_us = 0;
};

struct AckMsg {  // 4 bytes
  std::uint8_t acked_type = 0;
  std::uint16_t acked_seq = 0;
  std::uint8_t result = 0;  ///< AckResult
};

/// kPlantSensors (12 bytes): the counts the board's counters gained during
/// the last tick's physics (what the plant did with the previous duties),
/// for MCU tick `tick_low` (low 8 bits: a check that the two sides are in
/// step). Deltas, not counts: every byte from the plant into QEMU costs a
/// round of QEMU's main loop (docs/firmware.md, measured), so the frame is
/// as short as the physics allows (a wheel turns < 32767 counts per ms).
struct PlantSensorsMsg {
  std::uint8_t tick_low = 0;
  std::array<std::int16_t, 4> motor_delta{};    ///< motor encoder counts gained this tick
  std::array<std::int8_t, 3> follower_delta{};  ///< follower counts gained this tick
};

/// kPlantImu (19 bytes): a new IMU reading for MCU tick `tick_low`, sent just
/// before that tick's kPlantSensors (at the IMU's rate, not every tick).
struct PlantImuMsg {
  std::uint8_t tick_low = 0;
  std::array<std::int16_t, 3> accel_raw{};  ///< LSB kAccelLsbMs2, body axes
  std::array<std::int16_t, 3> gyro_raw{};   ///< LSB kGyroLsbRadS
  std::array<std::int16_t, 3> mag_raw{};    ///< LSB kMagLsbTesla
};

/// kPlantConfig (20 bytes): robot.yaml's wheel-loop settings, sent with the
/// answer to the boot PLANT_DUTIES, so that the image in the loop runs the
/// loops the SITL emulator runs (the release image has them compiled in).
struct PlantConfigMsg {
  float kp_v_per_rad_s = 0.f, ti_s = 0.f, td_s = 0.f;
  float derivative_filter_tau_s = 0.f;
  float max_wheel_speed_rad_s = 0.f;
};

/// kPlantDuties (20 bytes): the H-bridge outputs the firmware set in tick
/// `tick` (0: at boot, before any tick), duty in [-1, 1], negative = reverse.
struct PlantDutiesMsg {
  std::uint32_t tick = 0;
  std::array<float, 4> duty{};
};

// ---------------------------------------------------------------------------
// Primitives
// ---------------------------------------------------------------------------
/// CRC-16/CCITT-FALSE. crc16Ccitt("123456789") == 0x29B1.
std::uint16_t crc16Ccitt(const std::uint8_t* data, std::size_t size, std::uint16_t crc = 0xFFFF);
/// The same CRC computed bit by bit (the reference the table-driven
/// crc16Ccitt is tested against; not used on the frame path).
std::uint16_t crc16CcittBitwise(const std::uint8_t* data, std::size_t size,
                                std::uint16_t crc = 0xFFFF);

/// COBS-encodes `size` bytes into `out` (capacity >= size + size/254 + 1).
/// Returns the encoded length (no delimiter), or 0 if out_capacity is too small.
std::size_t cobsEncode(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                       std::size_t out_capacity);
/// Decodes one COBS frame (no delimiter). Returns the decoded length, or 0 on
/// a malformed frame (a zero byte inside, a code running past the end) or if
/// out_capacity is too small.
std::size_t cobsDecode(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                       std::size_t out_capacity);

/// A decoded frame: type, sequence number and payload bytes.
struct Frame {
  std::uint8_t type = 0;
  std::uint16_t seq = 0;
  std::uint8_t payload_size = 0;
  std::array<std::uint8_t, kMaxBodySize> payload{};
};

/// One encoded frame ready for the wire, 0x00 delimiter included.
struct WireFrame {
  std::array<std::uint8_t, kMaxEncodedSize + 1> bytes{};
  std::size_t size = 0;
};

/// Builds the wire bytes of one frame (payload of payloadSize(type) bytes).
/// Returns false if the type is unknown or the size does not match.
bool encodeFrame(std::uint8_t type, std::uint16_t seq, const std::uint8_t* payload,
                 std::size_t payload_size, WireFrame& out);

// Message <-> payload. pack*() write exactly payloadSize(type) bytes;
// unpack*() return false if the frame is not of that type and size.
void pack(const HelloMsg& m, std::uint8_t* p);
void pack(const SetSpeedsMsg& m, std::uint8_t* p);
void pack(const SetGainsMsg& m, std::uint8_t* p);
void pack(const HeartbeatMsg& m, std::uint8_t* p);
void pack(const InfoMsg& m, std::uint8_t* p);
void pack(const TelemetryMsg& m, std::uint8_t* p);
void pack(const StatusMsg& m, std::uint8_t* p);
void pack(const HeartbeatEchoMsg& m, std::uint8_t* p);
void pack(const AckMsg& m, std::uint8_t* p);
void pack(const PlantSensorsMsg& m, std::uint8_t* p);
void pack(const PlantImuMsg& m, std::uint8_t* p);
void pack(const PlantConfigMsg& m, std::uint8_t* p);
void pack(const PlantDutiesMsg& m, std::uint8_t* p);
void pack(const FaultsMsg& m, std::uint8_t* p);
bool unpack(const Frame& f, HelloMsg& m);
bool unpack(const Frame& f, SetSpeedsMsg& m);
bool unpack(const Frame& f, SetGainsMsg& m);
bool unpack(const Frame& f, HeartbeatMsg& m);
bool unpack(const Frame& f, InfoMsg& m);
bool unpack(const Frame& f, TelemetryMsg& m);
bool unpack(const Frame& f, StatusMsg& m);
bool unpack(const Frame& f, HeartbeatEchoMsg& m);
bool unpack(const Frame& f, AckMsg& m);
bool unpack(const Frame& f, PlantSensorsMsg& m);
bool unpack(const Frame& f, PlantImuMsg& m);
bool unpack(const Frame& f, PlantConfigMsg& m);
bool unpack(const Frame& f, PlantDutiesMsg& m);
bool unpack(const Frame& f, FaultsMsg& m);

/// The MsgType of each message struct.
constexpr MsgType typeOf(const HelloMsg&) { return MsgType::kHello; }
constexpr MsgType typeOf(const SetSpeedsMsg&) { return MsgType::kSetSpeeds; }
constexpr MsgType typeOf(const SetGainsMsg&) { return MsgType::kSetGains; }
constexpr MsgType typeOf(const HeartbeatMsg&) { return MsgType::kHeartbeat; }
constexpr MsgType typeOf(const InfoMsg&) { return MsgType::kInfo; }
constexpr MsgType typeOf(const TelemetryMsg&) { return MsgType::kTelemetry; }
constexpr MsgType typeOf(const StatusMsg&) { return MsgType::kStatus; }
constexpr MsgType typeOf(const HeartbeatEchoMsg&) { return MsgType::kHeartbeatEcho; }
constexpr MsgType typeOf(const AckMsg&) { return MsgType::kAck; }
constexpr MsgType typeOf(const PlantSensorsMsg&) { return MsgType::kPlantSensors; }
constexpr MsgType typeOf(const PlantImuMsg&) { return MsgType::kPlantImu; }
constexpr MsgType typeOf(const PlantConfigMsg&) { return MsgType::kPlantConfig; }
constexpr MsgType typeOf(const PlantDutiesMsg&) { return MsgType::kPlantDuties; }
constexpr MsgType typeOf(const FaultsMsg&) { return MsgType::kFaults; }

/// Encodes a message struct as a frame.
template <class Msg>
bool encodeMessage(const Msg& m, std::uint16_t seq, WireFrame& out) {
  std::array<std::uint8_t, kMaxBodySize> p{};
  pack(m, p.data());
  const auto t = static_cast<std::uint8_t>(typeOf(m));
  return encodeFrame(t, seq, p.data(), payloadSize(t), out);
}

/// Any physical value -> i16 with the given LSB (rounded, saturated at
/// +-32767; NaN -> 0, +-inf -> +-32767). Templated on the scalar so that the
/// firmware packs its float values without double arithmetic.
template <class T>
std::int16_t toRaw16(T value, T lsb) {
  if (!std::isfinite(value)) return std::isnan(value) ? 0 : (value > T(0) ? 32767 : -32767);
  const T r = std::round(value / lsb);
  if (r > T(32767)) return 32767;
  if (r < T(-32767)) return -32767;
  return static_cast<std::int16_t>(r);
}
/// Wheel speed [rad/s] <-> i16 (rounded, saturated; non-finite -> 0).
inline std::int16_t speedToRaw(double rad_s) {
  if (!std::isfinite(rad_s)) return 0;
  return toRaw16(rad_s, kSpeedLsbRadS);
}
inline double rawToSpeed(std::int16_t raw) { return raw * kSpeedLsbRadS; }

/// Bytes on the wire of a frame of `type` (COBS overhead and delimiter included).
std::size_t wireSize(std::uint8_t type);

}  // namespace protocol
}  // namespace omni
