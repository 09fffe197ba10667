// `omni run` under SIGINT / SIGTERM, on both backends: the wheels are
// stopped through the drive supervisor, the outputs are written, and the exit
// code is 128 + the signal (130, 143). Each run drives a route that takes
// minutes, so the signal always arrives mid-route.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "omni_test/process.hpp"
#include "omni_test/pty_process.hpp"
#include "omni_test/temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using omni_test::readAll;
using omni_test::TempDir;

/// A child process started with an argument vector (no shell); its stdout
/// and stderr go to `log`.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& log) {
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      setenv("OMNI_ROBOT_CONFIG_DIR", OMNI_TEST_CONFIG_DIR, 1);
      FILE* f = std::fopen(log.c_str(), "w");
      if (f != nullptr) {
        dup2(fileno(f), STDERR_FILENO);
        dup2(fileno(f), STDOUT_FILENO);
      }
      omni_test::execArgv(args);
    }
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  void signal(int sig) const { kill(pid_, sig); }
  /// Exit code (128 + N if killed by signal N is NOT folded in: -N), or
  /// -1000 on timeout.
  int wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1000;
  }

 private:
  pid_t pid_ = -1;
};

/// A zig-zag of 30 legs of 60 cm at 1 cm/s: 30 minutes of robot time (more
/// than 6 s of wall time even for an unpaced simulator at 300x real time).
std::string writeLongRoute(const TempDir& dir) {
  std::string file = dir.file("long.yaml");
  std::ofstream f(file);
  f << "name: long-zigzag\nunits: cm\nmode: trajectory\nmax_speed: 1\nstart: {x: 0, y: 0, heading: "
       "0}\n"
       "waypoints:\n";
  for (int i = 0; i < 30; ++i) f << "  - {x: " << (i % 2 == 0 ? 60 : 0) << ", y: 0}\n";
  return file;
}

/// The set point columns (setpoint1..4_rad_s) of the CSV's last and
/// second-to-last rows.
bool lastSetpoints(const fs::path& csv, std::vector<double>& last, std::vector<double>& before) {
  std::ifstream f(csv);
  std::string header, line, prev, cur;
  while (std::getline(f, header) && !header.empty() && header[0] == '#') {
  }
  if (header.empty()) return false;
  std::vector<std::string> names;
  {
    std::stringstream h(header);
    std::string n;
    while (std::getline(h, n, ',')) names.push_back(n);
  }
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    prev = cur;
    cur = line;
  }
  auto pick = [&](const std::string& row, std::vector<double>& out) {
    std::vector<std::string> cells;
    std::stringstream r(row);
    std::string c;
    while (std::getline(r, c, ',')) cells.push_back(c);
    out.clear();
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i)
      if (names[i].rfind("setpoint", 0) == 0) out.push_back(std::stod(cells[i]));
  };
  if (prev.empty()) return false;
  pick(cur, last);
  pick(prev, before);
  return last.size() == 4 && before.size() == 4;
}

}  // namespace

TEST(RunSignals, SigintMidRouteOnTheSimulatorStopsTheWheelsWritesOutputsAndExits130) {
  TempDir dir;
  const std::string route = writeLongRoute(dir);
  const fs::path out = dir.file("out");
  Child run({OMNI_CLI_EXE, "run", route, "--noise", "ideal", "--out", out.string()},
            dir.file("log"));
  std::this_thread::sleep_for(
      std::chrono::milliseconds(2500));  // calibrated and driving (unpaced simulator)
  run.signal(SIGINT);
  const int rc = run.wait(60.0);
  const std::string log = readAll(dir.file("log"));
  EXPECT_EQ(rc, 130) << log;
  EXPECT_NE(log.find("stopped by signal 2"), std::string::npos) << log;
  std::vector<fs::path> csvs;
  if (fs::exists(out))
    for (const auto& e : fs::directory_iterator(out))
      if (e.path().extension() == ".csv") csvs.push_back(e.path());
  ASSERT_EQ(csvs.size(), 1u) << log;
  std::vector<double> last, before;
  ASSERT_TRUE(lastSetpoints(csvs[0], last, before)) << readAll(csvs[0].string()).substr(0, 400);
  for (double w : last) EXPECT_EQ(w, 0.0);  // the last set points sent: zero
  double moving = 0.0;
  for (double w : before) moving = std::max(moving, std::abs(w));
  EXPECT_GT(moving, 0.1);                               // it was cut mid-route, while driving
  EXPECT_NE(log.find("NO"), std::string::npos) << log;  // a cut run is not "reached"
}

