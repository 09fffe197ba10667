#include "commands.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "omni_cli/report.hpp"
#include "omni_cli/runner.hpp"
#include "omni_core/angles.hpp"
#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"
#include "omni_core/units.hpp"
#include "omni_core/ziegler_nichols.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/calibration.hpp"
#include "omni_host/host_config.hpp"
#include "omni_sim/dc_motor.hpp"
#include "omni_sim/sim_config.hpp"
#include "omni_sim/sim_robot.hpp"
#include "omni_sim/tuning.hpp"

#if __has_include("omni_sim/mcu_emulator.hpp")
#include "omni_sim/mcu_emulator.hpp"
#define OMNI_HAVE_MCU_EMULATOR 1
#endif

namespace omni {
namespace cli {
namespace {

std::string robotYaml(const Args& a) {
  if (a.has("config")) return a.value("config", "");
  return (std::filesystem::path(host::defaultConfigDir()) / "robot.yaml").string();
}

sim::SimConfig simConfig(const Args& a, const std::string& noise) {
  try {
    return sim::loadSimConfig(robotYaml(a), noise);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

/// Only the wheel geometry of robot.yaml: kinematics needs nothing else.
host::WheelGeometry geometry(const Args& a) {
  try {
    return host::loadWheelGeometry(robotYaml(a));
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

OmniKinematics<4> kinematicsFor(const host::WheelGeometry& g) {
  return OmniKinematics<4>(presets::paperXBase(g.radius_m, g.distance_m));
}

std::string jsonArray(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + jsonNumber(v[i]);
  return s + "]";
}

/// Least-squares twist computed in long double and rounded once, so that the
/// wheel speeds printed by `omni ik` give back the twist it was asked for
/// (the double product J+ w is off by an ulp: 0.25 came back as 0.25000000000000006).
Twist2 forwardRounded(const OmniKinematics<4>& kin, const WheelVector<4>& w) {
  using Mat43 = Eigen::Matrix<long double, 4, 3>;
  const Mat43 j = kin.ikMatrix().cast<long double>();
  const Eigen::Matrix<long double, 3, 3> normal = j.transpose() * j;
  const Eigen::Matrix<long double, 3, 1> t =
      normal.inverse() * (j.transpose() * w.cast<long double>());
  return Twist2{static_cast<double>(t[0]), static_cast<double>(t[1]), static_cast<double>(t[2])};
}

/// The four wheel speeds of `omni fk -`: standard input holding either the
/// JSON of `omni ik --json` (its wheel_speeds_rad_s) or four numbers.
WheelVector<4> wheelSpeedsFromStdin() {
  std::string text;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, stdin)) > 0) {
    text.append(buf, n);
    if (text.size() > 65536) throw UsageError("fk -: standard input is longer than 64 kB");
  }
  const std::string key = "\"wheel_speeds_rad_s\"";
  const auto k = text.find(key);
  if (k != std::string::npos) {
    const auto open = text.find('[', k);
    const auto close = open == std::string::npos ? open : text.find(']', open);
    if (close == std::string::npos)
      throw UsageError("fk -: no list after " + key + " on standard input");
    text = text.substr(open + 1, close - open - 1);
  }
  for (char& c : text) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(text);
  std::vector<std::string> words;
  std::string w;
  while (in >> w) words.push_back(w);
  if (words.size() != 4) {
    throw UsageError(
        "fk -: expected four wheel speeds (or the JSON of omni ik --json) on standard input, got " +
        std::to_string(words.size()) + " values");
  }
  WheelVector<4> v;
  for (int i = 0; i < 4; ++i)
    v[i] = Args::number("W" + std::to_string(i + 1), words[static_cast<std::size_t>(i)]);
  return v;
}

}  // namespace

int cmdIk(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config"});
  if (a.flag("help")) {
    std::cout
        << "usage: omni ik VX VY WZ [--json] [--config FILE]\n\n"
           "Wheel speeds for a body twist: VX forward [m/s], VY left [m/s], WZ counter-clockwise\n"
           "[rad/s] (REP-103). Wheel order of the paper's eq. (5): 1 front-right, 2 rear-right,\n"
           "3 rear-left, 4 front-left; w_i = (sin a_i vx + cos a_i vy + d wz) / R.\n";
    return 0;
  }
  if (a.positional().size() != 3) throw UsageError("ik: expected VX VY WZ (m/s, m/s, rad/s)");
  const Twist2 t{Args::number("VX", a.positional()[0]), Args::number("VY", a.positional()[1]),
                 Args::number("WZ", a.positional()[2])};
  const host::WheelGeometry g = geometry(a);
  const WheelVector<4> w = kinematicsFor(g).inverse(t);
  double rads[4], rpm[4];
  for (int i = 0; i < 4; ++i) {
    rads[i] = w[i];
    rpm[i] = radPerSecToRpm(w[i]);
    if (!std::isfinite(rpm[i])) {
      throw UsageError("ik: the twist (" + a.positional()[0] + ", " + a.positional()[1] + ", " +
                       a.positional()[2] + ") gives wheel speeds beyond the range of a double");
    }
  }
  if (a.flag("json")) {
    std::cout << "{\"wheel_speeds_rad_s\": " << jsonArray(rads, 4)
              << ", \"wheel_speeds_rpm\": " << jsonArray(rpm, 4)
              << ", \"wheel_radius_m\": " << jsonNumber(g.radius_m)
              << ", \"wheel_distance_m\": " << jsonNumber(g.distance_m)
              << ", \"wheel_angles_deg\": " << jsonArray(presets::kPaperAlphaDeg.data(), 4)
              << "}\n";
    return 0;
  }
  std::printf("twist: vx %.4f m/s, vy %.4f m/s, wz %.4f rad/s (R = %.4f m, d = %.4f m)\n", t.vx_m_s,
              t.vy_m_s, t.wz_rad_s, g.radius_m, g.distance_m);
  const char* names[4] = {"1 front-right", "2 rear-right", "3 rear-left", "4 front-left"};
  for (int i = 0; i < 4; ++i) {
    std::printf("  wheel %-14s a = %5.1f deg  %9.4f rad/s  %9.3f rpm\n", names[i],
                presets::kPaperAlphaDeg[i], rads[i], rpm[i]);
  }
  return 0;
}

int cmdFk(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config"});
  if (a.flag("help")) {
    std::cout
        << "usage: omni fk W1 W2 W3 W4 [--json] [--config FILE]\n"
           "       omni fk - [--json] [--config FILE]\n\n"
           "Least-squares body twist for four wheel speeds [rad/s] (wheel order as in omni ik).\n"
           "With '-' the speeds are read from standard input: four numbers, or the output of\n"
           "'omni ik ... --json' (so that 'omni ik VX VY WZ --json | omni fk - --json' gives the\n"
           "twist back; JSON numbers are printed so that they read back to the same double).\n";
    return 0;
  }
  WheelVector<4> w;
  if (a.positional().size() == 1 && a.positional()[0] == "-") {
    w = wheelSpeedsFromStdin();
  } else if (a.positional().size() == 4) {
    for (int i = 0; i < 4; ++i) w[i] = Args::number("W" + std::to_string(i + 1), a.positional()[i]);
  } else {
    throw UsageError("fk: expected W1 W2 W3 W4 (rad/s), or - to read them from standard input");
  }
  const OmniKinematics<4> kin = kinematicsFor(geometry(a));
  const Twist2 t = forwardRounded(kin, w);
  const WheelVector<4> r = kin.residual(w);
  if (a.flag("json")) {
    std::cout << "{\"vx_m_s\": " << jsonNumber(t.vx_m_s) << ", \"vy_m_s\": " << jsonNumber(t.vy_m_s)
              << ", \"wz_rad_s\": " << jsonNumber(t.wz_rad_s) << "}\n";
    return 0;
  }
  std::printf("twist: vx %.5f m/s, vy %.5f m/s, wz %.5f rad/s\n", t.vx_m_s, t.vy_m_s, t.wz_rad_s);
  std::printf("least-squares residual (wheels disagreeing): %.2e rad/s rms\n",
              std::sqrt(r.squaredNorm() / 4.0));
  return 0;
}

int cmdMotorTest(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config", "noise", "seed", "runs", "samples"});
  if (a.flag("help")) {
    std::cout
        << "usage: omni motor-test [--json] [--noise P] [--seed N] [--runs 10] [--samples 100]\n\n"
           "The paper's Table II in the simulator: all four motors at set points 110, 120, ...,\n"
           "200 rpm (the robot spins in place), after 1 s of settling the mean of SAMPLES\n"
           "speed readings (10 ms encoder windows, as the wheel loops see them), averaged over\n"
           "RUNS runs with seeds N, N+1, ...\n";
    return 0;
  }
  const sim::SimConfig cfg = simConfig(a, a.value("noise", "realistic"));
  const std::uint64_t seed = Args::count("--seed", a.value("seed", "1"), 0, UINT64_MAX / 2);
  const int runs = static_cast<int>(Args::count("--runs", a.value("runs", "10"), 1, 1000));
  const int samples =
      static_cast<int>(Args::count("--samples", a.value("samples", "100"), 1, 100000));
  const double paper[10][4] = {{110.1, 110.0, 110.1, 110.0}, {120.0, 119.8, 119.9, 120.0},
                               {129.6, 129.9, 129.9, 129.7}, {140.1, 140.1, 140.2, 140.3},
                               {149.9, 149.5, 149.6, 149.3}, {160.0, 160.1, 160.0, 159.8},
                               {169.9, 169.9, 169.9, 169.9}, {180.3, 180.4, 180.2, 180.3},
                               {190.2, 189.7, 189.8, 189.7}, {199.8, 200.3, 200.0, 200.1}};
  std::vector<double> setpoints;
  std::vector<std::array<double, 4>> means;
  double worst = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double sp_rpm = 110.0 + 10.0 * k;
    const double sp = rpmToRadPerSec(sp_rpm);
    std::array<double, 4> sum{};
    for (int run = 0; run < runs; ++run) {
      sim::SimRobot robot(cfg, seed + static_cast<std::uint64_t>(run));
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
    std::array<double, 4> mean{};
    for (int m = 0; m < 4; ++m) {
      mean[m] = radPerSecToRpm(sum[m] / (runs * samples));
      worst = std::max(worst, std::abs(mean[m] - sp_rpm));
    }
    setpoints.push_back(sp_rpm);
    means.push_back(mean);
  }
  if (a.flag("json")) {
    std::cout << "{\"setpoints_rpm\": " << jsonArray(setpoints.data(), 10) << ", \"mean_rpm\": [";
    for (int k = 0; k < 10; ++k) std::cout << (k ? ", " : "") << jsonArray(means[k].data(), 4);
    std::cout << "], \"max_abs_error_rpm\": " << jsonNumber(worst) << "}\n";
    return 0;
  }
  std::printf("Table II in the simulator (noise %s, %d runs x %d samples, seeds %llu..)\n",
              cfg.noise.name.c_str(), runs, samples, static_cast<unsigned long long>(seed));
  std::printf("  set point |        this simulator [rpm]         |           paper [rpm]\n");
  std::printf(
      "     [rpm]  |  motor 1  motor 2  motor 3  motor 4 |  motor 1  motor 2  motor 3  motor 4\n");
  for (int k = 0; k < 10; ++k) {
    std::printf("  %7.0f   | %8.2f %8.2f %8.2f %8.2f | %8.1f %8.1f %8.1f %8.1f\n", setpoints[k],
                means[k][0], means[k][1], means[k][2], means[k][3], paper[k][0], paper[k][1],
                paper[k][2], paper[k][3]);
  }
  std::printf("  largest |mean - set point|: %.3f rpm (paper: 0.7 rpm)\n", worst);
  return 0;
}

int cmdTune(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config", "setpoint-rpm", "relay-amplitude-v"});
  if (a.flag("help")) {
    std::cout
        << "usage: omni tune [--setpoint-rpm 100] [--relay-amplitude-v 4] [--json] [--config "
           "FILE]\n\n"
           "The paper's Ziegler-Nichols procedure on the simulated motor (Sec. IV.A): with I and "
           "D\n"
           "off, raise Kp until the wheel speed oscillates steadily (bisection on the full\n"
           "Bullet simulation, robot spinning in place): Ku and Pu; then Kp = 0.6 Ku, Ti = Pu/2,\n"
           "Td = Pu/8. Beside it, relay feedback (Astrom-Hagglund) on the same motor model.\n"
           "Gains are in the ideal form: Kp in V per rad/s of speed error, Ti and Td in seconds.\n";
    return 0;
  }
  const sim::SimConfig cfg = simConfig(a, "ideal");
  const double sp_rpm = Args::number("--setpoint-rpm", a.value("setpoint-rpm", "100"));
  const double amp = Args::number("--relay-amplitude-v", a.value("relay-amplitude-v", "4"));
  if (!(sp_rpm > 0.0 && sp_rpm < 300.0)) throw UsageError("--setpoint-rpm: expected (0, 300) rpm");
  if (!(amp > 0.0 && amp <= cfg.motor.voltage_limit_v)) {
    throw UsageError("--relay-amplitude-v: expected (0, voltage limit] V");
  }
  const double sp = rpmToRadPerSec(sp_rpm);
  const sim::UltimateGain u = sim::findUltimateGain(cfg, sp, 0.5, 200.0, 20);
  const PidIdealGains zn = sim::zieglerNicholsPid(u);
  const RelayAutotuneResult rel = sim::relayFeedbackExperiment(cfg, sp, amp);
  const PidIdealGains rz = zieglerNichols(ZieglerNicholsRule::kClassicPid, rel.ku, rel.pu_s);
  if (a.flag("json")) {
    const auto j = [](double v) { return jsonNumber(v); };
    std::cout << "{\"ziegler_nichols\": {\"ku_v_per_rad_s\": " << j(u.ku_v_per_rad_s)
              << ", \"pu_s\": " << j(u.pu_s) << ", \"kp\": " << j(zn.kp)
              << ", \"ti_s\": " << j(zn.ti_s) << ", \"td_s\": " << j(zn.td_s)
              << ", \"simulations\": " << u.runs
              << "}, \"relay\": {\"ku_v_per_rad_s\": " << j(rel.ku) << ", \"pu_s\": " << j(rel.pu_s)
              << ", \"kp\": " << j(rz.kp) << ", \"ti_s\": " << j(rz.ti_s)
              << ", \"td_s\": " << j(rz.td_s) << ", \"cycles\": " << rel.cycles
              << "}, \"configured\": {\"kp\": " << j(cfg.wheel_pid.kp_v_per_rad_s)
              << ", \"ti_s\": " << j(cfg.wheel_pid.ti_s) << ", \"td_s\": " << j(cfg.wheel_pid.td_s)
              << "}}\n";
    return 0;
  }
  std::printf("Wheel speed loop tuning at %.0f rpm (robot spinning in place)\n", sp_rpm);
  std::printf(
      "                          Ku [V/(rad/s)]   Pu [s]    Kp [V/(rad/s)]   Ti [s]    Td [s]\n");
  std::printf(
      "  Ziegler-Nichols (Bullet)   %8.3f     %8.4f     %8.3f      %8.4f  %8.4f   (%d "
      "simulations)\n",
      u.ku_v_per_rad_s, u.pu_s, zn.kp, zn.ti_s, zn.td_s, u.runs);
  std::printf(
      "  relay feedback (model)     %8.3f     %8.4f     %8.3f      %8.4f  %8.4f   (%d cycles, d = "
      "%.1f V)\n",
      rel.ku, rel.pu_s, rz.kp, rz.ti_s, rz.td_s, rel.cycles, amp);
  std::printf("  configured (robot.yaml)                               %8.3f      %8.4f  %8.4f\n",
              cfg.wheel_pid.kp_v_per_rad_s, cfg.wheel_pid.ti_s, cfg.wheel_pid.td_s);
  std::printf("  paper (units not stated)                              %8.3f      %8.4f  %8.4f\n",
              5.0, 2.8, 0.6);
  return 0;
}

/// One line per estimated parameter of a calibration file: value, sigma and,
/// given the plant's true values in the same terms (`truth`), the true value
/// and (est - true) / sigma. Without `truth`
/// those columns read "n/a".
void printCalibration(std::ostream& out, const host::Calibration& c,
                      const host::Calibration* truth) {
  out << "calibration " << c.file << " (created " << c.created_utc << ", robot " << c.robot_file
      << ", backend " << c.backend << "), checked against the emulated robot:\n";
  char line[200];
  auto row = [&](const std::string& name, const host::Estimate& e, const host::Estimate* t,
                 bool angle = false) {
    if (t == nullptr) {
      std::snprintf(line, sizeof line, "  %-32s %14.8g +- %-12.4g true n/a  (est-true)/sigma n/a\n",
                    name.c_str(), e.value, e.sigma);
    } else {
      const double err = angle ? angleDifference(e.value, t->value) : e.value - t->value;
      std::snprintf(
          line, sizeof line, "  %-32s %14.8g +- %-12.4g true %-14.8g (est-true)/sigma %.2f\n",
          name.c_str(), e.value, e.sigma, t->value,
          e.sigma > 0.0 ? err / e.sigma : (err == 0.0 ? 0.0 : std::copysign(HUGE_VAL, err)));
    }
    out << line;
  };
  for (int k = 0; k < kNumFollowers; ++k) {
    const std::string f = "followers[" + std::to_string(k) + "].";
    row(f + "diameter_m", c.followers[k].diameter_m,
        truth != nullptr ? &truth->followers[k].diameter_m : nullptr);
    row(f + "direction_rad", c.followers[k].direction_rad,
        truth != nullptr ? &truth->followers[k].direction_rad : nullptr, true);
    row(f + "lever_arm_m", c.followers[k].lever_arm_m,
        truth != nullptr ? &truth->followers[k].lever_arm_m : nullptr);
  }
  row("gyro_z_scale", c.gyro_z_scale, truth != nullptr ? &truth->gyro_z_scale : nullptr);
  row("accel_level.roll_rad", c.accel_roll_rad,
      truth != nullptr ? &truth->accel_roll_rad : nullptr);
  row("accel_level.pitch_rad", c.accel_pitch_rad,
      truth != nullptr ? &truth->accel_pitch_rad : nullptr);
  if (c.mag_calibrated) {
    row("magnetometer.hard_iron_x_t", c.mag_hard_iron_t[0],
        truth != nullptr ? &truth->mag_hard_iron_t[0] : nullptr);
    row("magnetometer.hard_iron_y_t", c.mag_hard_iron_t[1],
        truth != nullptr ? &truth->mag_hard_iron_t[1] : nullptr);
    std::snprintf(line, sizeof line,
                  "  %-32s [%.6g, %.6g; %.6g, %.6g] +- [%.2g, %.2g; %.2g, %.2g]\n",
                  "magnetometer.soft_iron", c.mag_soft_iron[0], c.mag_soft_iron[1],
                  c.mag_soft_iron[2], c.mag_soft_iron[3], c.mag_soft_iron_sigma[0],
                  c.mag_soft_iron_sigma[1], c.mag_soft_iron_sigma[2], c.mag_soft_iron_sigma[3]);
    out << line;
  } else {
    out << "  magnetometer                     not calibrated\n";
  }
}

int cmdMcuEmulator(int argc, char** argv) {
#ifdef OMNI_HAVE_MCU_EMULATOR
  // --calibration is read here, not by the emulator: the file belongs to the
  // host side (omni_host), which omni_sim does not link. The other flags go
  // to the emulator unchanged (argv[1] is its command name).
  std::vector<char*> rest{argv[1]};
  std::string calibration, robot;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--calibration") {
      if (i + 1 >= argc) throw UsageError("option --calibration needs a value");
      calibration = argv[++i];
      continue;
    }
    if (a.rfind("--calibration=", 0) == 0) {
      calibration = a.substr(std::string("--calibration=").size());
      continue;
    }
    if (a == "--robot" && i + 1 < argc) robot = argv[i + 1];
    if (a.rfind("--robot=", 0) == 0) robot = a.substr(std::string("--robot=").size());
    rest.push_back(argv[i]);
  }
  if (!calibration.empty()) {
    const std::string dir = host::defaultConfigDir();
    try {
      host::HostConfig h = host::loadHostConfig(
          robot.empty() ? (std::filesystem::path(dir) / "robot.yaml").string() : robot,
          (std::filesystem::path(dir) / "control.yaml").string());
      const host::Calibration c = host::loadCalibration(calibration, h);
      host::HostConfig applied = h;
      host::applyCalibrationFile(calibration, applied);  // what a host using it would check
      // The emulated robot's true values: the same plant, noise and seed
      // give the same drawn terms (the emulator's own flag parser reads
      // them; a bad flag is left for the emulator to report).
      std::optional<host::Calibration> truth;
      sim::EmulatorOptions eo;
      std::vector<char*> args = rest;
      args.push_back(nullptr);
      if (sim::parseEmulatorArgs(static_cast<int>(args.size()) - 1, args.data(), eo) == 0) {
        host::BackendOptions bo;
        bo.kind = host::BackendKind::Sim;
        bo.robot_yaml = h.robot_file;
        bo.plant_yaml = eo.plant_yaml;
        bo.noise = eo.noise;
        bo.seed = eo.seed;
        const host::Backend b = host::openBackend(bo);
        truth = calibrationFromTruth(b.sim->sensorTruth(), h);
      }
      printCalibration(std::cerr, c, truth ? &*truth : nullptr);
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }
  rest.push_back(nullptr);
  return sim::runMcuEmulatorCli(static_cast<int>(rest.size()) - 1, rest.data());
#else
  (void)argc;
  (void)argv;
  throw UsageError("mcu-emulator: this build has no serial support");
#endif
}

void checkRoutesRunTime(const std::vector<Route>& routes, const host::HostConfig& host) {
  for (const Route& r : routes) checkRunTime(r, host.route);
}

std::string configPath(const Args& a, const char* key, const char* file) {
  if (a.has(key)) return a.value(key, "");
  return (std::filesystem::path(host::defaultConfigDir()) / file).string();
}

host::HostConfig hostConfig(const Args& a) {
  try {
    return host::loadHostConfig(configPath(a, "config", "robot.yaml"),
                                configPath(a, "control", "control.yaml"));
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

void checkRoutesFit(const std::vector<Route>& routes, const host::BackendOptions& backend) {
  sim::SimConfig c;
  try {
    // The arena and the footprint are the plant's (--plant), not the host's belief.
    c = sim::loadPlantConfig(host::plantYaml(backend), backend.robot_yaml, backend.noise);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  for (const Route& r : routes) {
    placeRoute(r, 0.5 * c.arena.size_x_m, 0.5 * c.arena.size_y_m, footprintRadiusM(c));
  }
}

}  // namespace cli
}  // namespace omni
