#include "omni_serial/mcu_emulator.hpp"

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
#include <deque>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "omni_serial/parser.hpp"
#include "omni_serial/protocol.hpp"
#include "omni_sim/sim_config.hpp"
#include "omni_sim/sim_robot.hpp"

namespace omni {
namespace serial {

using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kUsage =
    "usage: omni mcu-emulator [flags]\n"
    "Emulates the robot's master microcontroller on a pseudo-terminal (path printed\n"
    "on the first stdout line), with the Bullet simulator as its plant.\n"
    "  --robot FILE        robot.yaml (default: the package's config/robot.yaml)\n"
    "  --noise NAME|FILE   noise profile (default realistic)\n"
    "  --seed N            seed of every random source (default 1)\n"
    "  --start X,Y,YAW     world start pose [m, m, deg] (default 0,0,0)\n"
    "  --baud N            emulated UART rate, limits telemetry bytes/s; 0 = unlimited (default 115200)\n"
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
  if (v.empty() || *end != '\0' || errno != 0) throw UsageError(flag + ": expected an integer, got '" + v + "'");
  if (n < lo || n > hi)
    throw UsageError(flag + ": " + v + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return n;
}

double parseFraction(const std::string& flag, const std::string& v) {
  const double d = parseNumber(flag, v);
  if (d < 0.0 || d > 1.0) throw UsageError(flag + ": " + v + " is not a fraction in [0, 1]");
  return d;
}

std::string defaultRobotYaml() {
  if (const char* dir = std::getenv("OMNI_ROBOT_CONFIG_DIR")) return std::string(dir) + "/robot.yaml";
  return std::string(OMNI_SIM_DEFAULT_CONFIG_DIR) + "/robot.yaml";
}

std::uint32_t mix32(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  const auto v = static_cast<std::uint32_t>(x ^ (x >> 32));
  return v == 0 ? 1u : v;
}

class Emulator {
 public:
  explicit Emulator(const EmulatorOptions& o) : o_(o), rng_(o.seed ^ 0xFA17ull) {
    cfg_ = sim::loadSimConfig(o.robot_yaml.empty() ? defaultRobotYaml() : o.robot_yaml, o.noise);
    if (o.period_ms > 0) cfg_.simulation.sample_period_s = o.period_ms * 1e-3;
    if (cfg_.followers.counter_bits > 16)
      throw std::runtime_error("mcu-emulator: the protocol carries follower counters of at most 16 bits; " +
                               cfg_.robot_file + " says followers.counter_bits = " +
                               std::to_string(cfg_.followers.counter_bits));
    buildPlant(Pose2{o.start_x_m, o.start_y_m, o.start_yaw_rad}, o.seed);
    period_s_ = robot_->info().sample_period_s;
    const auto& info = robot_->info();
    motor_mask_ = info.motor_counter_bits >= 32 ? 0xFFFFFFFFu : ((1u << info.motor_counter_bits) - 1u);
    follower_mask_ = (1u << info.follower_counter_bits) - 1u;
    // The MCU's set point limit: the motors' no-load wheel speed.
    max_speed_ = cfg_.motor.voltage_limit_v / (cfg_.motor.back_emf_v_s_per_rad * cfg_.motor.gear_ratio);
    byte_time_s_ = o.baud > 0 ? 10.0 / (o.baud * o.speed) : 0.0;
    if (!o.truth_out.empty()) {
      truth_ = std::fopen(o.truth_out.c_str(), "w");
      if (!truth_) throw std::runtime_error("mcu-emulator: cannot write --truth-out " + o.truth_out + ": " +
                                            std::strerror(errno));
      std::fprintf(truth_, "# kind plant_time_s x_m y_m yaw_rad vx_m_s vy_m_s wz_rad_s watchdog_trips "
                           "setpoints_rx resets\n");
    }
    boot();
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
        throw std::runtime_error("mcu-emulator: cannot create --link " + o_.link + ": " + std::strerror(errno));
    }
    parser_.reset();
    txq_.clear();
    log("pty %s%s%s", name, o_.link.empty() ? "" : " <- ", o_.link.c_str());
  }

