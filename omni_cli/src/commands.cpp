#include "commands.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "args.hpp"
#include "omni_cli/runner.hpp"
#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"
#include "omni_core/relay_autotune.hpp"
#include "omni_core/units.hpp"
#include "omni_core/ziegler_nichols.hpp"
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

OmniKinematics<4> kinematicsFrom(const Args& a) {
  const sim::SimConfig c = simConfig(a, "ideal");
  return OmniKinematics<4>(presets::paperXBase(c.wheels.radius_m, c.wheels.distance_m));
}

std::string jsonArray(const double* v, int n, int prec = 9) {
  std::ostringstream s;
  s << "[" << std::setprecision(prec);
  for (int i = 0; i < n; ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

}  // namespace

int cmdIk(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config"});
  if (a.flag("help")) {
    std::cout << "usage: omni ik VX VY WZ [--json] [--config FILE]\n\n"
                 "Wheel speeds for a body twist: VX forward [m/s], VY left [m/s], WZ counter-clockwise\n"
                 "[rad/s] (REP-103). Wheel order of the paper's eq. (5): 1 front-right, 2 rear-right,\n"
                 "3 rear-left, 4 front-left; w_i = (sin a_i vx + cos a_i vy + d wz) / R.\n";
    return 0;
  }
  if (a.positional().size() != 3) throw UsageError("ik: expected VX VY WZ (m/s, m/s, rad/s)");
  const Twist2 t{Args::number("VX", a.positional()[0]), Args::number("VY", a.positional()[1]),
                 Args::number("WZ", a.positional()[2])};
  const sim::SimConfig c = simConfig(a, "ideal");
  const OmniKinematics<4> kin(presets::paperXBase(c.wheels.radius_m, c.wheels.distance_m));
  const WheelVector<4> w = kin.inverse(t);
  double rads[4], rpm[4];
  for (int i = 0; i < 4; ++i) {
    rads[i] = w[i];
    rpm[i] = radPerSecToRpm(w[i]);
  }
  if (a.flag("json")) {
    std::cout << "{\"wheel_speeds_rad_s\": " << jsonArray(rads, 4)
              << ", \"wheel_speeds_rpm\": " << jsonArray(rpm, 4)
              << ", \"wheel_radius_m\": " << c.wheels.radius_m
              << ", \"wheel_distance_m\": " << c.wheels.distance_m
              << ", \"wheel_angles_deg\": " << jsonArray(presets::kPaperAlphaDeg.data(), 4) << "}\n";
    return 0;
  }
  std::printf("twist: vx %.4f m/s, vy %.4f m/s, wz %.4f rad/s (R = %.4f m, d = %.4f m)\n", t.vx_m_s,
              t.vy_m_s, t.wz_rad_s, c.wheels.radius_m, c.wheels.distance_m);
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
    std::cout << "usage: omni fk W1 W2 W3 W4 [--json] [--config FILE]\n\n"
                 "Least-squares body twist for four wheel speeds [rad/s] (wheel order as in omni ik).\n";
    return 0;
  }
  if (a.positional().size() != 4) throw UsageError("fk: expected W1 W2 W3 W4 (rad/s)");
  WheelVector<4> w;
  for (int i = 0; i < 4; ++i) w[i] = Args::number("W" + std::to_string(i + 1), a.positional()[i]);
  const OmniKinematics<4> kin = kinematicsFrom(a);
  const Twist2 t = kin.forward(w);
  const WheelVector<4> r = kin.residual(w);
  if (a.flag("json")) {
    std::cout << std::setprecision(9) << "{\"vx_m_s\": " << t.vx_m_s << ", \"vy_m_s\": " << t.vy_m_s
              << ", \"wz_rad_s\": " << t.wz_rad_s << "}\n";
    return 0;
  }
  std::printf("twist: vx %.5f m/s, vy %.5f m/s, wz %.5f rad/s\n", t.vx_m_s, t.vy_m_s, t.wz_rad_s);
  std::printf("least-squares residual (wheels disagreeing): %.2e rad/s rms\n", std::sqrt(r.squaredNorm() / 4.0));
  return 0;
}

