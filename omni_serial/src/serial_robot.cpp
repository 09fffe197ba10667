#include "omni_serial/serial_robot.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace omni {
namespace serial {

using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point t, Clock::time_point now) {
  return std::chrono::duration<double>(now - t).count();
}

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::uint32_t hostMicros() {
  return static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch()).count());
}

std::string errnoText(int e) { return std::string(std::strerror(e)); }

/// What can be done about the adapter's latency timer (FTDI-style USB serial
/// adapters batch received bytes for up to 16 ms by default).
std::string lowerLatency(int fd, const std::string& port) {
  serial_struct ss{};
  if (ioctl(fd, TIOCGSERIAL, &ss) != 0) {
    const int e = errno;
    if (e == ENOTTY || e == EINVAL) return "not a UART driver (" + errnoText(e) + "): no latency timer to lower";
    return "TIOCGSERIAL failed: " + errnoText(e);
  }
  std::string note;
  if (ss.flags & ASYNC_LOW_LATENCY) {
    note = "ASYNC_LOW_LATENCY already set";
  } else {
    ss.flags |= ASYNC_LOW_LATENCY;
    note = ioctl(fd, TIOCSSERIAL, &ss) == 0 ? "ASYNC_LOW_LATENCY set (ftdi_sio: latency timer 1 ms)"
                                            : "TIOCSSERIAL ASYNC_LOW_LATENCY failed: " + errnoText(errno);
  }
  // Report the USB adapter's latency timer if sysfs has one.
  char real[PATH_MAX];
  if (realpath(port.c_str(), real) != nullptr) {
    std::string name(real);
    name = name.substr(name.find_last_of('/') + 1);
    std::ifstream f("/sys/bus/usb-serial/devices/" + name + "/latency_timer");
    int ms = -1;
    if (f >> ms) note += "; latency_timer = " + std::to_string(ms) + " ms";
  }
  return note;
}

}  // namespace

unsigned baudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    default: return 0;
  }
}

struct SerialRobot::Impl {
  SerialOptions opt;
  RobotInfo* info = nullptr;  // the owner's info_, filled at the first handshake

  // --- I/O thread ---
  std::thread thread;
  std::atomic<bool> quit{false};
  int wake_fd = -1;

  // --- shared state (mutex m) ---
  mutable std::mutex m;
  std::condition_variable cv_sample;
  std::condition_variable cv_session;
  std::condition_variable cv_ack;
  int fd = -1;
  std::vector<std::uint8_t> tx;  // bytes not yet accepted by the device
  std::uint16_t tx_seq = 0;
  std::uint16_t last_setpoint_seq = 0;
  std::uint16_t applied_setpoint_seq = 0;
  std::deque<SensorSample> queue;
  SerialStats st;
  std::string open_error;

  // Session / handshake
  bool have_info = false;
  InfoMsg first_info{};
  std::uint32_t hello_nonce = 0;
  Clock::time_point next_hello{};
  double hello_interval = 0.1;
  Clock::time_point session_since{};

  // Telemetry bookkeeping
  FrameParser parser;
  SequenceTracker rx_seq;
  bool have_telemetry = false;          // since the last session start
  Clock::time_point last_telemetry_wall{};
  std::uint32_t last_mcu_time_raw = 0;
  std::uint64_t mcu_time_us = 0;        // unwrapped (this boot)
  std::int64_t stamp_offset_us = 0;     // reported stamp = mcu_time_us + offset
  std::int64_t last_stamp_us = 0;
  bool have_stamp = false;
  std::uint32_t host_seq = 0;
  std::array<std::uint32_t, kNumWheels> motor_offset{};
  std::array<std::uint32_t, kNumFollowers> follower_offset{};
  std::array<std::uint32_t, kNumWheels> last_motor{};
  std::array<std::uint32_t, kNumFollowers> last_follower{};
  bool rebase_pending = false;          // MCU reset: continue counters from the last reported values
  Clock::time_point last_sample_wall{};

