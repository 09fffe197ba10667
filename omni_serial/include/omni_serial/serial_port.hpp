/// @file serial_port.hpp
/// @brief The one serial port of the host: a terminal device opened raw 8N1
///        at a standard rate, non-blocking, locked against a second user,
///        with reads and writes that wait at most a given time. SerialRobot
///        (the RobotIO backend) and `omni probe` both talk through it; the
///        emulator's pty uses its setRawMode(). Plain termios, not LibSerial
///        (docs/serial_protocol.md, "Why termios").
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace omni {
namespace serial {

/// A failed port operation. what() names the device path, the operation and
/// the errno text ("/dev/ttyUSB0: read: Input/output error", "cannot open
/// /dev/ttyUSB0: No such file or directory"); reason() is the same without
/// the path ("read: Input/output error", "hang-up").
class SerialPortError : public std::runtime_error {
 public:
  SerialPortError(const std::string& what, const std::string& reason)
      : std::runtime_error(what), reason_(reason) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

/// termios speed constant for a standard rate; 0 if not standard.
unsigned baudConstant(int baud);

/// Raw 8N1 on the terminal `fd`: no line discipline, no echo, no flow
/// control, VMIN 1 / VTIME 0 (with O_NONBLOCK a read gives EAGAIN for no
/// data and 0 for a hang-up). `baud` 0 keeps the line rate (a pty has none).
/// Returns false with errno set.
bool setRawMode(int fd, int baud);

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Opens `path` (O_NONBLOCK, O_NOCTTY, close-on-exec), takes an exclusive
  /// flock (a second user of the port is refused), sets raw mode at `baud`
  /// (a standard rate) and flushes both directions. Closes what was open
  /// before. Throws SerialPortError naming the path and the errno text.
  void open(const std::string& path, int baud);
  void close();
  bool isOpen() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }
  /// The descriptor, for a poll() beside other descriptors; -1 when closed.
  int fd() const { return fd_; }

  /// Reads what is there, waiting up to `timeout_s` for the first byte (0:
  /// no wait). Returns the bytes read, 0 when none came in time. Throws
  /// SerialPortError on a hang-up or a read error.
  std::size_t read(std::uint8_t* data, std::size_t size, double timeout_s);
  /// Writes what the device takes, waiting up to `timeout_s` for room (0: no
  /// wait). Returns the bytes written, 0 when its buffer stayed full. Throws
  /// SerialPortError on a write error.
  std::size_t write(const std::uint8_t* data, std::size_t size, double timeout_s);

  /// Asks the driver for ASYNC_LOW_LATENCY (FTDI-style USB adapters batch
  /// received bytes for up to 16 ms by default) and says what came of it,
  /// with the adapter's latency timer when sysfs shows one.
  std::string lowerLatency();

 private:
  /// Waits up to timeout_s for `events` on the port; the revents seen (0: none).
  short waitFor(short events, double timeout_s) const;

  int fd_ = -1;
  std::string path_;
};

}  // namespace serial
}  // namespace omni
