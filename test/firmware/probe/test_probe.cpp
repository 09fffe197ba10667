// `omni probe` against `omni mcu-emulator` (healthy link) and against the
// three failures it must name: no device, no answer, wrong protocol version.
// (test/firmware/qemu runs it against the real firmware in QEMU.)
#include <gtest/gtest.h>

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <vector>

#include "omni_test/json.hpp"
#include "omni_test/process.hpp"
#include "omni_test/pty_process.hpp"

namespace {

using omni_test::jsonNumber;

/// `omni probe ARGS`: its output (stdout and stderr), its exit code in `exit_code`.
std::string run(const std::string& args, int& exit_code) {
  omni_test::CommandResult r = omni_test::run(std::string(OMNI_CLI_PATH) + " probe " + args);
  exit_code = r.exit_code;
  return r.output;
}

/// `omni mcu-emulator ARGS` as a child; its first stdout line is the pty.
omni_test::PtyProcess emulator(const std::vector<std::string>& args) {
  std::vector<std::string> argv{OMNI_CLI_PATH, "mcu-emulator"};
  argv.insert(argv.end(), args.begin(), args.end());
  return omni_test::PtyProcess(argv, "omni mcu-emulator");
}

}  // namespace

TEST(OmniProbe, AHealthyLinkReportsEveryFieldAndExitsZero) {
  const omni_test::PtyProcess emu = emulator({"--period-ms", "10", "--watchdog-ms", "500"});
  int rc = -1;
  const std::string json = run("--json --seconds 2 --port " + emu.pty(), rc);
  ASSERT_EQ(rc, 0) << json;
  for (const char* key :
       {"protocol_version", "boot_id", "telemetry_hz", "heartbeat_rtt_ms_p50",
        "heartbeat_rtt_ms_p99", "watchdog_ms", "frames_ok", "crc_errors", "frames_lost"}) {
    EXPECT_FALSE(std::isnan(jsonNumber(json, key))) << key << " missing in " << json;
  }
  EXPECT_NE(json.find("\"firmware_version\": \""), std::string::npos) << json;
  EXPECT_EQ(json.rfind("{\"version\": \"", 0), 0U) << json;  // the build's version first
  EXPECT_EQ(jsonNumber(json, "protocol_version"), 1);
  EXPECT_EQ(jsonNumber(json, "watchdog_ms"), 500);
  EXPECT_NEAR(jsonNumber(json, "telemetry_hz"), 100.0, 2.0)
      << json;  // on the MCU's (emulated) clock
  EXPECT_EQ(jsonNumber(json, "crc_errors"), 0);
  // Health and the MCU's own view: no fault, nothing lost; WATCHDOG_STOP only
  // (the probe sends no set point, so the MCU's watchdog holds the wheels).
  EXPECT_NE(json.find("\"healthy\": true, \"problems\": []"), std::string::npos) << json;
  EXPECT_NE(json.find("\"faults\": []"), std::string::npos) << json;
  EXPECT_NE(json.find("\"flags\": [\"WATCHDOG_STOP\"]"), std::string::npos) << json;
  EXPECT_EQ(jsonNumber(json, "fault_word"), 0) << json;
  EXPECT_EQ(jsonNumber(json, "samples_lost"), 0) << json;
  EXPECT_EQ(jsonNumber(json, "telemetry_loss"), 0) << json;
  for (const char* key :
       {"rx_frames_ok", "rx_crc_errors", "rx_framing_errors", "watchdog_trips", "tx_overflows"})
    EXPECT_FALSE(std::isnan(jsonNumber(json, key))) << key << " missing in " << json;
  EXPECT_EQ(jsonNumber(json, "rx_crc_errors"), 0) << json;
  // The text report names the MCU's counters too.
  const std::string text = run("--seconds 1 --port " + emu.pty(), rc);
  EXPECT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("healthy"), std::string::npos) << text;
  EXPECT_NE(text.find("rx_crc_errors"), std::string::npos) << text;
  EXPECT_NE(text.find("  omni version       "), std::string::npos) << text;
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
  const omni_test::PtyProcess emu = emulator({});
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

// A fault the microcontroller reports makes the link unhealthy (exit 7),
// named in the JSON and on stderr; so does a board fault that only warns.
TEST(OmniProbe, AMissingImuIsExitSevenNamingIt) {
  const omni_test::PtyProcess emu = emulator({"--no-imu"});
  int rc = -1;
  const std::string json = run("--json --seconds 1 --port " + emu.pty(), rc);
  EXPECT_EQ(rc, 7) << json;
  EXPECT_NE(json.find("\"healthy\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"faults\": [\"imu_missing\"]"), std::string::npos) << json;
  EXPECT_EQ(jsonNumber(json, "fault_word"), 64) << json;
  EXPECT_NE(json.find("\"PLANT_FAULT\""), std::string::npos) << json;
  EXPECT_NE(json.find("no IMU (MPU-9250 did not answer)"), std::string::npos) << json;
  const omni_test::PtyProcess emu2 =
      emulator({"--board-faults", "129"});  // hse_timeout, iwdg_reset
  const std::string out = run("--json --seconds 1 --port " + emu2.pty(), rc);
  EXPECT_EQ(rc, 7) << out;
  EXPECT_NE(out.find("\"faults\": [\"hse_timeout\", \"iwdg_reset\"]"), std::string::npos) << out;
}

// 1 % of the MCU's bytes dropped loses about 1 - 0.99^64 = 47 % of the
// 64-byte telemetry frames: far above the 5 % a healthy link may lose.
TEST(OmniProbe, LosingMoreThanFivePercentOfTelemetryIsExitSeven) {
  const omni_test::PtyProcess emu = emulator({"--drop", "0.01", "--fault-dir", "tx"});
  int rc = -1;
  const std::string json = run("--json --seconds 2 --port " + emu.pty(), rc);
  EXPECT_EQ(rc, 7) << json;
  EXPECT_GT(jsonNumber(json, "telemetry_loss"), 0.2) << json;
  EXPECT_LT(jsonNumber(json, "telemetry_loss"), 0.8) << json;
  EXPECT_NE(json.find("of the telemetry lost"), std::string::npos) << json;
  EXPECT_NE(json.find("\"faults\": []"), std::string::npos) << json;
}

TEST(OmniProbe, AFailurePrintsJsonToo) {
  int rc = -1;
  const std::string out = run("--json --port /dev/omni-probe-test-no-such-port", rc);
  EXPECT_EQ(rc, 4) << out;
  EXPECT_NE(out.find("\"healthy\": false, \"exit_code\": 4, \"error\": \"no device"),
            std::string::npos)
      << out;
}
