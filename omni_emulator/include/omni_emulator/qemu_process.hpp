/// @file qemu_process.hpp
/// @brief qemu-system-arm booting a firmware image on the netduinoplus2
///        (STM32F405) with USART1 and USART2 on pseudo-terminals, started
///        from an argument vector (fork/exec, no shell), with the arguments
///        of firmware/run_qemu.sh: -icount shift=0 and the boot-entropy word
///        the firmware reads at 0x2001FFF0 (stm32/boot_id.hpp).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace omni {
namespace sim {

class QemuProcess {
 public:
  /// Starts QEMU on `elf` and waits (up to 30 s) for both pty paths. Throws
  /// std::runtime_error naming what failed (no image, no qemu-system-arm, no
  /// pty reported). QEMU's own messages go to this process's stderr.
  QemuProcess(const std::string& elf, std::uint32_t entropy);
  /// Stops QEMU (SIGTERM, then waits).
  ~QemuProcess();
  QemuProcess(const QemuProcess&) = delete;
  QemuProcess& operator=(const QemuProcess&) = delete;

  /// The argument vector QEMU is started with (argv[0] "qemu-system-arm").
  static std::vector<std::string> argv(const std::string& elf, std::uint32_t entropy);

  const std::string& hostPty() const { return host_pty_; }    ///< USART1 (serial0)
  const std::string& plantPty() const { return plant_pty_; }  ///< USART2 (serial1)
  /// True while QEMU runs (reaps it once it has exited).
  bool running();
  void stop();

 private:
  void takePty(const std::string& line);

  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string host_pty_, plant_pty_;
};

}  // namespace sim
}  // namespace omni
