#include "omni_emulator/pty_port.hpp"

#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "omni_serial/serial_port.hpp"

namespace omni {
namespace sim {

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("mcu-emulator: " + what + ": " + std::strerror(errno));
}

}  // namespace

void PtyPort::open() {
  close();
  char name[128] = {0};
  if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) fail("openpty");
  // No echo, no line discipline, before any host opens it (a pty has no line rate).
  if (!serial::setRawMode(slave_, 0)) fail(std::string("raw mode on ") + name);
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  fcntl(master_, F_SETFD, FD_CLOEXEC);
  fcntl(slave_, F_SETFD, FD_CLOEXEC);
  path_ = name;
  if (!link_.empty()) {
    const std::string tmp = link_ + ".tmp";
    ::unlink(tmp.c_str());
    if (::symlink(name, tmp.c_str()) != 0 || ::rename(tmp.c_str(), link_.c_str()) != 0)
      fail("cannot create --link " + link_);
  }
}

void PtyPort::close() {
  if (!link_.empty()) ::unlink(link_.c_str());
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
}

std::size_t PtyPort::read(std::uint8_t* data, std::size_t size) {
  if (master_ < 0) return 0;
  const ssize_t n = ::read(master_, data, size);
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

}  // namespace sim
}  // namespace omni
