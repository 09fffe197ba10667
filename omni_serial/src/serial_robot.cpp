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
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace omni {
namespace serial {

using Clock = std::chrono::steady_clock;

namespace {

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/// The session's time base: steady_clock in seconds.
double nowS() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

std::string errnoText(int e) { return std::string(std::strerror(e)); }

/// What can be done about the adapter's latency timer (FTDI-style USB serial
/// adapters batch received bytes for up to 16 ms by default).
std::string lowerLatency(int fd, const std::string& port) {
  serial_struct ss{};
  if (ioctl(fd, TIOCGSERIAL, &ss) != 0) {
    const int e = errno;
    if (e == ENOTTY || e == EINVAL)
      return "not a UART driver (" + errnoText(e) + "): no latency timer to lower";
    return "TIOCGSERIAL failed: " + errnoText(e);
  }
  std::string note;
  if (ss.flags & ASYNC_LOW_LATENCY) {
    note = "ASYNC_LOW_LATENCY already set";
  } else {
    ss.flags |= ASYNC_LOW_LATENCY;
    note = ioctl(fd, TIOCSSERIAL, &ss) == 0
               ? "ASYNC_LOW_LATENCY set (ftdi_sio: latency timer 1 ms)"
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
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 576000:
      return B576000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    default:
      return 0;
  }
}

namespace {

LinkSessionOptions sessionOptions(const SerialOptions& o) {
  LinkSessionOptions s;
  s.stale_timeout_s = o.stale_timeout_s;
  s.heartbeat_period_s = o.heartbeat_period_s;
  s.hello_retry_s = o.hello_retry_s;
  s.hello_retry_max_s = o.reconnect_max_s;
  s.stop_repeat_s = o.stop_repeat_s;
  s.queue_capacity = o.queue_capacity;
  return s;
}

}  // namespace

/// The port: the device, its reopen back-off and the I/O thread. Every
/// protocol decision is the session's; the port feeds it bytes and the time
/// under `m` and writes what it queues.
struct SerialRobot::Impl {
  explicit Impl(const SerialOptions& o) : opt(o), session(sessionOptions(o)) {}

  SerialOptions opt;
  LinkSession session;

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
  std::string open_error;
  std::string low_latency_note;
  Clock::time_point next_open{};
  double reopen_delay = 0.05;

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
    low_latency_note = opt.low_latency ? lowerLatency(f, opt.port) : "not requested";
    fd = f;
    open_error.clear();
    session.onConnected(nowS());
    return true;
  }

  void closeDevice(const std::string& why) {
    if (fd >= 0) ::close(fd);
    fd = -1;
    session.onDisconnected(why, nowS());
    reopen_delay = opt.reconnect_min_s;
    next_open = Clock::now() + seconds(reopen_delay);
  }

  /// Writes what the session queued, as far as the device takes it (locked).
  void flush() {
    while (fd >= 0 && !session.txPending().empty()) {
      const std::vector<std::uint8_t>& tx = session.txPending();
      const ssize_t n = ::write(fd, tx.data(), tx.size());
      if (n > 0) {
        session.txConsumed(static_cast<std::size_t>(n));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno != EAGAIN) {
        const int e = errno;
        closeDevice("write: " + errnoText(e));
      } else {
        wake();  // let the I/O thread wait for POLLOUT
      }
      return;
    }
  }

  /// After the session saw bytes or time: wake whoever waits (locked).
  void notify() {
    if (session.hasSample()) cv_sample.notify_one();
    if (session.infoKnown() && session.sessionUp()) cv_session.notify_all();
    AckMsg a;
    if (session.ackReceived(a)) cv_ack.notify_all();
  }

  void run() {
    std::uint8_t buf[512];
    std::unique_lock<std::mutex> lk(m);
    while (!quit.load()) {
      const auto now = Clock::now();
      if (fd < 0 && now >= next_open) {
        if (!openDevice()) {
          reopen_delay =
              std::min(opt.reconnect_max_s, std::max(opt.reconnect_min_s, reopen_delay * 2.0));
          next_open = now + seconds(reopen_delay);
        }
      }
      if (fd >= 0) {
        session.poll(nowS());
        flush();
      }

      pollfd p[2];
      int n = 0;
      p[n++] = {wake_fd, POLLIN, 0};
      const bool have_fd = fd >= 0;
      if (have_fd)
        p[n++] = {fd, static_cast<short>(POLLIN | (session.txPending().empty() ? 0 : POLLOUT)), 0};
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
            session.onBytes(buf, static_cast<std::size_t>(got), nowS());
            flush();
            notify();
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
};

SerialRobot::SerialRobot(const SerialOptions& options) {
  if (options.port.empty())
    throw std::runtime_error("serial: no port given (expected a device path such as /dev/ttyUSB0)");
  if (baudConstant(options.baud) == 0)
    throw std::runtime_error("serial: baud " + std::to_string(options.baud) +
                             " is not a standard rate");
  if (!(options.stale_timeout_s > 0.0) || !(options.connect_timeout_s > 0.0) ||
      !(options.heartbeat_period_s > 0.0))
    throw std::runtime_error(
        "serial: stale_timeout_s, connect_timeout_s and heartbeat_period_s must be > 0");
  impl_ = std::make_unique<Impl>(options);
  Impl& d = *impl_;
  d.reopen_delay = options.reconnect_min_s;
  d.wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (d.wake_fd < 0) throw std::runtime_error("serial: eventfd: " + errnoText(errno));
  d.next_open = Clock::now();
  d.thread = std::thread([&d] { d.run(); });
  std::unique_lock<std::mutex> lk(d.m);
  const bool ok = d.cv_session.wait_for(lk, seconds(options.connect_timeout_s), [&] {
    return d.session.infoKnown() && d.session.sessionUp();
  });
  if (!ok) {
    const SerialStats& st = d.session.stats();
    std::string why = !d.open_error.empty() ? d.open_error
                      : st.fault            ? st.message
                                            : "the device opened but no INFO reply to HELLO";
    lk.unlock();
    d.quit = true;
    d.wake();
    d.thread.join();
    if (d.fd >= 0) ::close(d.fd);
    ::close(d.wake_fd);
    throw std::runtime_error("serial: no handshake with the microcontroller on " + options.port +
                             " within " + std::to_string(options.connect_timeout_s) + " s: " + why);
  }
}

SerialRobot::~SerialRobot() {
  Impl& d = *impl_;
  {
    std::lock_guard<std::mutex> lk(d.m);
    d.session.sendStop();  // leave the robot stopped
    d.flush();
  }
  d.quit = true;
  d.wake();
  if (d.thread.joinable()) d.thread.join();
  if (d.fd >= 0) ::close(d.fd);
  if (d.wake_fd >= 0) ::close(d.wake_fd);
}

const RobotInfo& SerialRobot::info() const { return impl_->session.robotInfo(); }

void SerialRobot::setWheelSpeeds(const std::array<double, kNumWheels>& sp) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.m);
  d.session.setWheelSpeeds(sp);
  d.flush();
}

bool SerialRobot::waitForSample(SensorSample& out, double timeout_s) {
  Impl& d = *impl_;
  std::unique_lock<std::mutex> lk(d.m);
  if (!d.cv_sample.wait_for(lk, seconds(std::max(0.0, timeout_s)),
                            [&] { return d.session.hasSample(); }))
    return false;
  return d.session.popSample(out);
}

LinkStatus SerialRobot::status() const {
  std::lock_guard<std::mutex> lk(impl_->m);
  return impl_->session.status();
}

SerialStats SerialRobot::stats() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.m);
  SerialStats s = d.session.stats();
  s.port = d.opt.port;
  s.low_latency = d.low_latency_note;
  return s;
}

