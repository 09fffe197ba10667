#include "omni_serial/serial_robot.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "omni_serial/serial_port.hpp"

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

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// Why the gains are refused, with the kp range the check accepts for these
/// ti_s and td_s (omni_fw/wheel_loop_check.hpp; docs/firmware.md).
std::string gainRefusal(double kp, double ti_s, double td_s, const omni_fw::WheelLoopModel& m) {
  std::string text = "refused: gains kp " + number(kp) + " V/(rad/s), ti " + number(ti_s) +
                     " s, td " + number(td_s) +
                     " s; allowed: gains whose wheel loop is stable with gain margin " +
                     number(omni_fw::kWheelLoopGainMargin) + " and decays within " +
                     number(omni_fw::kWheelLoopMaxTimeConstantS) +
                     " s (docs/firmware.md, wheel PID gain bounds): with this ti and td, ";
  double lo = 0.0, hi = 0.0;
  if (!omni_fw::acceptedKpRange(ti_s, td_s, m, lo, hi)) return text + "no kp";
  return text + "kp in " + (lo > 0.0 ? "[" + number(lo) : std::string("(0")) + ", " + number(hi) +
         "] V/(rad/s)";
}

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
  SerialPort port;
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
    try {
      port.open(opt.port, opt.baud);
    } catch (const SerialPortError& e) {
      open_error = e.what();
      return false;
    }
    low_latency_note = opt.low_latency ? port.lowerLatency() : "not requested";
    open_error.clear();
    session.onConnected(nowS());
    return true;
  }

  void closeDevice(const std::string& why) {
    port.close();
    session.onDisconnected(why, nowS());
    reopen_delay = opt.reconnect_min_s;
    next_open = Clock::now() + seconds(reopen_delay);
  }

  /// Writes what the session queued, as far as the device takes it (locked).
  void flush() {
    try {
      while (port.isOpen() && !session.txPending().empty()) {
        const std::vector<std::uint8_t>& tx = session.txPending();
        const std::size_t n = port.write(tx.data(), tx.size(), 0.0);
        if (n == 0) {
          wake();  // let the I/O thread wait for POLLOUT
          return;
        }
        session.txConsumed(n);
      }
    } catch (const SerialPortError& e) {
      closeDevice(e.reason());
    }
  }

  /// Reads what the device has and feeds it to the session (locked).
  void drain() {
    std::uint8_t buf[512];
    try {
      while (port.isOpen()) {
        const std::size_t got = port.read(buf, sizeof buf, 0.0);
        if (got == 0) return;
        session.onBytes(buf, got, nowS());
        flush();
        notify();
      }
    } catch (const SerialPortError& e) {
      closeDevice(e.reason());
    }
  }

  /// After the session saw bytes or time: wake whoever waits (locked).
  void notify() {
    if (session.hasSample()) cv_sample.notify_one();
    if (session.infoKnown() && session.sessionUp()) cv_session.notify_all();
    protocol::AckMsg a;
    if (session.ackReceived(a)) cv_ack.notify_all();
  }

  void run() {
    std::unique_lock<std::mutex> lk(m);
    while (!quit.load()) {
      const auto now = Clock::now();
      if (!port.isOpen() && now >= next_open) {
        if (!openDevice()) {
          reopen_delay =
              std::min(opt.reconnect_max_s, std::max(opt.reconnect_min_s, reopen_delay * 2.0));
          next_open = now + seconds(reopen_delay);
        }
      }
      if (port.isOpen()) {
        session.poll(nowS());
        flush();
      }

      pollfd p[2];
      int n = 0;
      p[n++] = {wake_fd, POLLIN, 0};
      const bool have_fd = port.isOpen();
      if (have_fd) {
        const short out = session.txPending().empty() ? 0 : POLLOUT;
        p[n++] = {port.fd(), static_cast<short>(POLLIN | out), 0};
      }
      lk.unlock();
      const int r = ::poll(p, static_cast<nfds_t>(n), 5);
      lk.lock();
      if (r < 0) continue;
      if (p[0].revents & POLLIN) {
        std::uint64_t v;
        [[maybe_unused]] ssize_t rr = ::read(wake_fd, &v, sizeof v);
      }
      if (!have_fd || !port.isOpen() || n < 2) continue;
      if (p[1].revents & POLLIN) {
        drain();
      } else if (p[1].revents & (POLLHUP | POLLERR | POLLNVAL)) {
        closeDevice(p[1].revents & POLLHUP ? "hang-up" : "poll error");
      }
      if (port.isOpen() && (p[1].revents & POLLOUT)) flush();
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
    d.port.close();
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
  d.port.close();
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
  // The firmware's own check, on the float values it would receive.
  const auto f32 = [](double v) { return static_cast<double>(static_cast<float>(v)); };
  if (omni_fw::checkWheelGains(f32(kp), f32(ti_s), f32(td_s), d.opt.wheel_loop) !=
      omni_fw::WheelGainCheck::kOk)
    return fail(gainRefusal(kp, ti_s, td_s, d.opt.wheel_loop));
  std::unique_lock<std::mutex> lk(d.m);
  protocol::SetGainsMsg g;
  g.kp = static_cast<float>(kp);
  g.ti_s = static_cast<float>(ti_s);
  g.td_s = static_cast<float>(td_s);
  d.session.sendGains(g);
  d.flush();
  protocol::AckMsg ack;
  const bool got =
      d.cv_ack.wait_for(lk, seconds(timeout_s), [&] { return d.session.ackReceived(ack); });
  d.session.cancelAckWait();
  if (!got) return fail("no acknowledgement from the microcontroller");
  switch (static_cast<protocol::AckResult>(ack.result)) {
    case protocol::AckResult::kOk:
      return true;
    case protocol::AckResult::kBusy:
      return fail("rejected: wheels not at rest");
    case protocol::AckResult::kBadValue:
      return fail("rejected: gains out of range");
    default:
      return fail("rejected (result " + std::to_string(ack.result) + ")");
  }
}

}  // namespace serial
}  // namespace omni