// With --jobs 2 both trials drive at once, on two threads: one SIGINT stops
// both (each ends on zero set points) and no third trial starts.
TEST(RunSignals, SigintStopsEveryThreadsRunAndStartsNoOther) {
  TempDir dir;
  const std::string route = writeLongRoute(dir);
  const fs::path out = dir.file("out");
  Child run({OMNI_CLI_EXE, "run", route, "--noise", "ideal", "--trials", "3", "--jobs", "2",
             "--quiet", "--out", out.string()},
            dir.file("log"));
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // both driving
  run.signal(SIGINT);
  const int rc = run.wait(60.0);
  const std::string log = readAll(dir.file("log"));
  EXPECT_EQ(rc, 130) << log;
  EXPECT_NE(log.find("stopped by signal 2"), std::string::npos) << log;
  for (const char* seed : {"1", "2"}) {
    const fs::path csv = out / ("long-zigzag-seed" + std::string(seed) + ".csv");
    std::vector<double> last, before;
    ASSERT_TRUE(lastSetpoints(csv, last, before)) << csv << "\n" << log;
    for (double w : last) EXPECT_EQ(w, 0.0) << csv;
    double moving = 0.0;
    for (double w : before) moving = std::max(moving, std::abs(w));
    EXPECT_GT(moving, 0.1) << csv;  // cut mid-route, while driving
  }
  EXPECT_FALSE(fs::exists(out / "long-zigzag-seed3.csv")) << log;
}

TEST(RunSignals, SigtermMidRouteOnTheSerialBackendLeavesTheRobotStillAndExits143) {
  TempDir dir;
  const std::string route = writeLongRoute(dir);
  const std::string truth = dir.file("truth.txt");
  setenv("OMNI_ROBOT_CONFIG_DIR", OMNI_TEST_CONFIG_DIR, 1);  // the emulator's robot
  omni_test::PtyProcess emu({OMNI_CLI_EXE, "mcu-emulator", "--truth-out", truth},
                            "omni mcu-emulator", 20.0);
  const std::string pty = emu.pty();
  ASSERT_FALSE(pty.empty());
  Child run({OMNI_CLI_EXE, "run", route, "--backend", "serial", "--port", pty}, dir.file("log"));
  std::this_thread::sleep_for(
      std::chrono::milliseconds(3500));  // 2 s calibration, then driving in real time
  run.signal(SIGTERM);
  const int rc = run.wait(20.0);
  EXPECT_EQ(rc, 143) << readAll(dir.file("log"));
  // Give the MCU watchdog (500 ms) time to trip if the host had left the
  // wheels turning; it must not have: the host's last set points were zero.
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  emu.stop(SIGTERM);
  std::ifstream f(truth);
  std::string line, last_t, final_f;
  double max_speed_before = 0.0;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    char kind = 0;
    double t, x, y, yaw, vx, vy, wz;
    is >> kind >> t >> x >> y >> yaw >> vx >> vy >> wz;
    if (kind == 'T') max_speed_before = std::max(max_speed_before, std::hypot(vx, vy));
    if (kind == 'F') final_f = line;
  }
  ASSERT_FALSE(final_f.empty()) << readAll(truth);
  std::istringstream is(final_f);
  char kind = 0;
  double t, x, y, yaw, vx, vy, wz;
  unsigned trips = 99;
  is >> kind >> t >> x >> y >> yaw >> vx >> vy >> wz >> trips;
  EXPECT_GT(max_speed_before, 0.005);              // it was driving
  EXPECT_LT(std::hypot(vx, vy), 1e-3) << final_f;  // and is now still
  EXPECT_EQ(trips, 0u) << final_f;                 // stopped by the host, not by the MCU watchdog
}
