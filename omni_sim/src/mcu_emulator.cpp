#include "omni_sim/mcu_emulator.hpp"
#include "omni_core/angles.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>

#include "omni_fw/firmware.hpp"
#include "omni_sim/sim_config.hpp"
#include "omni_sim/sitl.hpp"

namespace omni {
namespace sim {

using Clock = std::chrono::steady_clock;
using omni_fw::Firmware;

namespace {

constexpr const char* kUsage =
    "usage: omni mcu-emulator [flags]\n"
    "Emulates the robot's master microcontroller on a pseudo-terminal (path printed\n"
    "on the first stdout line), with the Bullet simulator as its plant.\n"
    "  --robot FILE        robot.yaml (default: the package's config/robot.yaml)\n"
    "  --plant FILE        robot.yaml of the robot simulated (plant and board) when it differs\n"
    "                      from --robot's, which the host believes (default: --robot's file)\n"
    "  --calibration FILE  (omni mcu-emulator only) check an `omni calibrate` file against\n"
    "                      --robot and print its values on stderr at start\n"
    "  --noise NAME|FILE   noise profile (default realistic)\n"
    "  --seed N            seed of every random source (default 1)\n"
    "  --start X,Y,YAW     world start pose [m, m, deg] (default 0,0,0)\n"
    "  --baud N            emulated UART rate, limits telemetry bytes/s; 0 = unlimited (default "
    "115200)\n"
    "  --speed X           time scale, plant seconds per wall second (default 1)\n"
    "  --period-ms N       telemetry period (default robot.yaml sample_period_s)\n"
    "  --watchdog-ms N     stop the motors after N ms without a set point (default 500)\n"
    "  --drop F            drop a fraction F of bytes (0..1)\n"
    "  --corrupt F         flip one bit in a fraction F of bytes (0..1)\n"
    "  --fault-dir D       drop/corrupt direction: tx (MCU->host), rx, both (default both)\n"
    "  --silence-at S      stop transmitting at plant time S [s] ...\n"
    "  --silence-ms N      ... for N ms\n"
    "  --silence-rx        also ignore received bytes while silent\n"
    "  --reset-at S        emulate a microcontroller reset at plant time S [s]\n"
    "  --unplug-at S       close the pty at plant time S [s] (the device disappears) ...\n"
    "  --unplug-ms N       ... and create a new one after N ms\n"
    "  --link PATH         keep a symlink PATH pointing at the current pty\n"
    "  --truth-out FILE    ground-truth trace (evaluation only): 10 Hz 'T' lines, final 'F' line\n"
    "  --duration S        exit after S plant seconds (default: until SIGINT/SIGTERM)\n"
    "  --verbose           events on stderr\n"
    "  --help              this text\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parseNumber(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end == nullptr || *end != '\0' || errno != 0 || !std::isfinite(d))
    throw UsageError(flag + ": expected a number, got '" + v + "'");
  return d;
}

long parseInt(const std::string& flag, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0)
    throw UsageError(flag + ": expected an integer, got '" + v + "'");
  if (n < lo || n > hi)
    throw UsageError(flag + ": " + v + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return n;
}

double parseFraction(const std::string& flag, const std::string& v) {
  const double d = parseNumber(flag, v);
  if (d < 0.0 || d > 1.0) throw UsageError(flag + ": " + v + " is not a fraction in [0, 1]");
  return d;
}

std::string defaultRobotYaml() {
  if (const char* dir = std::getenv("OMNI_ROBOT_CONFIG_DIR"))
    return std::string(dir) + "/robot.yaml";
  return std::string(OMNI_SIM_DEFAULT_CONFIG_DIR) + "/robot.yaml";
}

/// --start must put the whole robot inside the arena (its footprint radius
/// from the walls), else the plant would start inside a wall.
void checkStart(const EmulatorOptions& o, const sim::ArenaBounds& arena, double footprint_m) {
  const double room_x = arena.half_x_m - footprint_m, room_y = arena.half_y_m - footprint_m;
  if (!(std::abs(o.start_x_m) <= room_x) || !(std::abs(o.start_y_m) <= room_y) ||
      !std::isfinite(o.start_yaw_rad)) {
    char msg[320];
    std::snprintf(
        msg, sizeof msg,
        "--start %g,%g: the robot (footprint radius %.3f m) does not fit the arena there; "
        "allowed x in [%.3f, %.3f] m, y in [%.3f, %.3f] m",
        o.start_x_m, o.start_y_m, footprint_m, -room_x, room_x, -room_y, room_y);
    throw std::runtime_error(msg);
  }
}

std::uint32_t mix32(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  const auto v = static_cast<std::uint32_t>(x ^ (x >> 32));
  return v == 0 ? 1u : v;
}

/// The emulated UART transmitter: takes a byte when the line is free (a
/// one-byte data register), shifts it out at the baud rate, and writes it to
/// the pty with the fault injection applied. While the MCU is silent or the
/// pty is unplugged, bytes go into the void.
class EmulatedLine : public omni_fw::UartSink {
 public:
  EmulatedLine(double byte_time_s, const std::function<bool(std::uint8_t&)>& injure)
      : byte_time_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(byte_time_s))),
        injure_(injure) {}

