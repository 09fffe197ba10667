/// @file emulator_process.hpp
/// @brief Test helper: runs omni_mcu_emulator as a child process, reads the
///        pty path from its stdout, stops it with SIGTERM, reads its truth file.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace omni_serial_test {

/// A line of the emulator's --truth-out file.
struct TruthLine {
  char kind = 0;
  double t = 0, x = 0, y = 0, yaw = 0, vx = 0, vy = 0, wz = 0;
  unsigned watchdog_trips = 0;
  unsigned long setpoints_rx = 0;
  unsigned resets = 0;
};

inline std::vector<TruthLine> readTruth(const std::string& file) {
  std::vector<TruthLine> out;
  std::ifstream f(file);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    TruthLine t;
    is >> t.kind >> t.t >> t.x >> t.y >> t.yaw >> t.vx >> t.vy >> t.wz >> t.watchdog_trips >>
        t.setpoints_rx >> t.resets;
    if (is) out.push_back(t);
  }
  return out;
}

/// A temporary directory, removed with its files.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/omni_serial_test_XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() { [[maybe_unused]] int r = std::system(("rm -rf '" + path + "'").c_str()); }
  std::string file(const std::string& name) const { return path + "/" + name; }
};

class EmulatorProcess {
 public:
  /// Starts the emulator with `args`; waits (up to 20 s) for the pty path.
  explicit EmulatorProcess(const std::vector<std::string>& args) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      std::vector<char*> argv;
      static std::string prog = OMNI_MCU_EMULATOR_PATH;
      argv.push_back(const_cast<char*>(prog.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(prog.c_str(), argv.data());
      _exit(127);
    }
    close(out[1]);
    out_fd_ = out[0];
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    std::string line;
    while (line.find('\n') == std::string::npos) {
      pollfd p{out_fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0 || poll(&p, 1, static_cast<int>(left)) <= 0)
        throw std::runtime_error("emulator: no pty path");
      char c[256];
      const ssize_t n = read(out_fd_, c, sizeof c);
      if (n <= 0) throw std::runtime_error("emulator exited before printing its pty path");
      line.append(c, static_cast<std::size_t>(n));
    }
    pty_ = line.substr(0, line.find('\n'));
  }
  ~EmulatorProcess() { stop(); }

  const std::string& pty() const { return pty_; }

  /// Sends `signal` (SIGTERM by default) and waits; returns the exit status
  /// (or -1 if killed).
  int stop(int signal = SIGTERM) {
    if (pid_ <= 0) return status_;
    kill(pid_, signal);
    int st = 0;
    waitpid(pid_, &st, 0);
    pid_ = -1;
    close(out_fd_);
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return status_;
  }

  /// Runs the emulator binary to completion with `args` and returns its exit
  /// code; its stderr goes to `err` if given.
  static int runToExit(const std::vector<std::string>& args, std::string* err = nullptr) {
    std::string cmd = std::string(OMNI_MCU_EMULATOR_PATH);
    for (const auto& a : args) cmd += " '" + a + "'";
    cmd += " 2>&1 >/dev/null";
    std::FILE* p = popen(cmd.c_str(), "r");
    if (!p) return -1;
    char buf[512];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0)
      if (err) err->append(buf, n);
    const int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  int status_ = -1;
  std::string pty_;
};

}  // namespace omni_serial_test
