// `omni probe`: the first thing a hardware user runs. Opens the serial link
// to the master microcontroller, does the protocol v1 handshake
// (docs/serial_protocol.md), listens for a few seconds while sending
// heartbeats, and reports what the MCU says about itself and how the link
// behaves. It never sends SET_SPEEDS or SET_GAINS: probing does not move the
// robot.
//
// It uses the protocol library and the frame parser of omni_serial directly
// (and its baudConstant()), not SerialRobot: a probe must see the raw
// replies (an ACK "bad version", a wrong INFO), which the backend turns into
// a fault, and must measure the heartbeat round trip per echo.
#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "omni_serial/parser.hpp"
#include "omni_serial/protocol.hpp"
#include "omni_serial/serial_robot.hpp"

namespace omni {
namespace cli {
namespace {

namespace ps = omni::serial;
using Clock = std::chrono::steady_clock;

constexpr const char* kProbeUsage =
    "usage: omni probe --port DEV [--baud N] [--seconds S] [--json]\n"
    "\n"
    "Checks the serial link to the master microcontroller (or to omni mcu-emulator,\n"
    "or to the firmware in QEMU: firmware/run_qemu.sh): handshake, protocol and\n"
    "firmware version, boot id, telemetry rate on the MCU's own clock, heartbeat\n"
    "round trip (p50/p99), watchdog setting and every link counter. Sends no set\n"
    "points: the robot does not move.\n"
    "\n"
    "options:\n"
    "  --port DEV          serial device (required)\n"
    "  --baud N            line rate (default 115200)\n"
    "  --seconds S         how long to listen after the handshake (default 2, 0.5..600)\n"
    "  --json              one JSON object: protocol_version, firmware_version, boot_id,\n"
    "                      telemetry_hz, heartbeat_rtt_ms_p50, heartbeat_rtt_ms_p99,\n"
    "                      watchdog_ms, frames_ok, crc_errors, frames_lost\n"
    "  --hello-version N   offer protocol version N in HELLO (default 1; for testing\n"
    "                      that an MCU refuses a version it does not speak)\n"
    "\n"
    "exit codes: 0 healthy link, 2 bad option, 4 no device (cannot open DEV),\n"
    "5 no answer to HELLO within 3 s, 6 protocol version mismatch, 7 link unhealthy\n"
    "(no telemetry or no heartbeat echo after the handshake).\n";

constexpr int kExitNoDevice = 4, kExitNoAnswer = 5, kExitWrongVersion = 6, kExitUnhealthy = 7;
constexpr double kConnectTimeoutS = 3.0;
constexpr double kHeartbeatPeriodS = 0.1;

class ProbeFailure : public std::runtime_error {
 public:
  ProbeFailure(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

/// The port, raw 8N1, non-blocking, locked against a second user.
class RawPort {
 public:
  RawPort(const std::string& path, int baud) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0)
      throw ProbeFailure(kExitNoDevice,
                         "no device: cannot open " + path + ": " + std::strerror(errno));
    auto fail = [&](const std::string& what) {
      const std::string why = path + ": " + what + ": " + std::strerror(errno);
      ::close(fd_);
      throw ProbeFailure(kExitNoDevice, "no device: " + why);
    };
    if (!isatty(fd_)) fail("not a terminal device");
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) fail("in use by another process (flock)");
    termios t{};
    if (tcgetattr(fd_, &t) != 0) fail("tcgetattr");
    cfmakeraw(&t);
    t.c_cflag &= ~(CSTOPB | CRTSCTS | PARENB | CSIZE);
    t.c_cflag |= CS8 | CLOCAL | CREAD;
    t.c_cc[VMIN] = 1;
    t.c_cc[VTIME] = 0;
    const speed_t sp = ps::baudConstant(baud);
    cfsetispeed(&t, sp);
    cfsetospeed(&t, sp);
    if (tcsetattr(fd_, TCSANOW, &t) != 0) fail("tcsetattr");
    tcflush(fd_, TCIOFLUSH);
  }
  ~RawPort() { ::close(fd_); }
  RawPort(const RawPort&) = delete;
  RawPort& operator=(const RawPort&) = delete;