  // Fault state
  Clock::time_point next_stop_repeat{};
  Clock::time_point fault_since{};
  Clock::time_point next_open{};
  double reopen_delay = 0.05;
  Clock::time_point next_heartbeat{};
  double rtt_sum = 0.0;

  // Gains ack
  bool ack_wait = false;
  std::uint16_t ack_seq = 0;
  bool ack_have = false;
  AckMsg ack{};

  std::uint32_t motor_mask = 0xFFFFFFFFu, follower_mask = 0xFFFFu;

  // ------------------------------------------------------------------------
  void wake() {
    if (wake_fd >= 0) {
      const std::uint64_t one = 1;
      [[maybe_unused]] ssize_t r = ::write(wake_fd, &one, sizeof one);
    }
  }

  /// Opens and configures the device (locked). Returns false with open_error.
  bool openDevice() {
    const int f = ::open(opt.port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (f < 0) {
      open_error = "cannot open " + opt.port + ": " + errnoText(errno);
      return false;
    }
    auto fail = [&](const std::string& what) {
      open_error = opt.port + ": " + what + ": " + errnoText(errno);
      ::close(f);
      return false;
    };
    if (!isatty(f)) return fail("not a terminal device");
    if (flock(f, LOCK_EX | LOCK_NB) != 0) return fail("port is in use by another process (flock)");
    termios t{};
    if (tcgetattr(f, &t) != 0) return fail("tcgetattr");
    cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~(CSTOPB | CRTSCTS | PARENB | CSIZE);
    t.c_cflag |= CS8;
    t.c_iflag &= ~(IXON | IXOFF | IXANY);
    t.c_cc[VMIN] = 1;  // with O_NONBLOCK: EAGAIN = no data, 0 = hang-up
    t.c_cc[VTIME] = 0;
    const speed_t sp = baudConstant(opt.baud);
    cfsetispeed(&t, sp);
    cfsetospeed(&t, sp);
    if (tcsetattr(f, TCSANOW, &t) != 0) return fail("tcsetattr");
    tcflush(f, TCIOFLUSH);
    st.low_latency = opt.low_latency ? lowerLatency(f, opt.port) : "not requested";
    fd = f;
    tx.clear();
    parser.reset();
    st.connected = true;
    open_error.clear();
    return true;
  }

  void closeDevice(const std::string& why) {
    if (fd >= 0) ::close(fd);
    fd = -1;
    tx.clear();
    st.connected = false;
    st.session = false;
    have_telemetry = false;
    ++st.device_losses;
    raiseFault("device lost (" + why + "): reconnecting");
    reopen_delay = opt.reconnect_min_s;
    next_open = Clock::now() + seconds(reopen_delay);
  }

  void raiseFault(const std::string& why) {
    const auto now = Clock::now();
    if (!st.fault) fault_since = now;
    st.fault = true;
    st.stopped_by_host = true;
    st.message = why;
    sendStop();
    next_stop_repeat = now + seconds(opt.stop_repeat_s);
  }

  void clearFault(const std::string& note) {
    if (!st.fault) return;
    const double ms = 1e3 * secondsSince(fault_since, Clock::now());
    st.fault = false;
    char buf[64];
    std::snprintf(buf, sizeof buf, " after %.0f ms", ms);
    st.message = "recovered: " + note + buf + " (wheels held at zero until the next set point)";
  }

  // --- transmit (locked) ---
  template <class Msg>
  std::uint16_t send(const Msg& msg) {
    const std::uint16_t seq = tx_seq++;
    WireFrame w;
    if (!encodeMessage(msg, seq, w)) return seq;
    if (fd < 0 || tx.size() + w.size > 4096) {
      ++st.tx_dropped;
      return seq;
    }
    if (tx.empty()) tx.push_back(0x00);  // leading delimiter: resync after a lost one
    tx.insert(tx.end(), w.bytes.begin(), w.bytes.begin() + static_cast<std::ptrdiff_t>(w.size));
    ++st.frames_tx;
    flush();
    return seq;
  }

  void flush() {
    while (fd >= 0 && !tx.empty()) {
      const ssize_t n = ::write(fd, tx.data(), tx.size());
      if (n > 0) {
        tx.erase(tx.begin(), tx.begin() + n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno != EAGAIN) {
        const int e = errno;
        closeDevice("write: " + errnoText(e));
      } else if (!tx.empty()) {
        wake();  // let the I/O thread wait for POLLOUT
      }
      return;
    }
  }

  void sendStop() {
    if (fd < 0) return;
    SetSpeedsMsg z{};
    last_setpoint_seq = send(z);
  }

  void sendHello() {
    HelloMsg h;
    hello_nonce = hostMicros() ^ 0x5A5A0000u ^ static_cast<std::uint32_t>(st.handshakes);
    h.host_nonce = hello_nonce;
    send(h);
  }

  // --- receive (locked) ---
  void onFrame(const Frame& f) {
    rx_seq.update(f.seq);
    st.frames_lost = rx_seq.lost();
    switch (static_cast<MsgType>(f.type)) {
      case MsgType::kInfo: {
        InfoMsg im;
        if (unpack(f, im)) onInfo(im);
        break;
      }
      case MsgType::kTelemetry: {
        TelemetryMsg tm;
        if (unpack(f, tm)) onTelemetry(tm);
        break;
      }
      case MsgType::kStatus: {
        StatusMsg sm;
        if (unpack(f, sm)) onStatus(sm);
        break;
      }
      case MsgType::kHeartbeatEcho: {
        HeartbeatEchoMsg e;
        if (unpack(f, e)) {
          const double rtt = static_cast<std::uint32_t>(hostMicros() - e.host_time_us) * 1e-6;
          if (rtt < 10.0) {
            st.rtt_last_s = rtt;
            st.rtt_min_s = st.rtt_count == 0 ? rtt : std::min(st.rtt_min_s, rtt);
            st.rtt_max_s = std::max(st.rtt_max_s, rtt);
            rtt_sum += rtt;
            ++st.rtt_count;
            st.rtt_mean_s = rtt_sum / static_cast<double>(st.rtt_count);
          }
        }
        break;
      }
      case MsgType::kAck: {
        AckMsg a;
        if (unpack(f, a) && ack_wait && a.acked_seq == ack_seq) {
          ack = a;
          ack_have = true;
          cv_ack.notify_all();
        }
        break;
      }
      default:
        break;  // host-bound types only; anything else is ignored
    }
  }

  void onInfo(const InfoMsg& im) {
    if (im.host_nonce != hello_nonce) return;  // a late reply to an older HELLO
    if (im.version != kProtocolVersion) {
      raiseFault("protocol version mismatch: MCU speaks " + std::to_string(im.version) + ", host " +
                 std::to_string(kProtocolVersion));
      return;
    }
    if (im.motor_counter_bits < 2 || im.motor_counter_bits > 32 || im.follower_counter_bits < 2 ||
        im.follower_counter_bits > 16 || im.telemetry_period_us == 0 || im.motor_counts_per_rev == 0 ||
        im.follower_counts_per_rev == 0) {
      raiseFault("MCU reported invalid robot facts in its INFO frame");
      return;
    }
    if (!have_info) {
      first_info = im;
      have_info = true;
      info->backend = "serial";
      info->sample_period_s = im.telemetry_period_us * 1e-6;
      info->motor_counter_bits = im.motor_counter_bits;
      info->follower_counter_bits = im.follower_counter_bits;
      info->motor_counts_per_rev = im.motor_counts_per_rev;
      info->follower_counts_per_rev = im.follower_counts_per_rev;
      motor_mask = im.motor_counter_bits == 32 ? 0xFFFFFFFFu : ((1u << im.motor_counter_bits) - 1u);
      follower_mask = (1u << im.follower_counter_bits) - 1u;
    } else {
      if (im.motor_counter_bits != first_info.motor_counter_bits ||
          im.follower_counter_bits != first_info.follower_counter_bits ||
          im.telemetry_period_us != first_info.telemetry_period_us ||
          im.motor_counts_per_rev != first_info.motor_counts_per_rev ||
          im.follower_counts_per_rev != first_info.follower_counts_per_rev) {
        raiseFault("a different robot answered after the reconnect (INFO differs): refusing its telemetry");
        return;
      }
      if (im.boot_id != st.boot_id) noteReset(im.boot_id);
    }
    st.boot_id = im.boot_id;
    st.session = true;
    ++st.handshakes;
    have_telemetry = false;
    session_since = Clock::now();
    last_telemetry_wall = session_since;
    hello_interval = opt.hello_retry_s;
    cv_session.notify_all();
  }

  void noteReset(std::uint32_t new_boot) {
    ++st.mcu_resets;
    rebase_pending = true;
    st.boot_id = new_boot;
    char buf[96];
    std::snprintf(buf, sizeof buf, "microcontroller reset detected (boot_id %08x): counters re-based", new_boot);
    st.message = buf;
  }

  void onStatus(const StatusMsg& sm) {
    st.mcu_status = sm;
    st.have_mcu_status = true;
    if (have_info && sm.boot_id != st.boot_id) {
      // Reset without the host noticing a gap: start a new session.
      noteReset(sm.boot_id);
      st.session = false;
      next_hello = Clock::now();
    }
    if ((sm.flags & kFlagNoSession) && st.session) {
      st.session = false;
      next_hello = Clock::now();
    }
  }

  void onTelemetry(const TelemetryMsg& tm) {
    if (!st.session) return;
    const auto now = Clock::now();
    const std::uint32_t period_us = first_info.telemetry_period_us;
    // MCU clock, unwrapped (32-bit microseconds; a step backwards is ignored).
    if (rebase_pending || !have_stamp) {
      mcu_time_us = tm.mcu_time_us;
    } else {
      const auto delta = static_cast<std::int32_t>(tm.mcu_time_us - last_mcu_time_raw);
      if (delta <= 0) return;  // duplicate or time going backwards: never delivered
      mcu_time_us += static_cast<std::uint64_t>(delta);
    }
    last_mcu_time_raw = tm.mcu_time_us;

    std::uint32_t steps = 1;
    if (rebase_pending && have_stamp) {
      // The MCU restarted its counters and clock at 0 at boot. Continue from
      // the last delivered values, taking the boot to be one period after the
      // last sample received: counters, stamp and sequence go on without a
      // jump; only motion between that sample and the boot is lost.
      for (int i = 0; i < kNumWheels; ++i) motor_offset[i] = last_motor[i];
      for (int k = 0; k < kNumFollowers; ++k) follower_offset[k] = last_follower[k];
      stamp_offset_us = last_stamp_us + period_us;
      const std::int64_t d = static_cast<std::int64_t>(mcu_time_us) + stamp_offset_us - last_stamp_us;
      steps = static_cast<std::uint32_t>(std::max<std::int64_t>(1, (d + period_us / 2) / period_us));
      rebase_pending = false;
    } else if (rebase_pending) {
      rebase_pending = false;
    } else if (have_stamp) {
      const std::int64_t stamp = static_cast<std::int64_t>(mcu_time_us) + stamp_offset_us;
      const std::int64_t d = stamp - last_stamp_us;
      steps = static_cast<std::uint32_t>(std::max<std::int64_t>(1, (d + period_us / 2) / period_us));
    }
    if (have_stamp) st.samples_lost += steps - 1;

    SensorSample s;
    const std::int64_t stamp = static_cast<std::int64_t>(mcu_time_us) + stamp_offset_us;
    s.stamp_s = stamp * 1e-6;
    host_seq = have_stamp ? host_seq + steps : 0;
    s.sequence = host_seq;
    for (int i = 0; i < kNumWheels; ++i) {
      s.motor_counts[i] = (tm.motor_counts[i] + motor_offset[i]) & motor_mask;
      s.wheel_speed_rad_s[i] = rawToSpeed(tm.wheel_speed_raw[i]);
      last_motor[i] = s.motor_counts[i];
    }
    for (int k = 0; k < kNumFollowers; ++k) {
      s.follower_counts[k] = (tm.follower_counts[k] + follower_offset[k]) & follower_mask;
      last_follower[k] = s.follower_counts[k];
    }
    for (int a = 0; a < 3; ++a) {
      s.imu.accel_m_s2[a] = tm.accel_raw[a] * kAccelLsbMs2;
      s.imu.gyro_rad_s[a] = tm.gyro_raw[a] * kGyroLsbRadS;
      s.imu.mag_tesla[a] = tm.mag_raw[a] * kMagLsbTesla;
    }
    s.imu_valid = (tm.flags & kFlagImuNew) != 0;
    last_stamp_us = stamp;
    have_stamp = true;
    have_telemetry = true;
    last_telemetry_wall = now;
    last_sample_wall = now;
    st.mcu_flags = tm.flags;
    applied_setpoint_seq = tm.setpoint_seq;
    ++st.samples_received;
    if (queue.size() >= opt.queue_capacity) {
      queue.pop_front();
      ++st.queue_overruns;
    }
    queue.push_back(s);
    cv_sample.notify_one();
    if (st.fault && st.connected) clearFault("telemetry resumed");
  }

  // --- the I/O thread ---
  void run() {
    std::uint8_t buf[512];
    std::unique_lock<std::mutex> lk(m);
    while (!quit.load()) {
      auto now = Clock::now();
      if (fd < 0 && now >= next_open) {
        if (openDevice()) {
          if (st.device_losses > 0) ++st.reconnects;
          st.session = false;
          hello_interval = opt.hello_retry_s;
          next_hello = now;
          next_heartbeat = now;
        } else {
          reopen_delay = std::min(opt.reconnect_max_s, std::max(opt.reconnect_min_s, reopen_delay * 2.0));
          next_open = now + seconds(reopen_delay);
        }
      }
      if (fd >= 0) timers(now);

      pollfd p[2];
      int n = 0;
      p[n++] = {wake_fd, POLLIN, 0};
      const bool have_fd = fd >= 0;
      if (have_fd) p[n++] = {fd, static_cast<short>(POLLIN | (tx.empty() ? 0 : POLLOUT)), 0};
      lk.unlock();
      const int r = ::poll(p, static_cast<nfds_t>(n), 5);
      lk.lock();
      if (r < 0) continue;
      if (p[0].revents & POLLIN) {
        std::uint64_t v;
        [[maybe_unused]] ssize_t rr = ::read(wake_fd, &v, sizeof v);
      }
      if (!have_fd || fd < 0 || n < 2) continue;
      if (p[1].revents & POLLIN) {
        for (;;) {
          const ssize_t got = ::read(fd, buf, sizeof buf);
          if (got > 0) {
            st.parser = parser.counters();
            parser.feed(buf, static_cast<std::size_t>(got), [this](const Frame& f) { onFrame(f); });
            st.parser = parser.counters();
            if (fd < 0) break;
            continue;
          }
          if (got == 0) {
            closeDevice("hang-up");
          } else if (errno == EINTR) {
            continue;
          } else if (errno != EAGAIN) {
            const int e = errno;
            closeDevice("read: " + errnoText(e));
          }
          break;
        }
      } else if (p[1].revents & (POLLHUP | POLLERR | POLLNVAL)) {
        closeDevice(p[1].revents & POLLHUP ? "hang-up" : "poll error");
      }
      if (fd >= 0 && (p[1].revents & POLLOUT)) flush();
    }
  }

  void timers(Clock::time_point now) {
    // Handshake until a session exists; while faulted keep asking, so a
    // microcontroller that reset during the outage is found (its INFO carries
    // a new boot_id).
    if ((!st.session || st.fault) && now >= next_hello) {
      sendHello();
      next_hello = now + seconds(hello_interval);
      hello_interval = std::min(st.session ? 0.25 : opt.reconnect_max_s, hello_interval * 2.0);
    }
    if (now >= next_heartbeat) {
      HeartbeatMsg hb;
      hb.host_time_us = hostMicros();
      send(hb);
      next_heartbeat = now + seconds(opt.heartbeat_period_s);
    }
    if (st.session && secondsSince(last_telemetry_wall, now) > opt.stale_timeout_s && !st.fault) {
      ++st.stale_events;
      char buf[128];
      std::snprintf(buf, sizeof buf, "telemetry stale (none for %.0f ms): wheels commanded to stop",
                    1e3 * secondsSince(last_telemetry_wall, now));
      raiseFault(buf);
      hello_interval = opt.hello_retry_s;
      next_hello = now;
    }
    if (st.fault && now >= next_stop_repeat) {
      sendStop();
      next_stop_repeat = now + seconds(opt.stop_repeat_s);
    }
  }
};

SerialRobot::SerialRobot(const SerialOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.opt = options;
  if (options.port.empty()) throw std::runtime_error("serial: no port given (expected a device path such as /dev/ttyUSB0)");
  if (baudConstant(options.baud) == 0)
    throw std::runtime_error("serial: baud " + std::to_string(options.baud) + " is not a standard rate");
  if (!(options.stale_timeout_s > 0.0) || !(options.connect_timeout_s > 0.0) || !(options.heartbeat_period_s > 0.0))
    throw std::runtime_error("serial: stale_timeout_s, connect_timeout_s and heartbeat_period_s must be > 0");
  d.info = &info_;
  d.reopen_delay = options.reconnect_min_s;
  d.hello_interval = options.hello_retry_s;
  d.st.port = options.port;
  d.wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (d.wake_fd < 0) throw std::runtime_error("serial: eventfd: " + errnoText(errno));
  d.next_open = Clock::now();
  d.thread = std::thread([&d] { d.run(); });
  std::unique_lock<std::mutex> lk(d.m);
  const bool ok = d.cv_session.wait_for(lk, seconds(options.connect_timeout_s), [&] { return d.have_info && d.st.session; });
  if (!ok) {
    std::string why = !d.open_error.empty() ? d.open_error
                      : d.st.fault          ? d.st.message
                                            : "the device opened but no INFO reply to HELLO";
    lk.unlock();
    d.quit = true;
    d.wake();
    d.thread.join();
    if (d.fd >= 0) ::close(d.fd);
    ::close(d.wake_fd);
    throw std::runtime_error("serial: no handshake with the microcontroller on " + options.port + " within " +
                             std::to_string(options.connect_timeout_s) + " s: " + why);
  }
}

SerialRobot::~SerialRobot() {
  Impl& d = *impl_;
  {
    std::lock_guard<std::mutex> lk(d.m);
    d.sendStop();  // leave the robot stopped
    d.flush();
  }
  d.quit = true;
  d.wake();
  if (d.thread.joinable()) d.thread.join();
  if (d.fd >= 0) ::close(d.fd);
  if (d.wake_fd >= 0) ::close(d.wake_fd);
}

void SerialRobot::setWheelSpeeds(const std::array<double, kNumWheels>& sp) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.m);
  SetSpeedsMsg msg;
  bool finite = true;
  for (double v : sp) finite = finite && std::isfinite(v);
  if (d.st.fault) {
    ++d.st.setpoints_overridden;  // zeros are being sent by the fault handling
    return;
  }
  if (finite) {
    for (int i = 0; i < kNumWheels; ++i) msg.speed_raw[i] = speedToRaw(sp[i]);
  } else {
    d.st.message = "non-finite wheel set point rejected: wheels stopped";
  }
  d.last_setpoint_seq = d.send(msg);
  ++d.st.setpoints_sent;
  d.st.stopped_by_host = false;
}

