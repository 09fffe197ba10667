// SerialPort, the host's one serial port, on a pseudo-terminal: raw bytes
// both ways with time-outs, the exclusive lock, and errors that name the
// device and the errno text.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>

#include "omni_serial/serial_port.hpp"

using omni::serial::SerialPort;
using omni::serial::SerialPortError;

namespace {

/// A pty whose master end the test holds; the slave is the "device".
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0) slave = ptsname(master);
  }
  ~Pty() {
    if (master >= 0) close(master);
  }
};

std::string errorOf(const std::string& path, int baud) {
  try {
    SerialPort p;
    p.open(path, baud);
  } catch (const SerialPortError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SerialPort, BytesGoBothWaysRawAndReadsTimeOut) {
  Pty pty;
  ASSERT_FALSE(pty.slave.empty());
  SerialPort port;
  port.open(pty.slave, 115200);
  ASSERT_TRUE(port.isOpen());
  EXPECT_EQ(port.path(), pty.slave);
  // Raw: a 0x00, a newline and a ^C arrive as they are.
  const std::uint8_t out[] = {0x00, '\n', 0x03, 0xFF};
  EXPECT_EQ(port.write(out, sizeof out, 0.1), sizeof out);
  std::uint8_t got[8] = {0};
  ASSERT_EQ(read(pty.master, got, sizeof got), static_cast<ssize_t>(sizeof out));
  EXPECT_EQ(std::memcmp(got, out, sizeof out), 0);
  ASSERT_EQ(write(pty.master, "\r\n\x11", 3), 3);
  std::uint8_t in[8] = {0};
  EXPECT_EQ(port.read(in, sizeof in, 1.0), 3u);
  EXPECT_EQ(in[0], '\r');
  EXPECT_EQ(in[2], 0x11);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port.read(in, sizeof in, 0.05), 0u);  // nothing: the time-out
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(45));
  EXPECT_EQ(port.read(in, sizeof in, 0.0), 0u);
}

TEST(SerialPort, ASecondUserIsRefused) {
  Pty pty;
  SerialPort first;
  first.open(pty.slave, 115200);
  const std::string e = errorOf(pty.slave, 115200);
  EXPECT_NE(e.find(pty.slave), std::string::npos) << e;
  EXPECT_NE(e.find("in use by another process"), std::string::npos) << e;
  first.close();
  EXPECT_EQ(errorOf(pty.slave, 115200), "");  // free again
}

TEST(SerialPort, ErrorsNameTheDeviceAndTheReason) {
  std::string e = errorOf("/nonexistent/ttyOMNI", 115200);
  EXPECT_NE(e.find("/nonexistent/ttyOMNI"), std::string::npos) << e;
  EXPECT_NE(e.find(std::strerror(ENOENT)), std::string::npos) << e;
  e = errorOf("/dev/null", 115200);
  EXPECT_NE(e.find("/dev/null: not a terminal device"), std::string::npos) << e;
  Pty pty;
  e = errorOf(pty.slave, 12345);
  EXPECT_NE(e.find("baud 12345 is not a standard rate"), std::string::npos) << e;
}

TEST(SerialPort, AHangUpIsAnErrorNamingTheDevice) {
  auto* pty = new Pty;
  SerialPort port;
  port.open(pty->slave, 115200);
  const std::string slave = pty->slave;
  delete pty;  // the other end goes away
  std::uint8_t buf[4];
  try {
    port.read(buf, sizeof buf, 0.5);
    FAIL() << "expected a SerialPortError";
  } catch (const SerialPortError& e) {
    EXPECT_NE(std::string(e.what()).find(slave), std::string::npos) << e.what();
    EXPECT_FALSE(e.reason().empty());
  }
}
