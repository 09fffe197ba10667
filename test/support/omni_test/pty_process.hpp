// Test helper: a child process whose first line on stdout is the path of the
// pseudo-terminal it serves (omni_mcu_emulator, `omni mcu-emulator`,
// firmware/run_qemu.sh). Started from an argument vector (no shell), in its
// own process group so that a script and what it started stop together.
#pragma once

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "omni_test/process.hpp"

namespace omni_test {

class PtyProcess {
 public:
  /// Runs `argv` (argv[0] a path) and waits up to `timeout_s` for the pty
  /// line; `what` names the program in the exceptions.
  PtyProcess(const std::vector<std::string>& argv, const std::string& what,
             double timeout_s = 30.0) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      setpgid(0, 0);
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      execArgv(argv);
    }
    close(out[1]);
    out_fd_ = out[0];
    pty_ = firstLine(what, timeout_s);
  }
  ~PtyProcess() { stop(); }
  PtyProcess(const PtyProcess&) = delete;
  PtyProcess& operator=(const PtyProcess&) = delete;

  const std::string& pty() const { return pty_; }

  /// Sends `signal` (SIGTERM by default) to the process group and waits;
  /// returns the exit code (-1 if killed by a signal).
  int stop(int signal = SIGTERM) {
    if (pid_ <= 0) return status_;
    kill(-pid_, signal);
    int st = 0;
    waitpid(pid_, &st, 0);
    pid_ = -1;
    close(out_fd_);
    out_fd_ = -1;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return status_;
  }

 private:
  std::string firstLine(const std::string& what, double timeout_s) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::string line;
    while (line.find('\n') == std::string::npos) {
      pollfd p{out_fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0 || poll(&p, 1, static_cast<int>(left)) <= 0) {
        stop(SIGKILL);
        throw std::runtime_error(what + ": no pty path");
      }
      char c[256];
      const ssize_t n = read(out_fd_, c, sizeof c);
      if (n <= 0) {
        stop(SIGKILL);
        throw std::runtime_error(what + " exited before printing its pty path");
      }
      line.append(c, static_cast<std::size_t>(n));
    }
    return line.substr(0, line.find('\n'));
  }

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int status_ = -1;
  std::string pty_;
};

}  // namespace omni_test
