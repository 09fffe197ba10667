// omni_serial_bench: telemetry rate and loss at a telemetry period and line
// rate, heartbeat round trip and set-point-to-applied latency through a pty
// against omni_mcu_emulator (real time, --speed 1).
//   omni_serial_bench [PERIOD_MS=10] [BAUD=115200] [SECONDS=5]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "omni_protocol/protocol.hpp"
#include "omni_serial/serial_robot.hpp"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int period_ms = argc > 1 ? static_cast<int>(std::strtol(argv[1], nullptr, 10)) : 10;
  const int baud = argc > 2 ? static_cast<int>(std::strtol(argv[2], nullptr, 10)) : 115200;
  const double seconds = argc > 3 ? std::strtod(argv[3], nullptr) : 5.0;
  int out[2];
  if (pipe(out) != 0) return 1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], 1);
    close(out[0]);
    const std::string p = std::to_string(period_ms), b = std::to_string(baud);
    execl(OMNI_MCU_EMULATOR_PATH, OMNI_MCU_EMULATOR_PATH, "--period-ms", p.c_str(), "--baud",
          b.c_str(), "--noise", "ideal", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  std::string path;
  char c;
  while (read(out[0], &c, 1) == 1 && c != '\n') path += c;
  int rc = 0;
  {
    omni::serial::SerialOptions o;
    o.port = path;
    o.baud = 115200;  // the pty ignores it; the emulator paces the line
    omni::serial::SerialRobot robot(o);
    omni::SensorSample s;
    std::map<std::uint16_t, Clock::time_point> sent;
    std::vector<double> lat;
    std::uint16_t last_applied = robot.lastAppliedSetpointSeq();
    const auto t0 = Clock::now();
    std::uint64_t n = 0;
    int k = 0;
    while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
      if (!robot.waitForSample(s, 1.0)) continue;
      ++n;
      const auto now = Clock::now();
      const std::uint16_t applied = robot.lastAppliedSetpointSeq();
      if (applied != last_applied) {
        auto it = sent.find(applied);
        if (it != sent.end())
          lat.push_back(std::chrono::duration<double, std::milli>(now - it->second).count());
        last_applied = applied;
      }
      const double v = (++k % 2) ? 1.0 : -1.0;
      robot.setWheelSpeeds({v, v, v, v});
      sent[robot.lastSetpointSeq()] = Clock::now();
      if (sent.size() > 1000) sent.erase(sent.begin());
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto st = robot.stats();
    std::sort(lat.begin(), lat.end());
    auto pct = [&](double p) {
      return lat.empty() ? 0.0 : lat[static_cast<std::size_t>(p * (lat.size() - 1))];
    };
    const double frame =
        static_cast<double>(omni::protocol::wireSize(0x42)) + 1;  // + leading delimiter
    std::printf(
        "period %d ms, baud %d: %.1f samples/s over %.1f s (nominal %.1f), lost %lu, frames lost "
        "%lu, "
        "parser drops %lu, MCU tx overflows %u\n",
        period_ms, baud, n / wall, wall, 1000.0 / period_ms,
        static_cast<unsigned long>(st.samples_lost), static_cast<unsigned long>(st.frames_lost),
        static_cast<unsigned long>(st.parser.dropped()),
        st.have_mcu_status ? st.mcu_status.tx_overflows : 0u);
    std::printf("  line load (telemetry only): %.0f B/s of %.0f B/s (%.0f%%)\n",
                frame * 1000.0 / period_ms, baud / 10.0,
                baud > 0 ? 100.0 * (frame * 1000.0 / period_ms) / (baud / 10.0) : 0.0);
    std::printf("  heartbeat RTT: min %.2f mean %.2f max %.2f ms (%lu)\n", 1e3 * st.rtt_min_s,
                1e3 * st.rtt_mean_s, 1e3 * st.rtt_max_s, static_cast<unsigned long>(st.rtt_count));
    std::printf(
        "  set point written -> applied -> telemetry back: p50 %.2f p90 %.2f p99 %.2f max %.2f ms "
        "(%zu)\n",
        pct(0.5), pct(0.9), pct(0.99), pct(1.0), lat.size());
    rc = st.samples_lost == 0 ? 0 : 3;
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  return rc;
}