int cmdMotorTest(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config", "noise", "seed", "runs", "samples"});
  if (a.flag("help")) {
    std::cout << "usage: omni motor-test [--json] [--noise P] [--seed N] [--runs 10] [--samples 100]\n\n"
                 "The paper's Table II in the simulator: all four motors at set points 110, 120, ...,\n"
                 "200 rpm (the robot spins in place), after 1 s of settling the mean of SAMPLES\n"
                 "speed readings (10 ms encoder windows, as the wheel loops see them), averaged over\n"
                 "RUNS runs with seeds N, N+1, ...\n";
    return 0;
  }
  const sim::SimConfig cfg = simConfig(a, a.value("noise", "realistic"));
  const std::uint64_t seed = Args::count("--seed", a.value("seed", "1"), 0, UINT64_MAX / 2);
  const int runs = static_cast<int>(Args::count("--runs", a.value("runs", "10"), 1, 1000));
  const int samples = static_cast<int>(Args::count("--samples", a.value("samples", "100"), 1, 100000));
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
    std::cout << "{\"setpoints_rpm\": " << jsonArray(setpoints.data(), 10, 6) << ", \"mean_rpm\": [";
    for (int k = 0; k < 10; ++k) std::cout << (k ? ", " : "") << jsonArray(means[k].data(), 4, 7);
    std::cout << "], \"max_abs_error_rpm\": " << std::setprecision(6) << worst << "}\n";
    return 0;
  }
  std::printf("Table II in the simulator (noise %s, %d runs x %d samples, seeds %llu..)\n",
              cfg.noise.name.c_str(), runs, samples, static_cast<unsigned long long>(seed));
  std::printf("  set point |        this simulator [rpm]         |           paper [rpm]\n");
  std::printf("     [rpm]  |  motor 1  motor 2  motor 3  motor 4 |  motor 1  motor 2  motor 3  motor 4\n");
  for (int k = 0; k < 10; ++k) {
    std::printf("  %7.0f   | %8.2f %8.2f %8.2f %8.2f | %8.1f %8.1f %8.1f %8.1f\n", setpoints[k],
                means[k][0], means[k][1], means[k][2], means[k][3], paper[k][0], paper[k][1],
                paper[k][2], paper[k][3]);
  }
  std::printf("  largest |mean - set point|: %.3f rpm (paper: 0.7 rpm)\n", worst);
  return 0;
}

namespace {

/// Relay feedback on one motor of the model, outside Bullet: DcMotor driving
/// the inertia one wheel sees when the robot spins in place (its own, the
/// rotor's through the gearbox, and a quarter of the chassis yaw inertia
/// referred to the rim), measured as the wheel loops measure it (encoder
/// counts differenced over the speed window).
RelayAutotuneResult relayExperiment(const sim::SimConfig& c, double setpoint_rad_s, double amplitude_v) {
  sim::DcMotor motor(c.motor);
  const double r = c.wheels.radius_m, d = c.wheels.distance_m;
  const double inertia = 0.5 * c.wheels.mass_kg * r * r + motor.reflectedInertia() +
                         c.chassis.inertia_kg_m2[2] * r * r / (4.0 * d * d);
  const double dt = 1.0 / c.simulation.control_rate_hz;
  const int window = std::max(1, static_cast<int>(std::lround(c.wheel_pid.speed_window_s / dt)));
  // Bias: the steady voltage for the set point (back-EMF plus friction torque).
  const double motor_speed = c.motor.gear_ratio * setpoint_rad_s;
  const double friction_nm = c.motor.coulomb_friction_nm + c.motor.viscous_friction_nm_s_per_rad * motor_speed;
  const double bias_v = c.motor.back_emf_v_s_per_rad * motor_speed +
                        c.motor.winding_resistance_ohm * friction_nm / c.motor.torque_constant_nm_per_a;
  RelayAutotuneConfig rc;
  rc.relay_amplitude = amplitude_v;
  rc.output_bias = bias_v;
  rc.hysteresis = 0.0;
  rc.cycles_to_average = 6;
  RelayAutotuner relay(rc);
  double w = setpoint_rad_s, angle = 0.0;
  std::vector<double> angle_hist(window + 1, 0.0);
  const double counts_per_rad = c.motor.encoder_counts_per_wheel_rev / kTwoPi;
  double measured = setpoint_rad_s;
  for (int k = 0; k < 20000 && !relay.done(); ++k) {
    const double u = relay.update(setpoint_rad_s, measured, dt);
    const double torque = motor.step(u, w, dt);
    w += torque / inertia * dt;
    angle += w * dt;
    for (int i = window; i > 0; --i) angle_hist[i] = angle_hist[i - 1];
    angle_hist[0] = std::floor(angle * counts_per_rad) / counts_per_rad;
    if (k >= window) measured = (angle_hist[0] - angle_hist[window]) / (window * dt);
  }
  return relay.result();
}

}  // namespace

