// `omni calibrate`: drives the calibration routine (omni_host/calibration_routine.hpp),
// fits the robot's systematic sensor errors (calibration_fit.hpp), validates the
// result with UMBmark squares and writes the calibration file
// (docs/calibration.md).
#include <unistd.h>

#include <cmath>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "omni_cli/output_file.hpp"
#include "omni_cli/report.hpp"
#include "omni_config/yaml_file.hpp"
#include "omni_core/angles.hpp"
#include "omni_core/imu_attitude.hpp"
#include "omni_core/se2.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/calibration.hpp"
#include "omni_host/calibration_fit.hpp"
#include "omni_host/calibration_routine.hpp"
#include "omni_host/stop_signals.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kCalibrateUsage =
    "usage: omni calibrate --out FILE [options]\n"
    "\n"
    "Drives the calibration routine (docs/calibration.md): three times out and back\n"
    "along body x and y, three half-turn spins each way, a counter-clockwise and a\n"
    "clockwise square,\n"
    "all within a 1 m x 1 m square from the start mark (x forward, y left). After\n"
    "each leg the robot stands still and its real pose is measured: from the\n"
    "simulator's ground truth (--backend sim), or by a person (--backend serial: the\n"
    "command asks for the offsets from each floor mark), or from --measurements FILE.\n"
    "It fits the follower diameters, rolling directions and lever arms, the z-gyro\n"
    "scale, the accelerometer level and the magnetometer's hard and soft iron, each\n"
    "with a 1-sigma uncertainty, then drives the two squares again with the new\n"
    "values and reports Borenstein's E_max,syst before and after.\n"
    "\n"
    "options:\n"
    "  --out FILE             calibration file to write (required; checked before driving)\n"
    "  --backend sim|serial   robot I/O backend (default sim)\n"
    "  --port DEV             serial device (with --backend serial)\n"
    "  --baud N               serial line rate (default 115200)\n"
    "  --config FILE          the robot the host believes (default <config>/robot.yaml)\n"
    "  --control FILE         control parameters (default <config>/control.yaml)\n"
    "  --plant FILE           sim: the robot the simulator builds (default: --config)\n"
    "  --noise PROFILE        sim: ideal | realistic | paper-like | FILE (default realistic)\n"
    "  --seed N               sim: seed of every random source (default 1)\n"
    "  --measurements FILE    read the measured offsets from FILE instead\n"
    "  --ask                  ask a person for every measurement, also with --backend sim\n"
    "  --side M               side of the runs and squares [m] (default 1.0, 0.2 < M <= 5)\n"
    "  --validation-runs N    UMBmark square pairs after the fit (default 1, at most 10;\n"
    "                         Borenstein drives 5: the centroid averages the random part)\n"
    "  --json                 print the result as one JSON object\n"
    "\n"
    "Exit codes: 0 written, 1 runtime failure, 2 bad input, 130/143 stopped by a signal\n"
    "(robot stopped, nothing written).\n";

/// Offsets of one measurement from its floor mark, start frame.
struct Offset {
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dyaw_rad = 0.0;
};

Pose2 applyOffset(const Pose2& target, const Offset& o) {
  return Pose2{target.x_m + o.dx_m, target.y_m + o.dy_m, wrapToPi(target.yaw_rad + o.dyaw_rad)};
}

std::string legName(const host::MeasurementRequest& r) {
  return r.leg != nullptr ? r.leg->name : "start";
}