  template <class Msg>
  void send(const Msg& m) {
    ps::WireFrame w;
    ps::encodeMessage(m, seq_++, w);
    // Leading delimiter (the protocol's idle rule), then the frame.
    std::uint8_t bytes[ps::kMaxEncodedSize + 2] = {0};
    std::memcpy(bytes + 1, w.bytes.data(), w.size);
    const std::size_t n = w.size + 1;
    const ssize_t r = ::write(fd_, bytes, n);
    if (r != static_cast<ssize_t>(n)) ++tx_short_;
  }
  /// Waits up to `timeout_s` for bytes; feeds them to `parser`, calls `on_frame`.
  template <class OnFrame>
  void receive(double timeout_s, ps::FrameParser& parser, OnFrame&& on_frame) {
    pollfd p{fd_, POLLIN, 0};
    const int ms = std::max(0, static_cast<int>(timeout_s * 1000.0));
    if (::poll(&p, 1, ms) <= 0) return;
    if ((p.revents & (POLLHUP | POLLERR)) != 0 && (p.revents & POLLIN) == 0) {
      throw ProbeFailure(kExitNoDevice, "device hung up");
    }
    std::uint8_t buf[512];
    const ssize_t r = ::read(fd_, buf, sizeof buf);
    if (r > 0) {
      bytes_rx_ += static_cast<std::uint64_t>(r);
      parser.feed(buf, static_cast<std::size_t>(r), on_frame);
    }
  }
  std::uint64_t bytesReceived() const { return bytes_rx_; }
  std::uint64_t shortWrites() const { return tx_short_; }

 private:
  int fd_ = -1;
  std::uint16_t seq_ = 0;
  std::uint64_t bytes_rx_ = 0;
  std::uint64_t tx_short_ = 0;
};

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

struct ProbeResult {
  ps::InfoMsg info{};
  double telemetry_hz = 0.0;
  std::uint64_t telemetry_samples = 0;
  double telemetry_span_s = 0.0;
  std::vector<double> rtt_ms;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t frames_lost = 0;
  ps::ParserCounters parser{};
  bool have_status = false;
  ps::StatusMsg status{};
  std::uint16_t last_flags = 0;
};

ProbeResult runProbe(const std::string& port, int baud, double seconds,
                     std::uint8_t hello_version) {
  RawPort link(port, baud);
  ps::FrameParser parser;
  ps::SequenceTracker seq;
  ProbeResult res;
  std::mt19937 rng(std::random_device{}());
  ps::HelloMsg hello;
  hello.version = hello_version;
  hello.host_nonce = static_cast<std::uint32_t>(rng()) | 1u;

  // --- handshake: HELLO with back-off until INFO (same nonce) or a refusal --
  bool have_info = false;
  std::string refusal;
  const auto t0 = Clock::now();
  double retry_s = 0.1, next_hello_s = 0.0;
  while (!have_info && refusal.empty() && since(t0) < kConnectTimeoutS) {
    if (since(t0) >= next_hello_s) {
      link.send(hello);
      next_hello_s = since(t0) + retry_s;
      retry_s = std::min(1.0, retry_s * 2.0);
    }
    link.receive(0.02, parser, [&](const ps::Frame& f) {
      ps::InfoMsg info;
      ps::AckMsg ack;
      if (ps::unpack(f, info) && info.host_nonce == hello.host_nonce) {
        res.info = info;
        have_info = true;
        if (info.version != ps::kProtocolVersion) {
          refusal = "the MCU speaks protocol version " + std::to_string(info.version) +
                    ", this host speaks " + std::to_string(ps::kProtocolVersion);
        }
      } else if (ps::unpack(f, ack) &&
                 ack.acked_type == static_cast<std::uint8_t>(ps::MsgType::kHello) &&
                 ack.result == static_cast<std::uint8_t>(ps::AckResult::kBadVersion)) {
        refusal = "the MCU refused protocol version " + std::to_string(hello_version) +
                  " (ACK bad version); this host speaks " + std::to_string(ps::kProtocolVersion);
      }
    });
  }
  if (!refusal.empty()) throw ProbeFailure(kExitWrongVersion, port + ": " + refusal);
  if (!have_info) {
    std::ostringstream os;
    os << "no answer: no INFO from " << port << " within " << kConnectTimeoutS << " s of HELLO ("
       << link.bytesReceived() << " bytes and " << parser.counters().frames_ok
       << " valid frames received; check the baud rate (" << baud << ") and the wiring)";
    throw ProbeFailure(kExitNoAnswer, os.str());
  }

  // --- listen: telemetry on the MCU clock, heartbeat round trips, STATUS ----
  bool have_first = false;
  std::uint32_t last_us = 0;
  std::uint64_t span_us = 0;
  const auto listen0 = Clock::now();
  double next_heartbeat_s = 0.0;
  while (since(listen0) < seconds) {
    if (since(listen0) >= next_heartbeat_s) {
      ps::HeartbeatMsg hb;
      hb.host_time_us = static_cast<std::uint32_t>(
          std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch())
              .count());
      link.send(hb);
      ++res.heartbeats_sent;
      next_heartbeat_s += kHeartbeatPeriodS;
    }
    link.receive(0.01, parser, [&](const ps::Frame& f) {
      res.frames_lost += seq.update(f.seq);
      ps::TelemetryMsg tm;
      ps::HeartbeatEchoMsg echo;
      ps::StatusMsg status;
      if (ps::unpack(f, tm)) {
        if (have_first)
          span_us += static_cast<std::uint32_t>(tm.mcu_time_us - last_us);  // wraps correctly
        have_first = true;
        last_us = tm.mcu_time_us;
        ++res.telemetry_samples;
        res.last_flags = tm.flags;
      } else if (ps::unpack(f, echo)) {
        const auto now_us = static_cast<std::uint32_t>(
            std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch())
                .count());
        res.rtt_ms.push_back(static_cast<std::uint32_t>(now_us - echo.host_time_us) / 1000.0);
      } else if (ps::unpack(f, status)) {
        res.status = status;
        res.have_status = true;
      }
    });
  }
  res.parser = parser.counters();
  res.telemetry_span_s = static_cast<double>(span_us) * 1e-6;
  if (res.telemetry_samples >= 2 && span_us > 0) {
    res.telemetry_hz = static_cast<double>(res.telemetry_samples - 1) / res.telemetry_span_s;
  }
  return res;
}

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

