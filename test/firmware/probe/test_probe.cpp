// `omni probe` against `omni mcu-emulator` (healthy link) and against the
// three failures it must name: no device, no answer, wrong protocol version.
// (test/firmware/qemu runs it against the real firmware in QEMU.)
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace {

std::string run(const std::string& args, int& exit_code) {
  std::string out;
  FILE* p = popen((std::string(OMNI_CLI_PATH) + " probe " + args + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int st = pclose(p);
  exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

double jsonNumber(const std::string& json, const std::string& key) {
  const auto k = json.find("\"" + key + "\":");
  if (k == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + k + key.size() + 3, nullptr);
}

/// `omni mcu-emulator ARGS` as a child; its first stdout line is the pty.
class Emulator {
 public:
  explicit Emulator(const std::string& extra) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      const std::string cmd = std::string("exec '") + OMNI_CLI_PATH + "' mcu-emulator " + extra;
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    fd_ = out[0];
    std::string line;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (line.find('\n') == std::string::npos && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 200) <= 0) continue;
      char c[256];
      const ssize_t n = read(fd_, c, sizeof c);
      if (n <= 0) break;
      line.append(c, static_cast<std::size_t>(n));
    }
    if (line.find('\n') == std::string::npos) throw std::runtime_error("emulator printed no pty");
    pty_ = line.substr(0, line.find('\n'));
  }
  ~Emulator() {
    kill(pid_, SIGTERM);
    int st = 0;
    waitpid(pid_, &st, 0);
    close(fd_);
  }
  const std::string& pty() const { return pty_; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string pty_;
};

}  // namespace

TEST(OmniProbe, AHealthyLinkReportsEveryFieldAndExitsZero) {
  Emulator emu("--period-ms 10 --watchdog-ms 500");
  int rc = -1;
  const std::string json = run("--json --seconds 2 --port " + emu.pty(), rc);
  ASSERT_EQ(rc, 0) << json;
  for (const char* key :
       {"protocol_version", "boot_id", "telemetry_hz", "heartbeat_rtt_ms_p50",
        "heartbeat_rtt_ms_p99", "watchdog_ms", "frames_ok", "crc_errors", "frames_lost"}) {
    EXPECT_FALSE(std::isnan(jsonNumber(json, key))) << key << " missing in " << json;
  }
  EXPECT_NE(json.find("\"firmware_version\": \""), std::string::npos) << json;
  EXPECT_EQ(jsonNumber(json, "protocol_version"), 1);
  EXPECT_EQ(jsonNumber(json, "watchdog_ms"), 500);
  EXPECT_NEAR(jsonNumber(json, "telemetry_hz"), 100.0, 2.0)
      << json;  // on the MCU's (emulated) clock
  EXPECT_EQ(jsonNumber(json, "crc_errors"), 0);
  // The text report names the MCU's counters too.
  const std::string text = run("--seconds 1 --port " + emu.pty(), rc);
  EXPECT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("healthy"), std::string::npos) << text;
  EXPECT_NE(text.find("rx_crc_errors"), std::string::npos) << text;
  EXPECT_NE(text.find("watchdog           500 ms"), std::string::npos) << text;
}

TEST(OmniProbe, NoDeviceIsExitFourWithThePortInTheMessage) {
  int rc = -1;
  const std::string out = run("--port /dev/omni-probe-test-no-such-port", rc);
  EXPECT_EQ(rc, 4) << out;
  EXPECT_NE(out.find("no device"), std::string::npos) << out;
  EXPECT_NE(out.find("/dev/omni-probe-test-no-such-port"), std::string::npos) << out;
}

TEST(OmniProbe, ASilentDeviceIsExitFiveNoAnswer) {
  // A pty nobody answers on: we hold the master end and never write.
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string slave = ptsname(master);
  int rc = -1;
  const std::string out = run("--port " + slave, rc);
  close(master);
  EXPECT_EQ(rc, 5) << out;
  EXPECT_NE(out.find("no answer"), std::string::npos) << out;
}

TEST(OmniProbe, AVersionTheMcuRefusesIsExitSix) {
  Emulator emu("");
  int rc = -1;
  const std::string out = run("--hello-version 2 --seconds 0.5 --port " + emu.pty(), rc);
  EXPECT_EQ(rc, 6) << out;
  EXPECT_NE(out.find("version"), std::string::npos) << out;
}

TEST(OmniProbe, BadOptionsAreUsageErrors) {
  int rc = -1;
  run("", rc);
  EXPECT_EQ(rc, 2);
  run("--port /dev/null --baud 12345", rc);
  EXPECT_EQ(rc, 2);
  run("--port /dev/null --seconds 0", rc);
  EXPECT_EQ(rc, 2);
}