int cmdTune(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config", "setpoint-rpm", "relay-amplitude-v"});
  if (a.flag("help")) {
    std::cout << "usage: omni tune [--setpoint-rpm 100] [--relay-amplitude-v 4] [--json] [--config FILE]\n\n"
                 "The paper's Ziegler-Nichols procedure on the simulated motor (Sec. IV.A): with I and D\n"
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
  const RelayAutotuneResult rel = relayExperiment(cfg, sp, amp);
  const PidIdealGains rz = zieglerNichols(ZieglerNicholsRule::kClassicPid, rel.ku, rel.pu_s);
  if (a.flag("json")) {
    std::cout << std::setprecision(6) << "{\"ziegler_nichols\": {\"ku_v_per_rad_s\": " << u.ku_v_per_rad_s
              << ", \"pu_s\": " << u.pu_s << ", \"kp\": " << zn.kp << ", \"ti_s\": " << zn.ti_s
              << ", \"td_s\": " << zn.td_s << ", \"simulations\": " << u.runs << "}, \"relay\": {\"ku_v_per_rad_s\": "
              << rel.ku << ", \"pu_s\": " << rel.pu_s << ", \"kp\": " << rz.kp << ", \"ti_s\": " << rz.ti_s
              << ", \"td_s\": " << rz.td_s << ", \"cycles\": " << rel.cycles << "}, \"configured\": {\"kp\": "
              << cfg.wheel_pid.kp_v_per_rad_s << ", \"ti_s\": " << cfg.wheel_pid.ti_s << ", \"td_s\": "
              << cfg.wheel_pid.td_s << "}}\n";
    return 0;
  }
  std::printf("Wheel speed loop tuning at %.0f rpm (robot spinning in place)\n", sp_rpm);
  std::printf("                          Ku [V/(rad/s)]   Pu [s]    Kp [V/(rad/s)]   Ti [s]    Td [s]\n");
  std::printf("  Ziegler-Nichols (Bullet)   %8.3f     %8.4f     %8.3f      %8.4f  %8.4f   (%d simulations)\n",
              u.ku_v_per_rad_s, u.pu_s, zn.kp, zn.ti_s, zn.td_s, u.runs);
  std::printf("  relay feedback (model)     %8.3f     %8.4f     %8.3f      %8.4f  %8.4f   (%d cycles, d = %.1f V)\n",
              rel.ku, rel.pu_s, rz.kp, rz.ti_s, rz.td_s, rel.cycles, amp);
  std::printf("  configured (robot.yaml)                               %8.3f      %8.4f  %8.4f\n",
              cfg.wheel_pid.kp_v_per_rad_s, cfg.wheel_pid.ti_s, cfg.wheel_pid.td_s);
  std::printf("  paper (units not stated)                              %8.3f      %8.4f  %8.4f\n", 5.0, 2.8, 0.6);
  return 0;
}

int cmdMcuEmulator(int argc, char** argv) {
#ifdef OMNI_HAVE_MCU_EMULATOR
  return sim::runMcuEmulatorCli(argc - 1, argv + 1);
#else
  (void)argc;
  (void)argv;
  throw UsageError("mcu-emulator: this build has no serial support");
#endif
}

void checkRoutesFit(const std::vector<Route>& routes, const host::BackendOptions& backend) {
  sim::SimConfig c;
  try {
    c = sim::loadSimConfig(backend.robot_yaml, backend.noise);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  for (const Route& r : routes) {
    placeRoute(r, 0.5 * c.arena.size_x_m, 0.5 * c.arena.size_y_m, footprintRadiusM(c));
  }
}

}  // namespace cli
}  // namespace omni