void printText(std::ostream& os, const std::string& port, int baud, const ProbeResult& r,
               bool healthy) {
  char line[256];
  os << "omni probe " << port << " at " << baud << " baud: " << (healthy ? "healthy" : "UNHEALTHY")
     << "\n";
  os << "  protocol version   " << int(r.info.version) << " (host " << int(ps::kProtocolVersion)
     << ")\n";
  os << "  firmware version   " << int(r.info.firmware_major) << "." << int(r.info.firmware_minor)
     << "\n";
  os << "  boot id            " << hex32(r.info.boot_id) << "\n";
  std::snprintf(line, sizeof line,
                "  telemetry          %.3f Hz on the MCU clock (%llu samples over %.3f s; INFO "
                "period %u us)\n",
                r.telemetry_hz, static_cast<unsigned long long>(r.telemetry_samples),
                r.telemetry_span_s, r.info.telemetry_period_us);
  os << line;
  std::snprintf(line, sizeof line,
                "  heartbeat RTT      p50 %.3f ms, p99 %.3f ms (%zu echoes of %llu heartbeats)\n",
                percentile(r.rtt_ms, 50), percentile(r.rtt_ms, 99), r.rtt_ms.size(),
                static_cast<unsigned long long>(r.heartbeats_sent));
  os << line;
  os << "  watchdog           " << r.info.watchdog_ms << " ms\n";
  os << "  counters           motor " << int(r.info.motor_counter_bits) << " bit, "
     << r.info.motor_counts_per_rev << " counts/rev; follower " << int(r.info.follower_counter_bits)
     << " bit, " << r.info.follower_counts_per_rev << " counts/rev\n";
  const ps::ParserCounters& p = r.parser;
  os << "  host link          frames_ok " << p.frames_ok << ", crc_errors " << p.crc_errors
     << ", cobs_errors " << p.cobs_errors << ", oversize " << p.oversize << ", unknown_type "
     << p.unknown_type << ", bad_size " << p.bad_size << ", frames_lost " << r.frames_lost
     << ", bytes " << p.bytes << "\n";
  if (r.have_status) {
    const ps::StatusMsg& s = r.status;
    os << "  MCU link (STATUS)  rx_frames_ok " << s.rx_frames_ok << ", rx_crc_errors "
       << s.rx_crc_errors << ", rx_framing_errors " << s.rx_framing_errors << ", watchdog_trips "
       << s.watchdog_trips << ", tx_overflows " << s.tx_overflows << ", flags " << hex32(s.flags)
       << "\n";
  } else {
    os << "  MCU link (STATUS)  no STATUS received (the MCU sends one every 0.5 s)\n";
  }
  std::snprintf(line, sizeof line, "  telemetry flags    0x%04x%s%s%s\n", r.last_flags,
                (r.last_flags & ps::kFlagWatchdogStop) ? " WATCHDOG_STOP" : "",
                (r.last_flags & ps::kFlagPlantFault) ? " PLANT_FAULT" : "",
                (r.last_flags & ps::kFlagSetpointClamped) ? " SETPOINT_CLAMPED" : "");
  os << line;
}