  void closePty() {
    if (!o_.link.empty()) ::unlink(o_.link.c_str());
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    master_ = slave_ = -1;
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
      }
      if (now >= next_tick) {
        tick();
        next_tick += tick_wall;
        // Descheduled (a loaded machine): slip the schedule instead of catching
        // up in a burst the emulated UART could not carry. MCU time is
        // tick-based, so the host sees a late sample, not a gap.
        if (now - next_tick > 2 * tick_wall) next_tick = now;
        if (o_.duration_s > 0.0 && plant_t_ >= o_.duration_s - 1e-9) break;
        continue;
      }
      flushTx(now);
      Clock::time_point deadline = next_tick;
      if (!txq_.empty() && byte_time_s_ > 0.0)
        deadline = std::min(deadline, tx_clock_ + std::chrono::microseconds(250));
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
      }
    }
    return 0;
  }

 private:
  // --- plant -----------------------------------------------------------------
  void buildPlant(const Pose2& pose, std::uint64_t seed) {
    robot_ = std::make_unique<sim::SimRobot>(cfg_, seed);
    robot_->setPacing(false);
    robot_->resetPose(pose);
  }

  // --- MCU life cycle -----------------------------------------------------------
  void boot() {
    ++boots_;
    total_watchdog_trips_ += watchdog_trips_;
    boot_id_ = mix32(o_.seed * 1000003ull + boots_);
    mcu_tick_ = 0;
    session_ = false;
    sp_raw_ = {};
    sp_applied_seq_ = 0;
    last_sp_tick_ = 0;
    watchdog_stopped_ = false;
    tx_seq_ = 0;
    rx_ok_ = rx_crc_ = rx_framing_ = watchdog_trips_ = tx_overflows_ = 0;
    // Counters read 0 at boot and count from there.
    for (int i = 0; i < 4; ++i) motor_off_[i] = 0u - last_plant_motor_[i];
    for (int k = 0; k < 3; ++k) follower_off_[k] = 0u - last_plant_follower_[k];
    counter_target_pending_ = false;
    txq_.clear();
    parser_.reset();
    last_status_tick_ = 0;
    sendStatus();
  }

  double mcuTime() const { return static_cast<double>(mcu_tick_) * period_s_; }

  void tick() {
    ++mcu_tick_;
    ++plant_tick_;
    plant_t_ = static_cast<double>(plant_tick_) * period_s_;
    schedule();
    // Set-point watchdog (MCU time).
    const double since_sp = (mcu_tick_ - last_sp_tick_) * period_s_;
    if (since_sp * 1e3 > o_.watchdog_ms) {
      bool moving = false;
      for (auto v : sp_raw_) moving = moving || v != 0;
      if (moving) {
        sp_raw_ = {};
        ++watchdog_trips_;
        log("watchdog: no set point for %.0f ms, motors stopped", since_sp * 1e3);
      }
      watchdog_stopped_ = true;
    }
    std::array<double, 4> sp{};
    for (int i = 0; i < 4; ++i) sp[i] = rawToSpeed(sp_raw_[i]);
    robot_->setWheelSpeeds(sp);
    SensorSample s;
    robot_->waitForSample(s, 1.0);
    for (int i = 0; i < 4; ++i) last_plant_motor_[i] = s.motor_counts[i];
    for (int k = 0; k < 3; ++k) last_plant_follower_[k] = s.follower_counts[k];
    if (counter_target_pending_) {
      for (int i = 0; i < 4; ++i) motor_off_[i] = motor_target_[i] - s.motor_counts[i];
      for (int k = 0; k < 3; ++k) follower_off_[k] = follower_target_[k] - s.follower_counts[k];
      counter_target_pending_ = false;
    }
    TelemetryMsg t;
    t.mcu_time_us = static_cast<std::uint32_t>(std::llround(mcuTime() * 1e6));
    for (int i = 0; i < 4; ++i) {
      t.motor_counts[i] = (s.motor_counts[i] + motor_off_[i]) & motor_mask_;
      last_motor_[i] = t.motor_counts[i];
      t.wheel_speed_raw[i] = speedToRaw(s.wheel_speed_rad_s[i]);
    }
    for (int k = 0; k < 3; ++k) {
      t.follower_counts[k] = static_cast<std::uint16_t>((s.follower_counts[k] + follower_off_[k]) & follower_mask_);
      last_follower_[k] = t.follower_counts[k];
    }
    if (s.imu_valid) {
      for (int a = 0; a < 3; ++a) {
        imu_raw_[0][a] = toRaw16(s.imu.accel_m_s2[a], kAccelLsbMs2);
        imu_raw_[1][a] = toRaw16(s.imu.gyro_rad_s[a], kGyroLsbRadS);
        imu_raw_[2][a] = toRaw16(s.imu.mag_tesla[a], kMagLsbTesla);
      }
    }
    for (int a = 0; a < 3; ++a) {
      t.accel_raw[a] = imu_raw_[0][a];
      t.gyro_raw[a] = imu_raw_[1][a];
      t.mag_raw[a] = imu_raw_[2][a];
    }
    t.flags = static_cast<std::uint16_t>((s.imu_valid ? kFlagImuNew : 0) | (watchdog_stopped_ ? kFlagWatchdogStop : 0) |
                                         (clamped_ ? kFlagSetpointClamped : 0) |
                                         (robot_->status().fault ? kFlagPlantFault : 0));
    t.setpoint_seq = sp_applied_seq_;
    if (session_) queue(t);
    if ((mcu_tick_ - last_status_tick_) * period_s_ >= 0.5 - 1e-9) sendStatus();
    if (truth_ && plant_t_ - last_truth_t_ >= 0.1 - 1e-9) {
      writeTruth('T');
      last_truth_t_ = plant_t_;
    }
  }

  void schedule() {
    auto crossed = [&](double at) {
      return at >= 0.0 && plant_tick_ == static_cast<std::uint64_t>(std::max<long long>(1, std::llround(at / period_s_)));
    };
    if (crossed(o_.silence_at_s) && o_.silence_ms > 0) {
      silent_until_ = plant_t_ + o_.silence_ms * 1e-3;
      txq_.clear();
      log("fault: silent for %d ms", o_.silence_ms);
    }
    if (silent_ && plant_t_ >= silent_until_) log("fault: silence over");
    silent_ = plant_t_ < silent_until_;
    if (crossed(o_.reset_at_s)) {
      log("fault: microcontroller reset");
      ++resets_;
      boot();
    }
    if (crossed(o_.unplug_at_s) && !unplugged_) {
      log("fault: device unplugged for %d ms", o_.unplug_ms);
      closePty();
      unplugged_ = true;
      replug_at_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(o_.unplug_ms * 1e-3 / o_.speed));
    }
  }

  void writeTruth(char kind) {
    const sim::GroundTruth g = robot_->groundTruth();
    std::fprintf(truth_, "%c %.4f %.6f %.6f %.6f %.5f %.5f %.5f %u %" PRIu64 " %u\n", kind, plant_t_, g.pose.x_m,
                 g.pose.y_m, g.pose.yaw_rad, g.twist_world.vx_m_s, g.twist_world.vy_m_s, g.twist_world.wz_rad_s,
                 total_watchdog_trips_ + watchdog_trips_, setpoints_rx_, resets_);
    std::fflush(truth_);
  }

  // --- receive -----------------------------------------------------------------
  bool faultsOn(bool tx) const {
    return o_.fault_dir == "both" || (tx ? o_.fault_dir == "tx" : o_.fault_dir == "rx");
  }

  bool injure(std::uint8_t& b, bool tx) {
    if (!faultsOn(tx)) return true;
    if (o_.drop_rate > 0.0 && uni_(rng_) < o_.drop_rate) return false;
    if (o_.corrupt_rate > 0.0 && uni_(rng_) < o_.corrupt_rate) b ^= static_cast<std::uint8_t>(1u << (rng_() % 8));
    return true;
  }

  void receive(const std::uint8_t* data, std::size_t n) {
    if (silent_ && o_.silence_rx) return;
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t b = data[i];
      if (!injure(b, false)) continue;
      const ParserCounters before = parser_.counters();
      if (parser_.push(b)) {
        ++rx_ok_;
        handle(parser_.frame());
      } else {
        const ParserCounters& c = parser_.counters();
        rx_crc_ += static_cast<std::uint16_t>(c.crc_errors - before.crc_errors);
        rx_framing_ += static_cast<std::uint16_t>((c.cobs_errors + c.oversize + c.unknown_type + c.bad_size) -
                                                  (before.cobs_errors + before.oversize + before.unknown_type +
                                                   before.bad_size));
      }
    }
  }

  void handle(const Frame& f) {
    switch (static_cast<MsgType>(f.type)) {
      case MsgType::kHello: {
        HelloMsg h;
        if (!unpack(f, h)) return;
        if (h.version != kProtocolVersion) {
          queue(AckMsg{f.type, f.seq, static_cast<std::uint8_t>(AckResult::kBadVersion)});
          return;
        }
        session_ = true;
        InfoMsg im;
        const auto& info = robot_->info();
        im.firmware_major = 1;
        im.firmware_minor = 0;
        im.motor_counter_bits = static_cast<std::uint8_t>(info.motor_counter_bits);
        im.follower_counter_bits = static_cast<std::uint8_t>(info.follower_counter_bits);
        im.watchdog_ms = static_cast<std::uint16_t>(o_.watchdog_ms);
        im.telemetry_period_us = static_cast<std::uint32_t>(std::lround(period_s_ * 1e6));
        im.motor_counts_per_rev = static_cast<std::uint32_t>(std::lround(info.motor_counts_per_rev));
        im.follower_counts_per_rev = static_cast<std::uint32_t>(std::lround(info.follower_counts_per_rev));
        im.boot_id = boot_id_;
        im.host_nonce = h.host_nonce;
        queue(im);
        log("session (HELLO %08x)", h.host_nonce);
        return;
      }
      case MsgType::kSetSpeeds: {
        SetSpeedsMsg m;
        if (!session_ || !unpack(f, m)) return;
        clamped_ = false;
        const auto lim = static_cast<std::int16_t>(std::floor(max_speed_ / kSpeedLsbRadS));
        for (int i = 0; i < 4; ++i) {
          std::int16_t v = m.speed_raw[i];
          if (v > lim || v < -lim) {
            v = v > 0 ? lim : static_cast<std::int16_t>(-lim);
            clamped_ = true;
          }
          sp_raw_[i] = v;
        }
        sp_applied_seq_ = f.seq;
        last_sp_tick_ = mcu_tick_;
        watchdog_stopped_ = false;
        ++setpoints_rx_;
        return;
      }
      case MsgType::kSetGains: {
        SetGainsMsg g;
        if (!session_ || !unpack(f, g)) return;
        AckResult r = AckResult::kOk;
        if (!std::isfinite(g.kp) || !(g.kp > 0.f) || !(g.ti_s > 0.f) || !std::isfinite(g.td_s) || g.td_s < 0.f) {
          r = AckResult::kBadValue;
        } else if (!atRest()) {
          r = AckResult::kBusy;
        } else {
          // Rebuild the plant with the new loops at the same pose; the MCU's
          // counters continue from their last values.
          cfg_.wheel_pid.kp_v_per_rad_s = g.kp;
          cfg_.wheel_pid.ti_s = g.ti_s;
          cfg_.wheel_pid.td_s = g.td_s;
          const Pose2 pose = robot_->groundTruth().pose;
          buildPlant(pose, o_.seed + 7919ull * ++gain_changes_);
          motor_target_ = last_motor_;
          follower_target_ = last_follower_;
          counter_target_pending_ = true;
          log("gains kp %.3f ti %.4f td %.4f applied", g.kp, g.ti_s, g.td_s);
        }
        queue(AckMsg{f.type, f.seq, static_cast<std::uint8_t>(r)});
        return;
      }
      case MsgType::kHeartbeat: {
        HeartbeatMsg h;
        if (!unpack(f, h)) return;
        HeartbeatEchoMsg e;
        e.host_time_us = h.host_time_us;
        e.mcu_time_us = static_cast<std::uint32_t>(std::llround(mcuTime() * 1e6));
        queue(e);
        flushTx(Clock::now());
        return;
      }
      default:
        return;  // MCU-bound types only
    }
  }

  bool atRest() const {
    for (auto v : sp_raw_)
      if (v != 0) return false;
    for (double w : robot_->groundTruth().wheel_speed_rad_s)
      if (std::abs(w) > 0.05) return false;
    return true;
  }

  void sendStatus() {
    StatusMsg sm;
    sm.boot_id = boot_id_;
    sm.mcu_time_us = static_cast<std::uint32_t>(std::llround(mcuTime() * 1e6));
    sm.flags = static_cast<std::uint16_t>((session_ ? 0 : kFlagNoSession) | (watchdog_stopped_ ? kFlagWatchdogStop : 0));
    sm.rx_frames_ok = rx_ok_;
    sm.rx_crc_errors = rx_crc_;
    sm.rx_framing_errors = rx_framing_;
    sm.watchdog_trips = watchdog_trips_;
    sm.tx_overflows = tx_overflows_;
    queue(sm);
    last_status_tick_ = mcu_tick_;
  }

  // --- transmit (emulated UART) -------------------------------------------------
  template <class Msg>
  void queue(const Msg& m) {
    WireFrame w;
    if (!encodeMessage(m, tx_seq_++, w)) return;
    if (silent_ || unplugged_) return;  // the frame is "sent" into the void
    if (txq_.size() + w.size > kTxBuffer) {
      ++tx_overflows_;
      return;
    }
    if (txq_.empty()) {
      // Line idle: lead with a delimiter, so a frame whose end was lost
      // before the idle gap cannot swallow this one.
      tx_clock_ = std::max(tx_clock_, Clock::now());
      txq_.push_back(0x00);
    }
    txq_.insert(txq_.end(), w.bytes.begin(), w.bytes.begin() + static_cast<std::ptrdiff_t>(w.size));
  }

  void flushTx(Clock::time_point now) {
    if (txq_.empty() || master_ < 0) return;
    std::size_t n = txq_.size();
    if (byte_time_s_ > 0.0) {
      const double dt = std::chrono::duration<double>(now - tx_clock_).count();
      n = std::min(n, static_cast<std::size_t>(std::max(0.0, dt / byte_time_s_)));
    }
    if (n == 0) return;
    std::uint8_t out[1024];
    std::size_t m = 0;
    for (std::size_t i = 0; i < n && m < sizeof out; ++i) {
      std::uint8_t b = txq_[i];
      if (injure(b, true)) out[m++] = b;
    }
    txq_.erase(txq_.begin(), txq_.begin() + static_cast<std::ptrdiff_t>(n));
    if (byte_time_s_ > 0.0)
      tx_clock_ += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(n * byte_time_s_));
    // A UART shifts bytes out whether or not anyone listens: a full pty buffer loses them.
    if (m > 0) [[maybe_unused]] ssize_t r = ::write(master_, out, m);
  }

  template <class... A>
  void log(const char* fmt, A... a) {
    if (!o_.verbose) return;
    std::fprintf(stderr, "[mcu %8.3f] ", plant_t_);
    std::fprintf(stderr, fmt, a...);
    std::fputc('\n', stderr);
  }

  static constexpr std::size_t kTxBuffer = 512;

  EmulatorOptions o_;
  sim::SimConfig cfg_;
  std::unique_ptr<sim::SimRobot> robot_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
  double period_s_ = 0.01;
  double max_speed_ = 30.0;
  double byte_time_s_ = 0.0;
  std::uint32_t motor_mask_ = 0xFFFFFFFFu, follower_mask_ = 0xFFFFu;

  int master_ = -1, slave_ = -1;
  std::string pty_path_;
  FrameParser parser_;
  std::deque<std::uint8_t> txq_;
  Clock::time_point tx_clock_{};

  // MCU state (RAM: cleared at boot)
  std::uint64_t boots_ = 0;
  std::uint32_t boot_id_ = 0;
  std::uint64_t mcu_tick_ = 0, last_sp_tick_ = 0, last_status_tick_ = 0;
  bool session_ = false;
  std::array<std::int16_t, 4> sp_raw_{};
  std::uint16_t sp_applied_seq_ = 0;
  bool watchdog_stopped_ = false, clamped_ = false;
  std::uint16_t tx_seq_ = 0;
  std::uint16_t rx_ok_ = 0, rx_crc_ = 0, rx_framing_ = 0, watchdog_trips_ = 0, tx_overflows_ = 0;
  std::array<std::uint32_t, 4> motor_off_{}, motor_target_{}, last_motor_{};
  std::array<std::uint32_t, 3> follower_off_{}, follower_target_{}, last_follower_{};
  bool counter_target_pending_ = false;
  std::array<std::uint32_t, 4> last_plant_motor_{};
  std::array<std::uint32_t, 3> last_plant_follower_{};
  std::array<std::array<std::int16_t, 3>, 3> imu_raw_{};

  // Emulator-wide (survive resets)
  std::uint64_t plant_tick_ = 0;
  double plant_t_ = 0.0, last_truth_t_ = -1.0;
  double silent_until_ = -1.0;
  bool silent_ = false, unplugged_ = false;
  Clock::time_point replug_at_{};
  std::uint64_t setpoints_rx_ = 0, gain_changes_ = 0;
  unsigned total_watchdog_trips_ = 0, resets_ = 0;
  std::FILE* truth_ = nullptr;
};

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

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
      } else if (a == "--noise") {
        o.noise = value();
      } else if (a == "--seed") {
        o.seed = static_cast<std::uint64_t>(parseInt(a, value(), 0, 0x7FFFFFFFFFFFFFFFL));
      } else if (a == "--start") {
        const std::string s = value();
        double x = 0, y = 0, yaw = 0;
        char extra = 0;
        // NOLINTNEXTLINE(cert-err34-c): n counts the fields read; overflow gives inf, refused below.
        const int n = std::sscanf(s.c_str(), "%lf,%lf,%lf%c", &x, &y, &yaw, &extra);
        if (n < 2 || n > 3 || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw))
          throw UsageError("--start: expected X,Y[,YAW_DEG], got '" + s + "'");
        o.start_x_m = x;
        o.start_y_m = y;
        o.start_yaw_rad = yaw * 3.14159265358979323846 / 180.0;
      } else if (a == "--baud") {
        o.baud = static_cast<int>(parseInt(a, value(), 0, 20000000));
      } else if (a == "--speed") {
        o.speed = parseNumber(a, value());
        if (!(o.speed >= 0.01 && o.speed <= 100.0)) throw UsageError("--speed: must be in [0.01, 100]");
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
  return emu.run(stop);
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
    return runMcuEmulator(o, g_stop, [](const std::string& path) {
      std::printf("%s\n", path.c_str());
      std::fflush(stdout);
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omni mcu-emulator: %s\n", e.what());
    return 2;
  }
}

}  // namespace serial
}  // namespace omni