LinkProbe SerialRobot::probe() const {
  const Impl& d = *impl_;
  std::lock_guard<std::mutex> lk(d.m);
  LinkProbe p = d.session.probe();
  p.stats.port = d.opt.port;
  p.stats.low_latency = d.low_latency_note;
  return p;
}

std::uint16_t SerialRobot::lastSetpointSeq() const {
  std::lock_guard<std::mutex> lk(impl_->m);
  return impl_->session.lastSetpointSeq();
}

std::uint16_t SerialRobot::lastAppliedSetpointSeq() const {
  std::lock_guard<std::mutex> lk(impl_->m);
  return impl_->session.appliedSetpointSeq();
}

bool SerialRobot::setWheelPidGains(double kp, double ti_s, double td_s, double timeout_s,
                                   std::string* error) {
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
  d.session.sendGains(g);
  d.flush();
  AckMsg ack;
  const bool got =
      d.cv_ack.wait_for(lk, seconds(timeout_s), [&] { return d.session.ackReceived(ack); });
  d.session.cancelAckWait();
  if (!got) return fail("no acknowledgement from the microcontroller");
  switch (static_cast<AckResult>(ack.result)) {
    case AckResult::kOk:
      return true;
    case AckResult::kBusy:
      return fail("rejected: wheels not at rest");
    case AckResult::kBadValue:
      return fail("rejected: gains out of range");
    default:
      return fail("rejected (result " + std::to_string(ack.result) + ")");
  }
}

}  // namespace serial
}  // namespace omni