void printJson(std::ostream& os, const ProbeResult& r) {
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", v);
    return std::string(b);
  };
  os << "{\"protocol_version\": " << int(r.info.version) << ", \"firmware_version\": \""
     << int(r.info.firmware_major) << "." << int(r.info.firmware_minor)
     << "\", \"boot_id\": " << r.info.boot_id << ", \"telemetry_hz\": " << num(r.telemetry_hz)
     << ", \"heartbeat_rtt_ms_p50\": " << num(percentile(r.rtt_ms, 50))
     << ", \"heartbeat_rtt_ms_p99\": " << num(percentile(r.rtt_ms, 99))
     << ", \"watchdog_ms\": " << r.info.watchdog_ms << ", \"frames_ok\": " << r.parser.frames_ok
     << ", \"crc_errors\": " << r.parser.crc_errors << ", \"frames_lost\": " << r.frames_lost
     << "}\n";
}

}  // namespace

int cmdProbe(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"port", "baud", "seconds", "hello-version"});
  if (a.flag("help")) {
    std::cout << kProbeUsage;
    return 0;
  }
  if (!a.positional().empty())
    throw UsageError("probe: unexpected argument '" + a.positional()[0] + "'");
  const std::string port = a.value("port", "");
  if (port.empty()) throw UsageError("probe: --port DEV is required (see omni probe --help)");
  const int baud =
      static_cast<int>(Args::count("--baud", a.value("baud", "115200"), 1200, 4000000));
  if (ps::baudConstant(baud) == 0)
    throw UsageError("--baud: " + std::to_string(baud) + " is not a standard termios rate");
  const double seconds = Args::number("--seconds", a.value("seconds", "2"));
  if (seconds < 0.5 || seconds > 600)
    throw UsageError("--seconds: expected 0.5..600, got " + a.value("seconds", ""));
  const auto hello_version = static_cast<std::uint8_t>(Args::count(
      "--hello-version", a.value("hello-version", std::to_string(ps::kProtocolVersion)), 0, 255));
  try {
    const ProbeResult r = runProbe(port, baud, seconds, hello_version);
    const bool healthy = r.telemetry_samples >= 2 && !r.rtt_ms.empty();
    if (a.flag("json")) {
      printJson(std::cout, r);
    } else {
      printText(std::cout, port, baud, r, healthy);
    }
    if (!healthy) {
      std::cerr << "omni probe: link unhealthy: " << r.telemetry_samples
                << " telemetry samples and " << r.rtt_ms.size() << " heartbeat echoes in "
                << seconds << " s after the handshake\n";
      return kExitUnhealthy;
    }
    return 0;
  } catch (const ProbeFailure& e) {
    std::cerr << "omni probe: " << e.what() << "\n";
    return e.code();
  }
}

}  // namespace cli
}  // namespace omni