/// --measurements FILE: `points:` a list of {leg, dx_mm, dy_mm, dyaw_deg},
/// one per measurement, in the routine's order.
std::vector<Offset> loadMeasurements(const std::string& path,
                                     const std::vector<std::string>& legs) {
  try {
    config::Section root = config::Section::load(path);
    root.allowOnly({"points"});
    std::vector<config::Section> list = root.list("points", legs.size(), legs.size());
    std::vector<Offset> out;
    const config::Range offset_mm = config::closed(-500.0, 500.0);
    const config::Range offset_deg = config::closed(-90.0, 90.0);
    for (std::size_t i = 0; i < list.size(); ++i) {
      config::Section& p = list[i];
      p.allowOnly({"leg", "dx_mm", "dy_mm", "dyaw_deg"});
      if (p.has("leg")) {  // a file for another routine is refused by name
        const std::string leg = p.text("leg");
        if (leg != legs[i])
          p.fail("leg", "'" + leg + "': measurement " + std::to_string(i + 1) +
                            " of this routine is after '" + legs[i] + "'");
      }
      Offset o;
      o.dx_m = p.number("dx_mm", offset_mm) * 1e-3;
      o.dy_m = p.number("dy_mm", offset_mm) * 1e-3;
      o.dyaw_rad = degToRad(p.number("dyaw_deg", offset_deg));
      p.finish();
      out.push_back(o);
    }
    root.finish();
    return out;
  } catch (const config::ConfigError& e) {
    throw UsageError(e.what());
  }
}

/// Reads one number from the person at the terminal; asks again on a bad
/// answer; end of input aborts the routine (the robot is already still).
double askNumber(const std::string& question, double lo, double hi) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    std::cerr << "  " << question << ": " << std::flush;
    std::string line;
    if (!std::getline(std::cin, line)) {
      throw std::runtime_error("omni calibrate: end of input while waiting for a measurement");
    }
    try {
      const double v = Args::number(question, line.empty() ? std::string("x") : line);
      if (v >= lo && v <= hi) return v;
      std::cerr << "  (expected a number in [" << lo << ", " << hi << "])\n";
    } catch (const UsageError&) {
      std::cerr << "  (expected a number, e.g. 2.5 or -1)\n";
    }
  }
  throw std::runtime_error("omni calibrate: no valid answer to '" + question + "' after 5 tries");
}

Offset askOffset(const host::MeasurementRequest& r) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3);
  s << "\nMeasurement " << r.index << " of " << r.count << ", after '" << legName(r)
    << "'. The robot is stopped; its floor mark is at x " << r.target.x_m << " m, y "
    << r.target.y_m << " m, heading " << std::setprecision(1) << radToDeg(r.target.yaw_rad)
    << " deg from the start mark (x = forward at the start, y = left, heading\n"
    << "counter-clockwise seen from above). Measure the robot's centre mark from the floor mark:\n";
  std::cerr << s.str();
  Offset o;
  o.dx_m = askNumber("offset along x [mm, + = forward of the mark]", -500, 500) * 1e-3;
  o.dy_m = askNumber("offset along y [mm, + = left of the mark]", -500, 500) * 1e-3;
  o.dyaw_rad = degToRad(askNumber("heading offset [deg, + = turned counter-clockwise]", -90, 90));
  return o;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// The plant's true values of what the calibration estimates (sim only).
struct TruthRow {
  std::string name;
  std::string unit;
  double estimate = 0.0;
  double sigma = 0.0;
  double truth = 0.0;
};

std::vector<TruthRow> truthRows(const host::Calibration& c, const host::Calibration& t) {
  std::vector<TruthRow> rows;
  for (int k = 0; k < kNumFollowers; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const std::string p = "followers[" + std::to_string(k) + "].";
    const host::FollowerCalibration& e = c.followers[ku];
    const host::FollowerCalibration& tv = t.followers[ku];
    rows.push_back(
        {p + "diameter_m", "m", e.diameter_m.value, e.diameter_m.sigma, tv.diameter_m.value});
    rows.push_back({p + "direction_rad", "rad", e.direction_rad.value, e.direction_rad.sigma,
                    tv.direction_rad.value});
    rows.push_back(
        {p + "lever_arm_m", "m", e.lever_arm_m.value, e.lever_arm_m.sigma, tv.lever_arm_m.value});
  }
  rows.push_back(
      {"gyro_z_scale", "-", c.gyro_z_scale.value, c.gyro_z_scale.sigma, t.gyro_z_scale.value});
  rows.push_back({"accel_roll_rad", "rad", c.accel_roll_rad.value, c.accel_roll_rad.sigma,
                  t.accel_roll_rad.value});
  rows.push_back({"accel_pitch_rad", "rad", c.accel_pitch_rad.value, c.accel_pitch_rad.sigma,
                  t.accel_pitch_rad.value});
  if (c.mag_calibrated) {
    for (int k = 0; k < 2; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      rows.push_back({std::string("mag_hard_iron_t.") + (k == 0 ? "x" : "y"), "T",
                      c.mag_hard_iron_t[ku].value, c.mag_hard_iron_t[ku].sigma,
                      t.mag_hard_iron_t[ku].value});
    }
  }
  return rows;
}

}  // namespace