  void connect(int fd) { fd_ = fd; }
  void setMuted(bool muted) { muted_ = muted; }
  /// When the line is free again (for the caller's wake-up schedule).
  Clock::time_point freeAt() const { return free_at_; }

  std::size_t write(const std::uint8_t* data, std::size_t size) override {
    if (muted_ || fd_ < 0) return size;
    const Clock::time_point now = Clock::now();
    std::size_t n = size;
    if (byte_time_.count() > 0) {
      // Bytes whose start bit is due by now. An idle line (everything offered
      // before was taken) starts at once; a busy one goes on from where the
      // last byte ended.
      if (!backlog_ && free_at_ < now) free_at_ = now;
      n = 0;
      while (n < size && free_at_ <= now) {
        free_at_ += byte_time_;
        ++n;
      }
      backlog_ = n < size;
    }
    std::uint8_t out[Firmware::kTxBufferBytes];
    std::size_t m = 0;
    for (std::size_t i = 0; i < n && m < sizeof out; ++i) {
      std::uint8_t b = data[i];
      if (injure_(b)) out[m++] = b;
    }
    // A UART shifts bytes out whether or not anyone listens: a full pty buffer loses them.
    if (m > 0) [[maybe_unused]]
      ssize_t r = ::write(fd_, out, m);
    return n;
  }

 private:
  Clock::duration byte_time_;
  std::function<bool(std::uint8_t&)> injure_;
  Clock::time_point free_at_{};
  bool backlog_ = false;  // the last write left bytes behind: the line is busy
  int fd_ = -1;
  bool muted_ = false;
};

class Emulator {
 public:
  explicit Emulator(const EmulatorOptions& o)
      : o_(o),
        rng_(o.seed ^ 0xFA17ull),
        cfg_(loadConfig(o)),
        sitl_(cfg_, o.seed,
              firmwareConfig(cfg_, static_cast<std::uint16_t>(o.watchdog_ms), bootId(1))),
        line_(o.baud > 0 ? 10.0 / (o.baud * o.speed) : 0.0,
              [this](std::uint8_t& b) { return injure(b, true); }) {
    checkStart(o, sitl_.plant().arena(), footprintRadiusM(cfg_));
    sitl_.resetPose(Pose2{o.start_x_m, o.start_y_m, o.start_yaw_rad});
    sitl_.board().setUartSink(&line_);
    period_s_ = sitl_.ticksPerSample() * sitl_.tickS();
    if (!o.truth_out.empty()) {
      truth_ = std::fopen(o.truth_out.c_str(), "w");
      if (!truth_)
        throw std::runtime_error("mcu-emulator: cannot write --truth-out " + o.truth_out + ": " +
                                 std::strerror(errno));
      std::fprintf(truth_,
                   "# kind plant_time_s x_m y_m yaw_rad vx_m_s vy_m_s wz_rad_s watchdog_trips "
                   "setpoints_rx resets\n");
    }
  }

