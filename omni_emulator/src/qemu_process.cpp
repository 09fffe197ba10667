#include "omni_emulator/qemu_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace omni {
namespace sim {

std::vector<std::string> QemuProcess::argv(const std::string& elf, std::uint32_t entropy) {
  return {
      "qemu-system-arm", "-M",
      "netduinoplus2",   "-nographic",
      "-monitor",        "none",
      "-serial",         "pty",
      "-serial",         "pty",
      "-icount",         "shift=0",
      "-kernel",         elf,
      "-device",         "loader,addr=0x2001FFF0,data=" + std::to_string(entropy) + ",data-len=4"};
}

void QemuProcess::takePty(const std::string& line) {
  const std::string to = "redirected to ", label = " (label serial";
  const std::size_t a = line.find(to), b = line.find(label);
  if (a == std::string::npos || b == std::string::npos || b + label.size() >= line.size()) {
    std::fprintf(stderr, "%s\n", line.c_str());  // QEMU's other messages
    return;
  }
  const std::string path = line.substr(a + to.size(), b - a - to.size());
  const char which = line[b + label.size()];
  if (which == '0') host_pty_ = path;
  if (which == '1') plant_pty_ = path;
}

QemuProcess::QemuProcess(const std::string& elf, std::uint32_t entropy) {
  if (access(elf.c_str(), R_OK) != 0)
    throw std::runtime_error("--firmware " + elf + ": no such image (make firmware builds it)");
  const std::vector<std::string> args = argv(elf, entropy);
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("--firmware: pipe failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("--firmware: fork failed");
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // no QEMU left behind if the emulator is killed
    dup2(out[1], STDOUT_FILENO);
    std::vector<char*> a;
    a.reserve(args.size() + 1);
    for (const auto& s : args) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execvp(a[0], a.data());
    std::fprintf(
        stderr,
        "omni mcu-emulator: cannot run qemu-system-arm (apt-get install qemu-system-arm)\n");
    _exit(127);
  }
  close(out[1]);
  out_fd_ = out[0];
  // "char device redirected to /dev/pts/N (label serialK)", one per -serial
  // (no std::regex: GCC's <regex> warns under the sanitizers).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::string text;
  while (host_pty_.empty() || plant_pty_.empty()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    pollfd p{out_fd_, POLLIN, 0};
    char buf[256];
    const ssize_t n =
        left > 0 && poll(&p, 1, static_cast<int>(left)) > 0 ? read(out_fd_, buf, sizeof buf) : 0;
    if (n <= 0) {
      stop();
      throw std::runtime_error("--firmware: qemu-system-arm reported no pty for USART1/USART2");
    }
    text.append(buf, static_cast<std::size_t>(n));
    for (std::size_t eol; (eol = text.find('\n')) != std::string::npos; text.erase(0, eol + 1))
      takePty(text.substr(0, eol));
  }
}

QemuProcess::~QemuProcess() { stop(); }

bool QemuProcess::running() {
  if (pid_ <= 0) return false;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) pid_ = -1;
  return pid_ > 0;
}

void QemuProcess::stop() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    int st = 0;
    waitpid(pid_, &st, 0);
    pid_ = -1;
  }
  if (out_fd_ >= 0) close(out_fd_);
  out_fd_ = -1;
}

}  // namespace sim
}  // namespace omni