host::Calibration calibrationFromTruth(const host::SimSensorTruth& t,
                                       const host::HostConfig& nominal) {
  host::Calibration c = host::nominalCalibration(nominal);
  for (int k = 0; k < kNumFollowers; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const host::SimFollowerTruth& f = t.followers[ku];
    FollowerEncoderGeometry g = nominal.followers[ku];
    g.position_m = {f.position_m[0], f.position_m[1]};
    g.rolling_direction = {f.rolling_direction[0], f.rolling_direction[1]};
    g.wheel_diameter_m = f.effective_diameter_m;
    c.followers[ku] = host::observableFollower(g);
  }
  c.gyro_z_scale.value = t.gyro_matrix[8];
  // At rest on the level floor the accelerometer reads M_a (0, 0, g) + bias.
  const Eigen::Vector3d f(t.accel_matrix[2] * t.gravity_m_s2 + t.accel_bias_m_s2[0],
                          t.accel_matrix[5] * t.gravity_m_s2 + t.accel_bias_m_s2[1],
                          t.accel_matrix[8] * t.gravity_m_s2 + t.accel_bias_m_s2[2]);
  const TiltAngles level = tiltFromAccel(f);
  c.accel_roll_rad.value = level.roll_rad;
  c.accel_pitch_rad.value = level.pitch_rad;
  // A level spin sees the hard iron plus the soft iron's z column times the
  // vertical field as one offset.
  const double bz = t.magnetic_field_world_t[2];
  for (std::size_t k = 0; k < 2; ++k) {
    c.mag_hard_iron_t[k].value = t.mag_hard_iron_t[k] + t.mag_soft_iron[3 * k + 2] * bz;
  }
  c.mag_calibrated = true;
  return c;
}

