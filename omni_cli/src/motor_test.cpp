// `omni motor-test`: the paper's Table II on the simulated motors.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "omni_cli/report.hpp"
#include "omni_config/args.hpp"
#include "omni_config/help_text.hpp"
#include "omni_core/units.hpp"
#include "omni_sim/sim_robot.hpp"
#include "options.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kMotorTestUsage =
    "usage: omni motor-test [--json] [--noise P] [--seed N] [--runs 10] [--samples 100]\n\n"
    "The paper's Table II in the simulator: all four motors at set points 110, 120, ...,\n"
    "200 rpm (the robot spins in place), after 1 s of settling the mean of SAMPLES\n"
    "speed readings (10 ms encoder windows, as the wheel loops see them), averaged over\n"
    "RUNS runs with seeds N, N+1, ...\n"
    "\n"
    "options:\n"
    "  --json                 one JSON object: set points and mean speeds [rpm]\n"
    "  --config FILE          robot parameters (default <config>/robot.yaml)\n"
    "  --noise PROFILE        ideal | realistic | paper-like | FILE (default realistic)\n"
    "  --seed N               seed of the first run (default 1)\n"
    "  --runs N               runs averaged per set point (default 10, 1..1000)\n"
    "  --samples N            speed readings per run (default 100, 1..100000)\n";

constexpr int kSetpoints = 10;
/// Table II of the paper [rpm]: set points 110..200 by 10, motors 1..4.
constexpr double kPaperRpm[kSetpoints][4] = {
    {110.1, 110.0, 110.1, 110.0}, {120.0, 119.8, 119.9, 120.0}, {129.6, 129.9, 129.9, 129.7},
    {140.1, 140.1, 140.2, 140.3}, {149.9, 149.5, 149.6, 149.3}, {160.0, 160.1, 160.0, 159.8},
    {169.9, 169.9, 169.9, 169.9}, {180.3, 180.4, 180.2, 180.3}, {190.2, 189.7, 189.8, 189.7},
    {199.8, 200.3, 200.0, 200.1}};

struct MotorTable {
  std::vector<double> setpoints_rpm;
  std::vector<std::array<double, 4>> mean_rpm;
  double worst_rpm = 0.0;  ///< largest |mean - set point|
};

/// Sum of `samples` wheel speed readings at `sp` rad/s after 1 s of settling.
void addRun(const sim::SimConfig& cfg, std::uint64_t seed, double sp, int samples,
            std::array<double, 4>& sum) {
  sim::SimRobot robot(cfg, seed);
  SensorSample s;
  const int settle = static_cast<int>(std::ceil(1.0 / robot.info().sample_period_s));
  // The set point every sample, as a host sends it (the firmware's watchdog).
  for (int i = 0; i < settle; ++i) {
    robot.setWheelSpeeds({sp, sp, sp, sp});
    robot.waitForSample(s, 1.0);
  }
  for (int i = 0; i < samples; ++i) {
    robot.setWheelSpeeds({sp, sp, sp, sp});
    robot.waitForSample(s, 1.0);
    for (int m = 0; m < 4; ++m) sum[m] += s.wheel_speed_rad_s[m];
  }
}

MotorTable measureTable(const sim::SimConfig& cfg, std::uint64_t seed, int runs, int samples) {
  MotorTable t;
  for (int k = 0; k < kSetpoints; ++k) {
    const double sp_rpm = 110.0 + 10.0 * k;
    const double sp = rpmToRadPerSec(sp_rpm);
    std::array<double, 4> sum{};
    for (int run = 0; run < runs; ++run)
      addRun(cfg, seed + static_cast<std::uint64_t>(run), sp, samples, sum);
    std::array<double, 4> mean{};
    for (int m = 0; m < 4; ++m) {
      mean[m] = radPerSecToRpm(sum[m] / (runs * samples));
      t.worst_rpm = std::max(t.worst_rpm, std::abs(mean[m] - sp_rpm));
    }
    t.setpoints_rpm.push_back(sp_rpm);
    t.mean_rpm.push_back(mean);
  }
  return t;
}

void printTableJson(const MotorTable& t) {
  std::cout << "{\"setpoints_rpm\": " << jsonArray(t.setpoints_rpm.data(), kSetpoints)
            << ", \"mean_rpm\": [";
  for (int k = 0; k < kSetpoints; ++k)
    std::cout << (k ? ", " : "") << jsonArray(t.mean_rpm[k].data(), 4);
  std::cout << "], \"max_abs_error_rpm\": " << jsonNumber(t.worst_rpm) << "}\n";
}

void printTableText(const MotorTable& t, const sim::SimConfig& cfg, std::uint64_t seed, int runs,
                    int samples) {
  std::printf("Table II in the simulator (noise %s, %d runs x %d samples, seeds %llu..)\n",
              cfg.noise.name.c_str(), runs, samples, static_cast<unsigned long long>(seed));
  std::printf("  set point |        this simulator [rpm]         |           paper [rpm]\n");
  std::printf(
      "     [rpm]  |  motor 1  motor 2  motor 3  motor 4 |  motor 1  motor 2  motor 3  motor 4\n");
  for (int k = 0; k < kSetpoints; ++k) {
    const std::array<double, 4>& m = t.mean_rpm[k];
    std::printf("  %7.0f   | %8.2f %8.2f %8.2f %8.2f | %8.1f %8.1f %8.1f %8.1f\n",
                t.setpoints_rpm[k], m[0], m[1], m[2], m[3], kPaperRpm[k][0], kPaperRpm[k][1],
                kPaperRpm[k][2], kPaperRpm[k][3]);
  }
  std::printf("  largest |mean - set point|: %.3f rpm (paper: 0.7 rpm)\n", t.worst_rpm);
}

}  // namespace

int cmdMotorTest(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config", "noise", "seed", "runs", "samples"});
  if (printedHelp(a, kMotorTestUsage, {config::kExitOk, config::kExitFailure, config::kExitUsage}))
    return 0;
  const sim::SimConfig cfg = simConfig(a, noiseOption(a));
  const std::uint64_t seed = seedOption(a);
  const int runs = static_cast<int>(Args::count("--runs", a.value("runs", "10"), 1, 1000));
  const int samples =
      static_cast<int>(Args::count("--samples", a.value("samples", "100"), 1, 100000));
  const MotorTable t = measureTable(cfg, seed, runs, samples);
  if (a.flag("json")) {
    printTableJson(t);
  } else {
    printTableText(t, cfg, seed, runs, samples);
  }
  return 0;
}

}  // namespace cli
}  // namespace omni