bool SerialRobot::waitForSample(SensorSample& out, double timeout_s) {
  Impl& d = *impl_;
  std::unique_lock<std::mutex> lk(d.m);
  if (!d.cv_sample.wait_for(lk, seconds(std::max(0.0, timeout_s)), [&] { return !d.queue.empty(); })) return false;
  out = d.queue.front();
  d.queue.pop_front();
  return true;
}

LinkStatus SerialRobot::status() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.m);
  LinkStatus s;
  s.connected = d.st.connected && d.st.session;
  s.fault = d.st.fault;
  s.message = d.st.message;
  s.samples_received = d.st.samples_received;
  s.samples_lost = d.st.samples_lost;
  const ParserCounters pc = d.parser.counters();
  s.addCounter("frames_ok", pc.frames_ok);
  s.addCounter("crc_errors", pc.crc_errors);
  s.addCounter("cobs_errors", pc.cobs_errors);
  s.addCounter("oversize_frames", pc.oversize);
  s.addCounter("unknown_type_frames", pc.unknown_type);
  s.addCounter("bad_size_frames", pc.bad_size);
  s.addCounter("frames_lost", d.st.frames_lost);
  s.addCounter("queue_overruns", d.st.queue_overruns);
  s.addCounter("tx_dropped", d.st.tx_dropped);
  s.addCounter("setpoints_overridden", d.st.setpoints_overridden);
  s.addCounter("stale_events", d.st.stale_events);
  s.addCounter("device_losses", d.st.device_losses);
  s.addCounter("reconnects", d.st.reconnects);
  s.addCounter("mcu_resets", d.st.mcu_resets);
  return s;
}