  ~Emulator() {
    if (truth_) {
      writeTruth('F');
      std::fclose(truth_);
    }
    closePty();
  }

  const std::string& ptyPath() const { return pty_path_; }

  void openPty() {
    char name[128] = {0};
    if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0)
      throw std::runtime_error(std::string("mcu-emulator: openpty: ") + std::strerror(errno));
    termios t{};
    tcgetattr(slave_, &t);
    cfmakeraw(&t);  // no echo, no line discipline, before any host opens it
    tcsetattr(slave_, TCSANOW, &t);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    fcntl(master_, F_SETFD, FD_CLOEXEC);
    fcntl(slave_, F_SETFD, FD_CLOEXEC);
    pty_path_ = name;
    if (!o_.link.empty()) {
      const std::string tmp = o_.link + ".tmp";
      ::unlink(tmp.c_str());
      if (::symlink(name, tmp.c_str()) != 0 || ::rename(tmp.c_str(), o_.link.c_str()) != 0)
        throw std::runtime_error("mcu-emulator: cannot create --link " + o_.link + ": " +
                                 std::strerror(errno));
    }
    line_.connect(master_);
    log("pty %s%s%s", name, o_.link.empty() ? "" : " <- ", o_.link.c_str());
  }

  void closePty() {
    if (!o_.link.empty()) ::unlink(o_.link.c_str());
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    master_ = slave_ = -1;
    line_.connect(-1);
  }

  int run(const std::atomic<bool>& stop) {
    const Clock::duration tick_wall = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(period_s_ / o_.speed));
    Clock::time_point next_tick = Clock::now();
    std::uint8_t buf[512];
    while (!stop.load()) {
      Clock::time_point now = Clock::now();
      if (unplugged_ && now >= replug_at_) {
        openPty();
        unplugged_ = false;
        line_.setMuted(silent_);
      }
      if (now >= next_tick) {
        samplePeriod();
        next_tick += tick_wall;
        // Descheduled (a loaded machine): slip the schedule instead of catching
        // up in a burst the emulated UART could not carry. MCU time is
        // tick-based, so the host sees a late sample, not a gap.
        if (now - next_tick > 2 * tick_wall) next_tick = now;
        if (o_.duration_s > 0.0 && plant_t_ >= o_.duration_s - 1e-9) break;
        continue;
      }
      sitl_.firmware().poll();  // drains the TX buffer at the line rate
      Clock::time_point deadline = next_tick;
      if (sitl_.firmware().txQueued() > 0 && o_.baud > 0)
        deadline = std::min(deadline, line_.freeAt() + std::chrono::microseconds(250));
      auto wait = std::max<Clock::duration>(deadline - now, std::chrono::microseconds(50));
      wait = std::min<Clock::duration>(wait, std::chrono::milliseconds(20));
      timespec ts{};
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count();
      ts.tv_sec = ns / 1000000000;
      ts.tv_nsec = ns % 1000000000;
      if (master_ < 0) {
        nanosleep(&ts, nullptr);
        continue;
      }
      pollfd p{master_, POLLIN, 0};
      if (ppoll(&p, 1, &ts, nullptr) > 0 && (p.revents & POLLIN)) {
        for (;;) {
          const ssize_t n = ::read(master_, buf, sizeof buf);
          if (n <= 0) break;
          receive(buf, static_cast<std::size_t>(n));
        }
        sitl_.firmware().poll();
      }
    }
    return 0;
  }

  /// Stops the wheels (set points 0, as the watchdog would, without waiting
  /// for it) and lets the plant come to rest (wheels below 0.01 rad/s, chassis
  /// below 1 mm/s and 1 mrad/s; at most 2 s of plant time), so that the final
  /// truth line is a robot standing still.
  void stopWheels() {
    sitl_.firmware().stopAndResetLoops();
    const int max_ticks = static_cast<int>(std::lround(2.0 / sitl_.tickS()));
    for (int k = 0; k < max_ticks; ++k) {
      sitl_.tick();
      const sim::GroundTruth g = sitl_.plant().truth();
      bool still = std::abs(g.twist_world.wz_rad_s) < 1e-3 &&
                   std::hypot(g.twist_world.vx_m_s, g.twist_world.vy_m_s) < 1e-3;
      for (double w : g.wheel_speed_rad_s) still = still && std::abs(w) < 0.01;
      if (still) break;
    }
    plant_t_ = static_cast<double>(sitl_.plant().steps()) * sitl_.plant().stepS();
    log("stopped: wheels at rest");
  }

 private:
  static sim::SimConfig loadConfig(const EmulatorOptions& o) {
    const std::string robot = o.robot_yaml.empty() ? defaultRobotYaml() : o.robot_yaml;
    sim::SimConfig c =
        sim::loadPlantConfig(o.plant_yaml.empty() ? robot : o.plant_yaml, robot, o.noise);
    if (o.period_ms > 0) c.simulation.sample_period_s = o.period_ms * 1e-3;
    return c;
  }

  std::uint32_t bootId(std::uint64_t boot) const { return mix32(o_.seed * 1000003ull + boot); }

  /// One telemetry period of the MCU: fault schedule, then the firmware's
  /// ticks on the plant (received frames are handled between periods, as
  /// they arrive, by poll()).
  void samplePeriod() {
    ++plant_tick_;
    plant_t_ = static_cast<double>(plant_tick_) * period_s_;
    schedule();
    const Firmware& fw = sitl_.firmware();
    const std::uint32_t before = fw.telemetryCount();
    while (fw.telemetryCount() == before) sitl_.tick();
    if (fw.counters().watchdog_trips != last_trips_) {
      last_trips_ = fw.counters().watchdog_trips;
      log("watchdog: no set point for %d ms, motors stopped", o_.watchdog_ms);
    }
    if (truth_ && plant_t_ - last_truth_t_ >= 0.1 - 1e-9) {
      writeTruth('T');
      last_truth_t_ = plant_t_;
    }
  }

  void schedule() {
    auto crossed = [&](double at) {
      return at >= 0.0 && plant_tick_ == static_cast<std::uint64_t>(
                                             std::max<long long>(1, std::llround(at / period_s_)));
    };
    if (crossed(o_.silence_at_s) && o_.silence_ms > 0) {
      silent_until_ = plant_t_ + o_.silence_ms * 1e-3;
      log("fault: silent for %d ms", o_.silence_ms);
    }
    if (silent_ && plant_t_ >= silent_until_) log("fault: silence over");
    silent_ = plant_t_ < silent_until_;
    line_.setMuted(silent_ || unplugged_);
    if (crossed(o_.reset_at_s)) {
      log("fault: microcontroller reset");
      ++resets_;
      total_watchdog_trips_ += sitl_.firmware().counters().watchdog_trips;
      last_trips_ = 0;
      setpoints_before_reset_ += sitl_.firmware().counters().setpoints_applied;
      sitl_.rebootMcu(bootId(1 + resets_));
    }
    if (crossed(o_.unplug_at_s) && !unplugged_) {
      log("fault: device unplugged for %d ms", o_.unplug_ms);
      closePty();
      unplugged_ = true;
      line_.setMuted(true);
      replug_at_ =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(o_.unplug_ms * 1e-3 / o_.speed));
    }
  }

  void writeTruth(char kind) {
    const sim::GroundTruth g = sitl_.plant().truth();
    const auto& c = sitl_.firmware().counters();
    std::fprintf(
        truth_, "%c %.4f %.6f %.6f %.6f %.5f %.5f %.5f %u %" PRIu64 " %u\n", kind, plant_t_,
        g.pose.x_m, g.pose.y_m, g.pose.yaw_rad, g.twist_world.vx_m_s, g.twist_world.vy_m_s,
        g.twist_world.wz_rad_s, total_watchdog_trips_ + c.watchdog_trips,
        static_cast<std::uint64_t>(setpoints_before_reset_ + c.setpoints_applied), resets_);
    std::fflush(truth_);
  }

  // --- receive -----------------------------------------------------------------
  bool faultsOn(bool tx) const {
    return o_.fault_dir == "both" || (tx ? o_.fault_dir == "tx" : o_.fault_dir == "rx");
  }

  bool injure(std::uint8_t& b, bool tx) {
    if (!faultsOn(tx)) return true;
    if (o_.drop_rate > 0.0 && uni_(rng_) < o_.drop_rate) return false;
    if (o_.corrupt_rate > 0.0 && uni_(rng_) < o_.corrupt_rate)
      b ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
    return true;
  }

  /// Bytes from the host reach the MCU's RX pin (host->MCU bytes are not
  /// paced: the pty delivers them at once).
  void receive(const std::uint8_t* data, std::size_t n) {
    if (silent_ && o_.silence_rx) return;
    std::uint8_t kept[512];
    std::size_t m = 0;
    for (std::size_t i = 0; i < n && m < sizeof kept; ++i) {
      std::uint8_t b = data[i];
      if (injure(b, false)) kept[m++] = b;
    }
    sitl_.board().receive(kept, m);
  }

  template <class... A>
  void log(const char* fmt, A... a) {
    if (!o_.verbose) return;
    std::fprintf(stderr, "[mcu %8.3f] ", plant_t_);
    std::fprintf(stderr, fmt, a...);
    std::fputc('\n', stderr);
  }

  EmulatorOptions o_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
  sim::SimConfig cfg_;
  Sitl sitl_;
  EmulatedLine line_;
  double period_s_ = 0.01;

  int master_ = -1, slave_ = -1;
  std::string pty_path_;

  // Emulator-wide (survive MCU resets)
  std::uint64_t plant_tick_ = 0;
  double plant_t_ = 0.0, last_truth_t_ = -1.0;
  double silent_until_ = -1.0;
  bool silent_ = false, unplugged_ = false;
  Clock::time_point replug_at_{};
  std::uint64_t setpoints_before_reset_ = 0;
  unsigned total_watchdog_trips_ = 0, resets_ = 0;
  std::uint16_t last_trips_ = 0;
  std::FILE* truth_ = nullptr;
};

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
void onSignal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

}  // namespace

