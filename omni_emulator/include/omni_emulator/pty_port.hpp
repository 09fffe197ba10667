/// @file pty_port.hpp
/// @brief The emulated microcontroller's end of the serial line: a
///        pseudo-terminal whose slave side is the "device" a host opens (raw
///        mode before any host does, through the serial port's setRawMode),
///        optionally behind a symlink that follows the current pty across an
///        emulated unplug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

namespace omni {
namespace sim {

class PtyPort {
 public:
  /// `link`: symlink kept pointing at the current pty ("" = none).
  explicit PtyPort(std::string link) : link_(std::move(link)) {}
  ~PtyPort() { close(); }
  PtyPort(const PtyPort&) = delete;
  PtyPort& operator=(const PtyPort&) = delete;

  /// Creates a new pty (and points the link at it). Throws std::runtime_error
  /// naming what failed and the errno text.
  void open();
  /// Closes the pty and removes the link: to a host the device disappears.
  void close();
  bool isOpen() const { return master_ >= 0; }
  /// The slave's path (/dev/pts/N), what a host opens.
  const std::string& path() const { return path_; }
  const std::string& link() const { return link_; }
  /// The master side (non-blocking), for the line's writes and a ppoll().
  int masterFd() const { return master_; }
  /// What the host has written: up to `size` bytes, 0 when there is none.
  std::size_t read(std::uint8_t* data, std::size_t size);

 private:
  std::string link_;
  std::string path_;
  int master_ = -1, slave_ = -1;
};

}  // namespace sim
}  // namespace omni