int cmdCalibrate(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json", "ask"},
               {"backend", "port", "baud", "config", "control", "noise", "seed", "plant", "out",
                "measurements", "side", "validation-runs"});
  if (a.flag("help")) {
    std::cout << kCalibrateUsage;
    return 0;
  }
  if (!a.positional().empty()) {
    throw UsageError("calibrate: unexpected argument '" + a.positional().front() +
                     "' (see omni calibrate --help)");
  }
  if (!a.has("out")) throw UsageError("calibrate: --out FILE is required");
  const std::string out_path = a.value("out", "");
  const host::HostConfig nominal = hostConfig(a);

  host::BackendOptions bo;
  try {
    bo.kind = host::parseBackendKind(a.value("backend", "sim"), "--backend");
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  bo.robot_yaml = nominal.robot_file;
  bo.plant_yaml = a.value("plant", "");
  bo.noise = a.value("noise", "realistic");
  bo.seed = Args::count("--seed", a.value("seed", "1"), 0, UINT64_MAX / 2);
  bo.port = a.value("port", "");
  bo.baud = static_cast<int>(Args::count("--baud", a.value("baud", "115200"), 1200, 4000000));
  if (bo.kind == host::BackendKind::Serial && bo.port.empty())
    throw UsageError("--backend serial needs --port DEV");
  if (bo.kind == host::BackendKind::Serial && a.has("plant")) {
    throw UsageError(
        "--plant describes a simulated robot; it has no meaning with --backend serial");
  }

  host::RoutineConfig rc;
  if (a.has("side")) rc.side_m = Args::number("--side", a.value("side", ""));
  rc.validation_runs =
      static_cast<int>(Args::count("--validation-runs", a.value("validation-runs", "1"), 1, 10));
  std::vector<host::CalibrationLeg> legs;
  std::vector<host::CalibrationLeg> check;
  try {
    legs = host::calibrationLegs(rc);
    check = host::validationLegs(rc);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--side: ") + e.what());
  }
  const int total = static_cast<int>(legs.size() + check.size());
  std::vector<std::string> names;
  names.reserve(legs.size() + check.size());
  for (const auto& l : legs) names.push_back(l.name);
  for (const auto& l : check) names.push_back(l.name);

  // Measurements: a file, a person, or the simulator's ground truth.
  std::vector<Offset> offsets;
  if (a.has("measurements")) offsets = loadMeasurements(a.value("measurements", ""), names);
  const bool ask =
      a.flag("ask") || (bo.kind == host::BackendKind::Serial && !a.has("measurements"));
  if (ask && a.has("measurements")) throw UsageError("--ask and --measurements exclude each other");

  // Nothing is driven before the output can be written.
  { OutputFile probe(out_path); }

  host::Backend backend = host::openBackend(bo);
  host::SimulationView* sim = backend.sim.get();
  Pose2 frame{};  // the start frame in the simulator's world
  if (sim != nullptr) {
    const host::SimArena arena = sim->arena();
    const double half = 0.5 * rc.side_m;
    const double reach = half + sim->footprintRadiusM();
    if (reach > arena.half_x_m || reach > arena.half_y_m) {
      throw UsageError("--side " + std::to_string(rc.side_m) +
                       " m: the routine's square and the chassis do not fit the arena");
    }
    frame = Pose2{-half, -half, 0.0};
    sim->resetPose(frame);
  }
  const std::string source = a.has("measurements") ? a.value("measurements", "")
                             : ask                 ? std::string("typed in")
                                                   : std::string("simulator ground truth");
  if (!ask && !a.has("measurements") && sim == nullptr) {
    throw UsageError("calibrate: no measurements: give --measurements FILE or answer the prompts");
  }

  const host::StopSignals stop_signals;
  auto aborted = [] { return host::StopSignals::pending() != 0; };
  auto measure = [&](const host::MeasurementRequest& r) -> Pose2 {
    if (sim != nullptr && !ask && offsets.empty()) {
      const Pose2 truth = relativePose(frame, sim->groundTruth().pose);
      return truth;
    }
    if (r.leg == nullptr) return r.target;  // the start is where the robot was placed
    const Offset o =
        offsets.empty() ? askOffset(r) : offsets[static_cast<std::size_t>(r.index - 1)];
    return applyOffset(r.target, o);
  };

  host::RoutineResult cal_run =
      host::runCalibrationLegs(nominal, *backend.io, legs, Pose2{}, 1, total, measure, aborted);
  if (cal_run.aborted) {
    std::cerr << "omni: stopped by signal " << host::StopSignals::pending()
              << " (wheels stopped, nothing written)\n";
    return host::StopSignals::exitCode();
  }
  host::FitResult fit;
  try {
    fit = host::fitCalibration(nominal, cal_run.record);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("omni calibrate: ") + e.what());
  }
  host::Calibration cal = fit.calibration;
  cal.created_utc = utcNow();
  cal.robot_file = nominal.robot_file;
  cal.backend = host::toString(bo.kind);
  cal.measurements = source;
  cal.routine_duration_s = cal_run.duration_s;
  cal.umbmark_before_m = host::umbmarkEmaxSyst(cal_run.squares);

  host::HostConfig calibrated = nominal;
  host::applyCalibration(cal, calibrated);
  host::RoutineResult check_run =
      host::runCalibrationLegs(calibrated, *backend.io, check, cal_run.final_pose,
                               static_cast<int>(legs.size()) + 1, total, measure, aborted);
  if (check_run.aborted) {
    std::cerr << "omni: stopped by signal " << host::StopSignals::pending()
              << " (wheels stopped, nothing written)\n";
    return host::StopSignals::exitCode();
  }
  cal.validation_duration_s = check_run.duration_s;
  cal.umbmark_after_m = host::umbmarkEmaxSyst(check_run.squares);

  OutputFile out(out_path);
  out.write(host::formatCalibration(cal));
  out.commit();

  const std::vector<TruthRow> rows =
      sim != nullptr ? truthRows(cal, calibrationFromTruth(sim->sensorTruth(), nominal))
                     : std::vector<TruthRow>{};
  if (a.flag("json")) {
    std::ostream& o = std::cout;
    auto number = [&o](const char* key, double v) {
      o << ", " << jsonString(key) << ": " << jsonNumber(v);
    };
    o << "{\"file\": " << jsonString(out_path)
      << ", \"backend\": " << jsonString(host::toString(bo.kind)) << ", \"seed\": " << bo.seed;
    number("routine_s", cal.routine_duration_s);
    number("validation_s", cal.validation_duration_s);
    number("umbmark_before_m", cal.umbmark_before_m);
    number("umbmark_after_m", cal.umbmark_after_m);
    number("residual_position_rms_m", cal.residual_position_rms_m);
    number("residual_heading_rms_rad", cal.residual_heading_rms_rad);
    o << ", \"squares\": [";
    bool first = true;
    for (const auto* phase : {&cal_run, &check_run}) {
      for (const host::SquareRun& q : phase->squares) {
        o << (first ? "" : ", ") << "{\"phase\": \"" << (phase == &cal_run ? "before" : "after")
          << "\", \"direction\": \""
          << (q.direction == host::SquareDirection::kClockwise ? "cw" : "ccw") << "\"";
        number("error_x_m", q.error_x_m);
        number("error_y_m", q.error_y_m);
        o << "}";
        first = false;
      }
    }
    o << "]";
    o << ", \"fit_iterations\": " << fit.iterations
      << ", \"converged\": " << (fit.converged ? "true" : "false") << ", \"parameters\": [";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const TruthRow& r = rows[i];
      o << (i ? ", " : "") << "{\"name\": " << jsonString(r.name)
        << ", \"unit\": " << jsonString(r.unit);
      number("estimate", r.estimate);
      number("sigma", r.sigma);
      number("true", r.truth);
      number("z", r.sigma > 0.0 ? (r.estimate - r.truth) / r.sigma : NAN);
      o << "}";
    }
    o << "]}\n";
    return 0;
  }
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "omni calibrate: wrote " << out_path << "\n"
            << "  routine " << cal.routine_duration_s << " s, validation "
            << cal.validation_duration_s << " s of robot time\n"
            << "  UMBmark E_max,syst: " << cal.umbmark_before_m * 1000.0 << " mm with "
            << nominal.robot_file << "'s values, " << cal.umbmark_after_m * 1000.0
            << " mm calibrated\n"
            << std::setprecision(3) << "  residuals at the measured poses: position "
            << cal.residual_position_rms_m * 1000.0 << " mm rms, heading "
            << radToDeg(cal.residual_heading_rms_rad) << " deg rms\n";
  if (!rows.empty()) {
    std::cout << "  simulator truth (estimate +- 1 sigma, true value, z):\n";
    for (const TruthRow& r : rows) {
      std::cout << "    " << std::left << std::setw(28) << r.name << std::right
                << std::setprecision(7) << std::setw(14) << r.estimate << " +- "
                << std::setprecision(2) << std::scientific << r.sigma << std::fixed
                << std::setprecision(7) << std::setw(14) << r.truth << std::setprecision(2)
                << std::setw(8) << (r.sigma > 0.0 ? (r.estimate - r.truth) / r.sigma : NAN) << "  "
                << r.unit << "\n";
    }
  }
  return 0;
}

}  // namespace cli
}  // namespace omni