int parseEmulatorArgs(int argc, char** argv, EmulatorOptions& o) {
  try {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      std::string v;
      const auto eq = a.find('=');
      bool has_inline = false;
      if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
        v = a.substr(eq + 1);
        a = a.substr(0, eq);
        has_inline = true;
      }
      auto value = [&]() -> std::string {
        if (has_inline) return v;
        if (i + 1 >= argc) throw UsageError(a + ": missing value");
        return argv[++i];
      };
      if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 1;
      } else if (a == "--robot") {
        o.robot_yaml = value();
      } else if (a == "--plant") {
        o.plant_yaml = value();
      } else if (a == "--noise") {
        o.noise = value();
      } else if (a == "--seed") {
        o.seed = static_cast<std::uint64_t>(parseInt(a, value(), 0, 0x7FFFFFFFFFFFFFFFL));
      } else if (a == "--start") {
        const std::string s = value();
        double x = 0, y = 0, yaw = 0;
        char extra = 0;
        // n counts the fields read; an overflowing value reads as inf, refused below.
        // NOLINTNEXTLINE(cert-err34-c)
        const int n = std::sscanf(s.c_str(), "%lf,%lf,%lf%c", &x, &y, &yaw, &extra);
        if (n < 2 || n > 3 || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw))
          throw UsageError("--start: expected X,Y[,YAW_DEG], got '" + s + "'");
        o.start_x_m = x;
        o.start_y_m = y;
        o.start_yaw_rad = degToRad(yaw);
      } else if (a == "--baud") {
        o.baud = static_cast<int>(parseInt(a, value(), 0, 20000000));
      } else if (a == "--speed") {
        o.speed = parseNumber(a, value());
        if (!(o.speed >= 0.01 && o.speed <= 100.0))
          throw UsageError("--speed: must be in [0.01, 100]");
      } else if (a == "--period-ms") {
        o.period_ms = static_cast<int>(parseInt(a, value(), 1, 1000));
      } else if (a == "--watchdog-ms") {
        o.watchdog_ms = static_cast<int>(parseInt(a, value(), 1, 60000));
      } else if (a == "--drop") {
        o.drop_rate = parseFraction(a, value());
      } else if (a == "--corrupt") {
        o.corrupt_rate = parseFraction(a, value());
      } else if (a == "--fault-dir") {
        o.fault_dir = value();
        if (o.fault_dir != "tx" && o.fault_dir != "rx" && o.fault_dir != "both")
          throw UsageError("--fault-dir: expected tx, rx or both, got '" + o.fault_dir + "'");
      } else if (a == "--silence-at") {
        o.silence_at_s = parseNumber(a, value());
      } else if (a == "--silence-ms") {
        o.silence_ms = static_cast<int>(parseInt(a, value(), 0, 3600000));
      } else if (a == "--silence-rx") {
        o.silence_rx = true;
      } else if (a == "--reset-at") {
        o.reset_at_s = parseNumber(a, value());
      } else if (a == "--unplug-at") {
        o.unplug_at_s = parseNumber(a, value());
      } else if (a == "--unplug-ms") {
        o.unplug_ms = static_cast<int>(parseInt(a, value(), 0, 3600000));
      } else if (a == "--link") {
        o.link = value();
      } else if (a == "--truth-out") {
        o.truth_out = value();
      } else if (a == "--duration") {
        o.duration_s = parseNumber(a, value());
        if (o.duration_s < 0) throw UsageError("--duration: must be >= 0");
      } else if (a == "--verbose" || a == "-v") {
        o.verbose = true;
      } else {
        throw UsageError("unknown argument '" + std::string(argv[i]) + "'");
      }
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "omni mcu-emulator: %s\n(try --help)\n", e.what());
    return 2;
  }
  return 0;
}

int runMcuEmulator(const EmulatorOptions& options, const std::atomic<bool>& stop,
                   const std::function<void(const std::string&)>& on_ready) {
  Emulator emu(options);
  emu.openPty();
  if (on_ready) on_ready(emu.ptyPath());
  const int code = emu.run(stop);
  // Whatever ended the run, the robot is left standing still; the pty, the
  // --link symlink and the truth file are closed by ~Emulator.
  emu.stopWheels();
  return code;
}

int runMcuEmulatorCli(int argc, char** argv) {
  EmulatorOptions o;
  const int r = parseEmulatorArgs(argc, argv, o);
  if (r == 1) return 0;
  if (r != 0) return r;
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    const int code = runMcuEmulator(o, g_stop, [](const std::string& path) {
      std::printf("%s\n", path.c_str());
      std::fflush(stdout);
    });
    // Stopped by a signal: the shell's convention, 128 + signal number
    // (130 SIGINT, 143 SIGTERM).
    if (g_signal != 0) return 128 + static_cast<int>(g_signal);
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omni mcu-emulator: %s\n", e.what());
    return 2;
  }
}

}  // namespace sim
}  // namespace omni