SerialStats SerialRobot::stats() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.m);
  SerialStats s = d.st;
  s.parser = d.parser.counters();
  return s;
}

std::uint16_t SerialRobot::lastSetpointSeq() const {
  std::lock_guard<std::mutex> lk(impl_->m);
  return impl_->last_setpoint_seq;
}

std::uint16_t SerialRobot::lastAppliedSetpointSeq() const {
  std::lock_guard<std::mutex> lk(impl_->m);
  return impl_->applied_setpoint_seq;
}

bool SerialRobot::setWheelPidGains(double kp, double ti_s, double td_s, double timeout_s, std::string* error) {
  Impl& d = *impl_;
  auto fail = [&](const std::string& e) {
    if (error) *error = e;
    return false;
  };
  if (!std::isfinite(kp) || !(kp > 0) || !(ti_s > 0) || !std::isfinite(td_s) || td_s < 0)
    return fail("gains must be finite with kp > 0, ti > 0 (inf allowed), td >= 0");
  std::unique_lock<std::mutex> lk(d.m);
  SetGainsMsg g;
  g.kp = static_cast<float>(kp);
  g.ti_s = static_cast<float>(ti_s);
  g.td_s = static_cast<float>(td_s);
  d.ack_wait = true;
  d.ack_have = false;
  d.ack_seq = d.send(g);
  const bool got = d.cv_ack.wait_for(lk, seconds(timeout_s), [&] { return d.ack_have; });
  d.ack_wait = false;
  if (!got) return fail("no acknowledgement from the microcontroller");
  switch (static_cast<AckResult>(d.ack.result)) {
    case AckResult::kOk: return true;
    case AckResult::kBusy: return fail("rejected: wheels not at rest");
    case AckResult::kBadValue: return fail("rejected: gains out of range");
    default: return fail("rejected (result " + std::to_string(d.ack.result) + ")");
  }
}

}  // namespace serial
}  // namespace omni
