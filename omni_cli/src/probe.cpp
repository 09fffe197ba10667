// `omni probe`: the first thing a hardware user runs. Opens the serial link
// to the master microcontroller, does the protocol v1 handshake
// (docs/serial_protocol.md), listens for a few seconds while sending
// heartbeats, and reports what the MCU says about itself and how the link
// behaves. It never sends SET_SPEEDS or SET_GAINS: probing does not move the
// robot.
//
// It drives the host's link session (LinkSession: handshake, heartbeats,
// counters) over the serial port (SerialPort) itself rather than through
// SerialRobot: a probe must report a refused handshake (an ACK "bad version",
// an INFO of another version) by its exit code instead of waiting for a
// session, and must be able to offer another protocol version.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "omni_cli/report.hpp"
#include "omni_config/args.hpp"
#include "omni_config/help_text.hpp"
#include "omni_config/terminal_text.hpp"
#include "omni_config/version.hpp"
#include "omni_host/mcu_faults.hpp"
#include "omni_protocol/faults.hpp"
#include "omni_protocol/protocol.hpp"
#include "omni_serial/link_session.hpp"
#include "omni_serial/serial_port.hpp"
#include "options.hpp"

namespace omni {
namespace cli {
namespace {

namespace ps = omni::protocol;
using omni::serial::LinkSession;
using omni::serial::SerialPort;
using omni::serial::SerialPortError;
using Clock = std::chrono::steady_clock;

constexpr const char* kProbeUsage =
    "usage: omni probe --port DEV [--baud N] [--seconds S] [--json]\n"
    "\n"
    "Checks the serial link to the master microcontroller (or to omni mcu-emulator,\n"
    "or to the firmware in QEMU: firmware/run_qemu.sh): handshake, protocol and\n"
    "firmware version, boot id, telemetry rate on the MCU's own clock, heartbeat\n"
    "round trip (p50/p99), watchdog setting, every link counter and the\n"
    "microcontroller's faults (FAULTS: IMU missing, crystal/PLL, watchdog reset, tick\n"
    "overrun, runaway wheel, ...; docs/firmware.md). Sends no set points: the robot\n"
    "does not move. Healthy (exit 0) needs telemetry and heartbeat echoes, at most 5 %\n"
    "of the telemetry lost (gaps on the MCU's clock), no fault and no PLANT_FAULT flag;\n"
    "else exit 7 with the reasons.\n"
    "\n"
    "options:\n"
    "  --port DEV          serial device (required)\n"
    "  --baud N            line rate [bit/s] (default 115200)\n"
    "  --seconds S         how long to listen after the handshake [s] (default 2, 0.5..600)\n"
    "  --json              one JSON object: healthy, problems, protocol_version,\n"
    "                      firmware_version, boot_id, telemetry_hz, heartbeat_rtt_ms_p50,\n"
    "                      heartbeat_rtt_ms_p99, watchdog_ms, frames_ok, crc_errors,\n"
    "                      frames_lost, samples_received, samples_lost, telemetry_loss\n"
    "                      (fraction), flags (names), faults (names; null if the firmware\n"
    "                      does not report them), fault_word, tick_overruns, mcu_counters\n"
    "                      (the MCU's STATUS: rx_frames_ok, rx_crc_errors,\n"
    "                      rx_framing_errors, watchdog_trips, tx_overflows); also on a\n"
    "                      failure (with error and exit_code)\n"
    "  --hello-version N   offer protocol version N in HELLO (default 1; for testing\n"
    "                      that an MCU refuses a version it does not speak)\n";

using config::kExitNoAnswer;
using config::kExitNoDevice;
using config::kExitUnhealthy;
using config::kExitWrongVersion;
constexpr double kConnectTimeoutS = 3.0;
constexpr double kHeartbeatPeriodS = 0.1;

class ProbeFailure : public std::runtime_error {
 public:
  ProbeFailure(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

double nowS() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

/// The session on the port: heartbeats every 0.1 s, HELLO retried with
/// back-off 0.1 s .. 1 s, and never a set point.
serial::LinkSessionOptions probeSessionOptions(std::uint8_t hello_version) {
  serial::LinkSessionOptions o;
  o.heartbeat_period_s = kHeartbeatPeriodS;
  o.hello_retry_s = 0.1;
  o.hello_retry_max_s = 1.0;
  o.hello_version = hello_version;
  o.send_setpoints = false;
  return o;
}

/// The port and the session on it, pumped by the probe's loops.
class ProbeLink {
 public:
  ProbeLink(const std::string& path, int baud, std::uint8_t hello_version)
      : session_(probeSessionOptions(hello_version)) {
    try {
      port_.open(path, baud);
    } catch (const SerialPortError& e) {
      throw ProbeFailure(kExitNoDevice, std::string("no device: ") + e.what());
    }
    session_.onConnected(nowS());
  }

  /// Session timers, the bytes it queued out, then up to `wait_s` for bytes in.
  void pump(double wait_s) {
    try {
      session_.poll(nowS());
      const std::vector<std::uint8_t>& tx = session_.txPending();
      if (!tx.empty()) session_.txConsumed(port_.write(tx.data(), tx.size(), 0.0));
      std::uint8_t buf[512];
      const std::size_t n = port_.read(buf, sizeof buf, wait_s);
      if (n > 0) session_.onBytes(buf, n, nowS());
    } catch (const SerialPortError& e) {
      throw ProbeFailure(kExitNoDevice, std::string("device hung up: ") + e.what());
    }
  }

  LinkSession& session() { return session_; }

 private:
  SerialPort port_;
  LinkSession session_;
};

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct ProbeResult {
  ps::InfoMsg info{};
  double telemetry_hz = 0.0;
  std::uint64_t telemetry_samples = 0;
  double telemetry_span_s = 0.0;
  double rtt_p50_ms = std::nan(""), rtt_p99_ms = std::nan("");
  std::uint64_t echoes = 0;  ///< heartbeat echoes while listening
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t frames_lost = 0;
  ps::ParserCounters parser{};
  bool have_status = false;
  ps::StatusMsg status{};
  std::uint16_t last_flags = 0;
  std::uint64_t samples_lost = 0;  ///< telemetry periods missing on the MCU clock while listening
  bool have_faults = false;        ///< a FAULTS arrived (a firmware that predates it sends none)
  ps::FaultsMsg faults{};
};

/// Above this fraction of the expected telemetry lost the link is unhealthy.
constexpr double kMaxTelemetryLoss = 0.05;

double telemetryLoss(const ProbeResult& r) {
  const double expected = static_cast<double>(r.telemetry_samples + r.samples_lost);
  return expected > 0 ? static_cast<double>(r.samples_lost) / expected : 0.0;
}

/// STATUS and telemetry flags together (IMU_NEW is not a state).
std::uint16_t probeFlags(const ProbeResult& r) {
  return static_cast<std::uint16_t>(((r.have_status ? r.status.flags : 0u) | r.last_flags) &
                                    ~ps::kFlagImuNew);
}

std::vector<std::string> flagNames(std::uint16_t flags) {
  std::vector<std::string> out;
  if (flags & ps::kFlagWatchdogStop) out.emplace_back("WATCHDOG_STOP");
  if (flags & ps::kFlagSetpointClamped) out.emplace_back("SETPOINT_CLAMPED");
  if (flags & ps::kFlagPlantFault) out.emplace_back("PLANT_FAULT");
  if (flags & ps::kFlagNoSession) out.emplace_back("NO_SESSION");
  return out;
}

/// Why the link is unhealthy (empty: healthy).
std::vector<std::string> problems(const ProbeResult& r, double seconds) {
  std::vector<std::string> out;
  if (r.telemetry_samples < 2 || r.echoes == 0) {
    std::ostringstream os;
    os << r.telemetry_samples << " telemetry samples and " << r.echoes << " heartbeat echoes in "
       << seconds << " s after the handshake";
    out.push_back(os.str());
  }
  const double loss = telemetryLoss(r);
  if (loss > kMaxTelemetryLoss) {
    const std::uint64_t expected = r.telemetry_samples + r.samples_lost;
    char b[160];
    std::snprintf(b, sizeof b,
                  "%.1f %% of the telemetry lost (%llu of %llu samples; at most %.0f %%)",
                  loss * 100.0, static_cast<unsigned long long>(r.samples_lost),
                  static_cast<unsigned long long>(expected), kMaxTelemetryLoss * 100.0);
    out.emplace_back(b);
  }
  if (r.have_faults && r.faults.faults != 0)
    out.push_back(host::mcuFaultSentences(r.faults.faults));
  else if (probeFlags(r) & ps::kFlagPlantFault)
    out.emplace_back("the microcontroller reports PLANT_FAULT (its firmware names no fault)");
  return out;
}

/// HELLO with back-off until INFO (same nonce) or a refusal; throws the
/// probe's failure for no answer (5) or a version mismatch (6).
void handshake(ProbeLink& link, const std::string& port, int baud, std::uint8_t hello_version) {
  const LinkSession& s = link.session();
  const auto t0 = Clock::now();
  while (!s.sessionUp() && !s.refusal().refused && since(t0) < kConnectTimeoutS) link.pump(0.02);
  const serial::HandshakeRefusal& r = s.refusal();
  const std::string host = std::to_string(ps::kProtocolVersion);
  if (r.hello_refused)
    throw ProbeFailure(kExitWrongVersion, port + ": the MCU refused protocol version " +
                                              std::to_string(hello_version) +
                                              " (ACK bad version); this host speaks " + host);
  if (r.refused)
    throw ProbeFailure(kExitWrongVersion, port + ": the MCU speaks protocol version " +
                                              std::to_string(r.mcu_version) +
                                              ", this host speaks " + host);
  if (!s.sessionUp()) {
    std::ostringstream os;
    os << "no answer: no INFO from " << port << " within " << kConnectTimeoutS << " s of HELLO ("
       << s.stats().parser.bytes << " bytes and " << s.stats().parser.frames_ok
       << " valid frames received; check the baud rate (" << baud << ") and the wiring)";
    throw ProbeFailure(kExitNoAnswer, os.str());
  }
}

/// Telemetry on the MCU clock, heartbeat round trips and STATUS for `seconds`.
ProbeResult listen(ProbeLink& link, double seconds) {
  LinkSession& s = link.session();
  SensorSample sample;
  // The samples of the handshake are not the listening's.
  while (s.popSample(sample)) {
  }
  const serial::SerialStats before = s.stats();
  ProbeResult res;
  double first_s = 0.0, last_s = 0.0;
  const auto t0 = Clock::now();
  while (since(t0) < seconds) {
    link.pump(0.01);
    while (s.popSample(sample)) {
      if (res.telemetry_samples++ == 0) first_s = sample.stamp_s;
      last_s = sample.stamp_s;
    }
  }
  const serial::SerialStats& st = s.stats();
  const serial::LinkProbe p = s.probe();
  res.info = s.mcuInfo();
  res.echoes = st.rtt_count - before.rtt_count;
  res.heartbeats_sent = st.heartbeats_sent - before.heartbeats_sent;
  if (p.rtt_window > 0) {
    res.rtt_p50_ms = p.rtt_p50_s * 1e3;
    res.rtt_p99_ms = p.rtt_p99_s * 1e3;
  }
  res.frames_lost = st.frames_lost - before.frames_lost;
  res.parser = st.parser;
  res.have_status = st.have_mcu_status;
  res.status = st.mcu_status;
  res.last_flags = st.mcu_flags;
  res.samples_lost = st.samples_lost - before.samples_lost;
  res.have_faults = st.have_mcu_faults;
  res.faults = st.mcu_faults;
  res.telemetry_span_s = last_s - first_s;
  if (res.telemetry_samples >= 2 && res.telemetry_span_s > 0)
    res.telemetry_hz = static_cast<double>(res.telemetry_samples - 1) / res.telemetry_span_s;
  return res;
}

ProbeResult runProbe(const std::string& port, int baud, double seconds,
                     std::uint8_t hello_version) {
  ProbeLink link(port, baud, hello_version);
  handshake(link, port, baud, hello_version);
  return listen(link, seconds);
}

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

void printText(std::ostream& os, const std::string& port, int baud, const ProbeResult& r,
               bool healthy) {
  char line[256];
  os << "omni probe " << config::escapeForTerminal(port) << " at " << baud
     << " baud: " << (healthy ? "healthy" : "UNHEALTHY") << "\n";
  os << "  omni version       " << config::versionString() << "\n";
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
                "  heartbeat RTT      p50 %.3f ms, p99 %.3f ms (%llu echoes of %llu heartbeats)\n",
                r.rtt_p50_ms, r.rtt_p99_ms, static_cast<unsigned long long>(r.echoes),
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
  if (!r.have_faults) {
    os << "  faults             not reported (the firmware predates the FAULTS message)\n";
  } else if (r.faults.faults == 0) {
    os << "  faults             none (tick overruns " << r.faults.tick_overruns << ")\n";
  } else {
    os << "  faults             " << hex32(r.faults.faults) << " (tick overruns "
       << r.faults.tick_overruns << ")\n";
    for (int b = 0; b < 32; ++b) {
      const std::uint32_t bit = 1u << b;
      if (r.faults.faults & bit) os << "    " << host::mcuFaultSentences(bit) << "\n";
    }
  }
  char loss[96];
  std::snprintf(loss, sizeof loss, "  telemetry lost     %.2f %% (%llu samples on the MCU clock)\n",
                telemetryLoss(r) * 100.0, static_cast<unsigned long long>(r.samples_lost));
  os << loss;
}

std::string jsonNames(const std::vector<std::string>& names) {
  std::string s = "[";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + jsonString(names[i]);
  return s + "]";
}

/// The fault word's names (omni_protocol/faults.hpp), or null when unknown.
std::string jsonFaults(const ProbeResult& r) {
  if (!r.have_faults) return "null";
  std::vector<std::string> names;
  const std::string joined = host::mcuFaultNames(r.faults.faults);
  std::size_t at = 0;
  while (at < joined.size()) {
    const std::size_t comma = joined.find(", ", at);
    names.push_back(joined.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    at = comma == std::string::npos ? joined.size() : comma + 2;
  }
  return jsonNames(names);
}

std::string jsonMcuCounters(const ProbeResult& r) {
  if (!r.have_status) return "null";
  const ps::StatusMsg& s = r.status;
  std::ostringstream os;
  os << "{\"rx_frames_ok\": " << s.rx_frames_ok << ", \"rx_crc_errors\": " << s.rx_crc_errors
     << ", \"rx_framing_errors\": " << s.rx_framing_errors
     << ", \"watchdog_trips\": " << s.watchdog_trips << ", \"tx_overflows\": " << s.tx_overflows
     << "}";
  return os.str();
}

/// The JSON of a probe that could not run to the end (no device, no answer,
/// wrong version, hang-up): the same object's error fields.
void printJsonFailure(std::ostream& os, int code, const std::string& what) {
  os << "{\"version\": " << jsonString(config::versionString())
     << ", \"healthy\": false, \"exit_code\": " << code << ", \"error\": " << jsonString(what)
     << ", \"problems\": " << jsonNames({what}) << "}\n";
}

void printJson(std::ostream& os, const ProbeResult& r, const std::vector<std::string>& problems) {
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", v);
    return std::string(b);
  };
  os << "{\"version\": " << jsonString(config::versionString())
     << ", \"healthy\": " << (problems.empty() ? "true" : "false")
     << ", \"problems\": " << jsonNames(problems)
     << ", \"protocol_version\": " << int(r.info.version) << ", \"firmware_version\": \""
     << int(r.info.firmware_major) << "." << int(r.info.firmware_minor)
     << "\", \"boot_id\": " << r.info.boot_id << ", \"telemetry_hz\": " << num(r.telemetry_hz)
     << ", \"heartbeat_rtt_ms_p50\": " << num(r.rtt_p50_ms)
     << ", \"heartbeat_rtt_ms_p99\": " << num(r.rtt_p99_ms)
     << ", \"watchdog_ms\": " << r.info.watchdog_ms << ", \"frames_ok\": " << r.parser.frames_ok
     << ", \"crc_errors\": " << r.parser.crc_errors << ", \"frames_lost\": " << r.frames_lost
     << ", \"samples_received\": " << r.telemetry_samples
     << ", \"samples_lost\": " << r.samples_lost
     << ", \"telemetry_loss\": " << num(telemetryLoss(r))
     << ", \"flags\": " << jsonNames(flagNames(probeFlags(r))) << ", \"faults\": " << jsonFaults(r)
     << ", \"fault_word\": "
     << (r.have_faults ? std::to_string(r.faults.faults) : std::string("null"))
     << ", \"tick_overruns\": "
     << (r.have_faults ? std::to_string(r.faults.tick_overruns) : std::string("null"))
     << ", \"mcu_counters\": " << jsonMcuCounters(r) << "}\n";
}

}  // namespace

int cmdProbe(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"port", "baud", "seconds", "hello-version"});
  if (printedHelp(a, kProbeUsage,
                  {config::kExitOk, config::kExitUsage, config::kExitNoDevice,
                   config::kExitNoAnswer, config::kExitWrongVersion, config::kExitUnhealthy}))
    return 0;
  if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional()[0] + "'");
  const std::string port = a.value("port", "");
  if (port.empty()) throw UsageError("--port DEV is required (see omni probe --help)");
  const int baud =
      static_cast<int>(Args::count("--baud", a.value("baud", "115200"), 1200, 4000000));
  if (serial::baudConstant(baud) == 0)
    throw UsageError("--baud: " + std::to_string(baud) + " is not a standard termios rate");
  const double seconds = Args::number("--seconds", a.value("seconds", "2"));
  if (seconds < 0.5 || seconds > 600)
    throw UsageError("--seconds: expected 0.5..600, got " + a.value("seconds", ""));
  const auto hello_version = static_cast<std::uint8_t>(Args::count(
      "--hello-version", a.value("hello-version", std::to_string(ps::kProtocolVersion)), 0, 255));
  try {
    const ProbeResult r = runProbe(port, baud, seconds, hello_version);
    const std::vector<std::string> why = problems(r, seconds);
    if (a.flag("json")) {
      printJson(std::cout, r, why);
    } else {
      printText(std::cout, port, baud, r, why.empty());
    }
    if (!why.empty()) {
      for (const std::string& w : why)
        std::cerr << "omni probe: unhealthy: " << config::escapeForTerminal(w) << "\n";
      return kExitUnhealthy;
    }
    return 0;
  } catch (const ProbeFailure& e) {
    if (a.flag("json")) printJsonFailure(std::cout, e.code(), e.what());
    std::cerr << "omni probe: " << config::escapeForTerminal(e.what()) << "\n";
    return e.code();
  }
}

}  // namespace cli
}  // namespace omni
