#include "omni_serial/serial_port.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace omni {
namespace serial {

namespace {

std::string errnoText(int e) { return std::string(std::strerror(e)); }

SerialPortError portError(const std::string& path, const std::string& reason) {
  return SerialPortError(path + ": " + reason, reason);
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

bool setRawMode(int fd, int baud) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return false;
  cfmakeraw(&t);
  t.c_cflag &= ~(CSTOPB | CRTSCTS | PARENB | CSIZE);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  if (baud != 0) {
    const speed_t sp = baudConstant(baud);
    if (sp == 0) {
      errno = EINVAL;
      return false;
    }
    cfsetispeed(&t, sp);
    cfsetospeed(&t, sp);
  }
  return tcsetattr(fd, TCSANOW, &t) == 0;
}

void SerialPort::open(const std::string& path, int baud) {
  close();
  if (baudConstant(baud) == 0)
    throw portError(path, "baud " + std::to_string(baud) + " is not a standard rate");
  const int f = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (f < 0) {
    const std::string why = errnoText(errno);
    throw SerialPortError("cannot open " + path + ": " + why, "cannot open: " + why);
  }
  auto fail = [&](const std::string& what) {
    const int e = errno;
    ::close(f);
    throw portError(path, what + ": " + errnoText(e));
  };
  if (!isatty(f)) fail("not a terminal device");
  if (flock(f, LOCK_EX | LOCK_NB) != 0) fail("port is in use by another process (flock)");
  if (!setRawMode(f, baud)) fail("termios raw mode");
  tcflush(f, TCIOFLUSH);
  fd_ = f;
  path_ = path;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

short SerialPort::waitFor(short events, double timeout_s) const {
  pollfd p{fd_, events, 0};
  const int ms = static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000.0));
  if (::poll(&p, 1, ms) <= 0) return 0;  // time-out, or a signal: nothing seen
  return p.revents;
}

std::size_t SerialPort::read(std::uint8_t* data, std::size_t size, double timeout_s) {
  if (fd_ < 0) throw portError(path_, "read: port is closed");
  if (timeout_s > 0.0) {
    const short ev = waitFor(POLLIN, timeout_s);
    if (ev == 0) return 0;
    if ((ev & POLLIN) == 0) throw portError(path_, ev & POLLHUP ? "hang-up" : "poll error");
  }
  for (;;) {
    const ssize_t n = ::read(fd_, data, size);
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) throw portError(path_, "hang-up");
    if (errno == EINTR) continue;
    if (errno == EAGAIN) return 0;
    throw portError(path_, "read: " + errnoText(errno));
  }
}

std::size_t SerialPort::write(const std::uint8_t* data, std::size_t size, double timeout_s) {
  if (fd_ < 0) throw portError(path_, "write: port is closed");
  bool waited = false;
  for (;;) {
    const ssize_t n = ::write(fd_, data, size);
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    if (errno != EAGAIN) throw portError(path_, "write: " + errnoText(errno));
    if (waited || timeout_s <= 0.0) return 0;
    waited = true;
    if ((waitFor(POLLOUT, timeout_s) & POLLOUT) == 0) return 0;
  }
}

std::string SerialPort::lowerLatency() {
  serial_struct ss{};
  if (ioctl(fd_, TIOCGSERIAL, &ss) != 0) {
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
    note = ioctl(fd_, TIOCSSERIAL, &ss) == 0
               ? "ASYNC_LOW_LATENCY set (ftdi_sio: latency timer 1 ms)"
               : "TIOCSSERIAL ASYNC_LOW_LATENCY failed: " + errnoText(errno);
  }
  // Report the USB adapter's latency timer if sysfs has one.
  char real[PATH_MAX];
  if (realpath(path_.c_str(), real) != nullptr) {
    std::string name(real);
    name = name.substr(name.find_last_of('/') + 1);
    std::ifstream f("/sys/bus/usb-serial/devices/" + name + "/latency_timer");
    int ms = -1;
    if (f >> ms) note += "; latency_timer = " + std::to_string(ms) + " ms";
  }
  return note;
}

}  // namespace serial
}  // namespace omni
