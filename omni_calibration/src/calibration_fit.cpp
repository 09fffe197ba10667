/// @file calibration_fit.cpp
/// @brief The batch fits of omni_calibration/calibration_fit.hpp (docs/calibration.md
///        derives the model and the observability argument).
#include "omni_calibration/calibration_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "omni_core/angles.hpp"
#include "omni_core/imu_attitude.hpp"
#include "omni_core/pose_estimator.hpp"

namespace omni {
namespace host {

namespace {

constexpr int kParams = 10;  // per follower: diameter (relative), direction, lever arm; gyro scale
constexpr int kResidualsPerSegment = 4;

using ParamVector = Eigen::Matrix<double, kParams, 1>;
using ParamMatrix = Eigen::Matrix<double, kParams, kParams>;

/// Finite-difference steps: small against each parameter's plausible error,
/// large against the replay's rounding.
constexpr std::array<double, 3> kStepFollower{1e-6, 1e-6, 1e-7};  // [-], [rad], [m]
constexpr double kStepGyroScale = 1e-6;

double paramStep(int i) {
  return i == 9 ? kStepGyroScale : kStepFollower[static_cast<std::size_t>(i % 3)];
}

/// The host configuration a parameter vector stands for.
HostConfig configFor(const HostConfig& nominal, const ParamVector& theta) {
  HostConfig h = nominal;
  for (int k = 0; k < kNumFollowers; ++k) {
    const FollowerEncoderGeometry& g = nominal.followers[static_cast<std::size_t>(k)];
    FollowerCalibration c = observableFollower(g);
    const Eigen::Index i = 3 * static_cast<Eigen::Index>(k);
    c.diameter_m.value = g.wheel_diameter_m * (1.0 + theta[i]);
    c.direction_rad.value += theta[i + 1];
    c.lever_arm_m.value += theta[i + 2];
    h.followers[static_cast<std::size_t>(k)] = calibratedFollower(g, c);
  }
  h.estimator.followers = h.followers;
  h.estimator.gyro_z_scale = nominal.estimator.gyro_z_scale * (1.0 + theta[9]);
  return h;
}

/// The residual kinds, each with its own sigma: a translating segment's
/// position error along and across its travel (slip and diameter errors
/// show along, heading errors across), a closed segment's (spin, square)
/// position error (squares apart from spins in place: a square's grows with
/// its 4 m of travel, a spin's does not), and the driving heading and the followers' heading. The
/// heading errors are dominated by the gyro-bias error integrated over the
/// leg (and, for the followers, by slip accumulated over it), so their sigma
/// is a rate [rad/s] times the leg's duration: one rate per kind, estimated
/// from every leg at once.
enum Kind : int { kAlong = 0, kAcross, kClosed, kSpin, kYaw, kYawFollowers, kKinds };
using GroupSigmas = std::array<double, kKinds>;

/// A segment that moves the robot by more than this is "translating" [m].
constexpr double kTranslatingM = 0.05;

/// Whether segment j (points j to j + 1) is one of the record's spins.
bool isSpin(const CalibrationRecord& rec, std::size_t j) {
  const std::size_t a = rec.points[j].sample_index;
  const std::size_t b = rec.points[j + 1].sample_index;
  for (const SampleRange& r : rec.spins) {
    if (r.first > a && r.last <= b) return true;
  }
  return false;
}

/// Each residual of each segment with its kind, in the order of weighted().
struct SplitResidual {
  double value = 0.0;  ///< already divided by `scale`
  Kind kind = kAlong;
};

std::vector<SplitResidual> split(const std::vector<SegmentResidual>& res,
                                 const CalibrationRecord& rec) {
  std::vector<SplitResidual> out;
  out.reserve(res.size() * kResidualsPerSegment);
  for (std::size_t j = 0; j < res.size(); ++j) {
    const Pose2& a = rec.points[j].pose;
    const Pose2& b = rec.points[j + 1].pose;
    const double dx = b.x_m - a.x_m;
    const double dy = b.y_m - a.y_m;
    const double len = std::hypot(dx, dy);
    const SegmentResidual& r = res[j];
    // Heading residuals per second of the leg (at least one second, so a
    // short leg is not given an implausibly tight sigma).
    const double duration_s = rec.samples[rec.points[j + 1].sample_index].stamp_s -
                              rec.samples[rec.points[j].sample_index].stamp_s;
    const double per_s = 1.0 / std::max(duration_s, 1.0);
    if (len > kTranslatingM) {
      const double ux = dx / len;
      const double uy = dy / len;
      out.push_back({r.dx_m * ux + r.dy_m * uy, kAlong});
      out.push_back({-r.dx_m * uy + r.dy_m * ux, kAcross});
    } else {
      const Kind k = isSpin(rec, j) ? kSpin : kClosed;
      out.push_back({r.dx_m, k});
      out.push_back({r.dy_m, k});
    }
    out.push_back({r.dyaw_rad * per_s, kYaw});
    out.push_back({r.dyaw_followers_rad * per_s, kYawFollowers});
  }
  return out;
}

Eigen::VectorXd weighted(const std::vector<SegmentResidual>& res, const CalibrationRecord& rec,
                         const GroupSigmas& s) {
  const std::vector<SplitResidual> parts = split(res, rec);
  Eigen::VectorXd r(static_cast<Eigen::Index>(parts.size()));
  for (std::size_t i = 0; i < parts.size(); ++i) {
    r[static_cast<Eigen::Index>(i)] = parts[i].value / s[static_cast<std::size_t>(parts[i].kind)];
  }
  return r;
}

Eigen::VectorXd residualVector(const HostConfig& nominal, const CalibrationRecord& rec,
                               const ParamVector& theta, const GroupSigmas& s) {
  return weighted(replayResiduals(configFor(nominal, theta), rec), rec, s);
}

Eigen::MatrixXd jacobian(const HostConfig& nominal, const CalibrationRecord& rec,
                         const ParamVector& theta, const GroupSigmas& s,
                         const Eigen::VectorXd& r0) {
  Eigen::MatrixXd j(r0.size(), kParams);
  for (int i = 0; i < kParams; ++i) {
    ParamVector t = theta;
    const double h = paramStep(i);
    t[i] += h;
    j.col(i) = (residualVector(nominal, rec, t, s) - r0) / h;
  }
  return j;
}

struct LmOutcome {
  ParamVector theta = ParamVector::Zero();
  ParamMatrix information = ParamMatrix::Zero();  // J^T J at the solution (weighted)
  int iterations = 0;
  bool converged = false;
};

/// Levenberg-Marquardt on the weighted residuals, from theta0.
LmOutcome levenbergMarquardt(const HostConfig& nominal, const CalibrationRecord& rec,
                             const ParamVector& theta0, const GroupSigmas& s, int max_iterations) {
  LmOutcome out;
  out.theta = theta0;
  Eigen::VectorXd r = residualVector(nominal, rec, out.theta, s);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it) {
    out.iterations = it + 1;
    const Eigen::MatrixXd j = jacobian(nominal, rec, out.theta, s, r);
    const ParamMatrix h = j.transpose() * j;
    const ParamVector g = j.transpose() * r;
    out.information = h;
    bool improved = false;
    ParamVector delta = ParamVector::Zero();
    while (lambda < 1e12) {
      ParamMatrix damped = h;
      damped.diagonal() += lambda * h.diagonal();
      delta = -damped.ldlt().solve(g);
      const ParamVector trial = out.theta + delta;
      const Eigen::VectorXd r_trial = residualVector(nominal, rec, trial, s);
      const double cost_trial = r_trial.squaredNorm();
      if (std::isfinite(cost_trial) && cost_trial <= cost) {
        out.theta = trial;
        r = r_trial;
        const double drop = cost - cost_trial;
        cost = cost_trial;
        lambda = std::max(lambda * 0.1, 1e-9);
        improved = true;
        // Converged when the step is far below every parameter's resolution
        // or the cost no longer falls.
        bool tiny = true;
        for (int i = 0; i < kParams; ++i) tiny = tiny && std::abs(delta[i]) < 1e-3 * paramStep(i);
        if (tiny || drop < 1e-10 * std::max(cost, 1.0)) out.converged = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) {
      out.converged = true;  // no step lowers the cost: at the minimum to rounding
    }
    if (out.converged) break;
  }
  const Eigen::MatrixXd j = jacobian(nominal, rec, out.theta, s, r);
  out.information = j.transpose() * j;
  return out;
}

/// Per-kind RMS of the residuals, corrected for the degrees of freedom the
/// fit used up (n_total / (n_total - p)), never below a floor that keeps
/// an exact fit (the ideal simulator) from giving zero sigmas. A kind with
/// no residual keeps its prior.
GroupSigmas groupSigmas(const std::vector<SegmentResidual>& res, const CalibrationRecord& rec,
                        const GroupSigmas& prior, const GroupSigmas& floor) {
  const std::vector<SplitResidual> parts = split(res, rec);
  const double n_total = static_cast<double>(parts.size());
  const double dof_factor = n_total / std::max(n_total - kParams, 1.0);
  GroupSigmas sum{};
  std::array<double, kKinds> count{};
  for (const SplitResidual& p : parts) {
    sum[static_cast<std::size_t>(p.kind)] += p.value * p.value;
    count[static_cast<std::size_t>(p.kind)] += 1.0;
  }
  GroupSigmas s = prior;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (count[k] > 0.0) s[k] = std::max(std::sqrt(sum[k] / count[k] * dof_factor), floor[k]);
  }
  return s;
}

void checkRecord(const CalibrationRecord& rec) {
  if (rec.samples.empty()) throw std::invalid_argument("calibration fit: no samples recorded");
  if (rec.points.size() < 4) {
    throw std::invalid_argument("calibration fit: " + std::to_string(rec.points.size()) +
                                " measured poses; at least 4 (start + 3 segments) are needed");
  }
  for (std::size_t j = 0; j < rec.points.size(); ++j) {
    if (rec.points[j].sample_index >= rec.samples.size() ||
        (j > 0 && rec.points[j].sample_index <= rec.points[j - 1].sample_index)) {
      throw std::invalid_argument(
          "calibration fit: measured pose " + std::to_string(j) + " has sample index " +
          std::to_string(rec.points[j].sample_index) + ", out of order or past the " +
          std::to_string(rec.samples.size()) + " samples");
    }
  }
}

}  // namespace

std::vector<SegmentResidual> replayResiduals(const HostConfig& host, const CalibrationRecord& rec) {
  PoseEstimatorConfig follower_only = host.estimator;
  follower_only.gyro_weight = 0.0;
  PoseEstimator drive(host.estimator);
  PoseEstimator followers(follower_only);
  std::vector<SegmentResidual> out;
  out.reserve(rec.points.size());
  bool first = true;
  double last_stamp_s = 0.0;
  std::size_t next = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < rec.samples.size() && next < rec.points.size(); ++i) {
    const RecordedSample& s = rec.samples[i];
    // As BaseController::update: dt from the stamps, 0 on the first sample
    // after a reset, when no gyro rate is used.
    const double dt = first ? 0.0 : s.stamp_s - last_stamp_s;
    first = false;
    last_stamp_s = s.stamp_s;
    const double gz = (s.imu_valid && dt > 0.0) ? s.imu.gyro_rad_s[2] : nan;
    const PoseEstimate e = drive.update(s.follower_counts, gz, std::nullopt, dt, s.held_still);
    const PoseEstimate f = followers.update(s.follower_counts, gz, std::nullopt, dt, s.held_still);
    if (i != rec.points[next].sample_index) continue;
    const Pose2& m = rec.points[next].pose;
    if (next > 0) {
      out.push_back(SegmentResidual{m.x_m - e.pose.x_m, m.y_m - e.pose.y_m,
                                    angleDifference(m.yaw_rad, e.pose.yaw_rad),
                                    angleDifference(m.yaw_rad, f.pose.yaw_rad)});
    }
    drive.reset(m);
    followers.reset(m);
    first = true;
    ++next;
  }
  return out;
}

/// Accelerometer level: mean reading over the standstill, its roll and
/// pitch, and their sigmas from the per-axis standard error of the mean.
void fitAccelerometerLevel(const CalibrationRecord& rec, Calibration& cal) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  double n = 0.0;
  for (std::size_t i = rec.standstill.first; i <= rec.standstill.last && i < rec.samples.size();
       ++i) {
    const RecordedSample& s = rec.samples[i];
    if (!s.imu_valid) continue;
    const Eigen::Vector3d a(s.imu.accel_m_s2[0], s.imu.accel_m_s2[1], s.imu.accel_m_s2[2]);
    sum += a;
    sum_sq += a.cwiseProduct(a);
    n += 1.0;
  }
  if (n < 10.0) {
    throw std::invalid_argument("calibration fit: " + std::to_string(static_cast<int>(n)) +
                                " accelerometer samples at standstill; at least 10 are needed");
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d var = (sum_sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0) * n / (n - 1.0);
  const Eigen::Vector3d sem = (var / n).cwiseSqrt();
  const TiltAngles t = tiltFromAccel(mean);
  // First-order propagation with a numerical gradient (the formulas are smooth here).
  double var_roll = 0.0;
  double var_pitch = 0.0;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d a = mean;
    const double h = 1e-6 * std::max(1.0, mean.norm());
    a[k] += h;
    const TiltAngles tk = tiltFromAccel(a);
    var_roll += std::pow((tk.roll_rad - t.roll_rad) / h * sem[k], 2);
    var_pitch += std::pow((tk.pitch_rad - t.pitch_rad) / h * sem[k], 2);
  }
  cal.accel_roll_rad = Estimate{t.roll_rad, std::sqrt(var_roll)};
  cal.accel_pitch_rad = Estimate{t.pitch_rad, std::sqrt(var_pitch)};
}

/// Magnetometer: fits the ellipse |W (m - c)| = 1 to the horizontal
/// readings of the level spins (Gauss-Newton, analytic Jacobian). c is the
/// horizontal hard iron, W / sqrt(det W) the soft-iron correction (area
/// kept; the rotation left in it is a constant heading offset, which the
/// compass's start alignment removes).
std::size_t fitMagnetometer(const CalibrationRecord& rec, Calibration& cal,
                            double* residual_rms_t) {
  std::vector<Eigen::Vector2d> m;
  for (const SampleRange& r : rec.spins) {
    for (std::size_t i = r.first; i <= r.last && i < rec.samples.size(); ++i) {
      const RecordedSample& s = rec.samples[i];
      if (s.imu_valid) m.emplace_back(s.imu.mag_tesla[0], s.imu.mag_tesla[1]);
    }
  }
  cal.mag_calibrated = false;
  if (m.size() < 50) return m.size();
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : m) c += p;
  c /= static_cast<double>(m.size());
  double radius = 0.0;
  for (const auto& p : m) radius += (p - c).norm();
  radius /= static_cast<double>(m.size());
  if (!(radius > 0.0)) return m.size();
  Eigen::Matrix<double, 5, 1> q;
  q << c.x(), c.y(), 1.0 / radius, 0.0, 1.0 / radius;
  const auto n = static_cast<Eigen::Index>(m.size());
  Eigen::VectorXd r(n);
  Eigen::Matrix<double, Eigen::Dynamic, 5> j(n, 5);
  auto evaluate = [&](const Eigen::Matrix<double, 5, 1>& qq) {
    const Eigen::Vector2d cc(qq[0], qq[1]);
    Eigen::Matrix2d w;
    w << qq[2], qq[3], qq[3], qq[4];
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector2d d = m[static_cast<std::size_t>(i)] - cc;
      const Eigen::Vector2d u = w * d;
      const double rho = u.norm();
      r[i] = rho - 1.0;
      const Eigen::Vector2d dc = -(w.transpose() * u) / rho;
      j(i, 0) = dc.x();
      j(i, 1) = dc.y();
      j(i, 2) = u.x() * d.x() / rho;
      j(i, 3) = (u.x() * d.y() + u.y() * d.x()) / rho;
      j(i, 4) = u.y() * d.y() / rho;
    }
  };
  for (int it = 0; it < 50; ++it) {
    evaluate(q);
    const Eigen::Matrix<double, 5, 1> step = (j.transpose() * j).ldlt().solve(-(j.transpose() * r));
    q += step;
    if (step.cwiseAbs().maxCoeff() < 1e-12 * q.cwiseAbs().maxCoeff()) break;
  }
  evaluate(q);
  const double dof = std::max(static_cast<double>(n) - 5.0, 1.0);
  const double s2 = r.squaredNorm() / dof;
  const Eigen::Matrix<double, 5, 5> cov = s2 * (j.transpose() * j).inverse();
  Eigen::Matrix2d w;
  w << q[2], q[3], q[3], q[4];
  const double det = w.determinant();
  if (!(det > 0.0)) return m.size();
  const Eigen::Matrix2d soft = w / std::sqrt(det);
  // Sigmas of S's elements: first-order propagation of the (w11, w12, w22)
  // block of the covariance through S = W / sqrt(det W), numerically.
  Eigen::Matrix<double, 4, 3> ds;
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix<double, 5, 1> qk = q;
    const double h = 1e-7 * std::max(1.0, std::abs(q[2 + k]));
    qk[2 + k] += h;
    Eigen::Matrix2d wk;
    wk << qk[2], qk[3], qk[3], qk[4];
    const Eigen::Matrix2d sk = wk / std::sqrt(wk.determinant());
    ds.col(k) << (sk(0, 0) - soft(0, 0)) / h, (sk(0, 1) - soft(0, 1)) / h,
        (sk(1, 0) - soft(1, 0)) / h, (sk(1, 1) - soft(1, 1)) / h;
  }
  const Eigen::Matrix4d soft_cov = ds * cov.block<3, 3>(2, 2) * ds.transpose();
  cal.mag_hard_iron_t = {Estimate{q[0], std::sqrt(cov(0, 0))},
                         Estimate{q[1], std::sqrt(cov(1, 1))}};
  cal.mag_soft_iron = {soft(0, 0), soft(0, 1), soft(1, 0), soft(1, 1)};
  for (int k = 0; k < 4; ++k) {
    cal.mag_soft_iron_sigma[static_cast<std::size_t>(k)] = std::sqrt(std::max(soft_cov(k, k), 0.0));
  }
  cal.mag_calibrated = true;
  // Radial residual in tesla: the unit circle's residual times the field.
  if (residual_rms_t != nullptr) *residual_rms_t = std::sqrt(s2) / std::sqrt(det);
  return m.size();
}

FitResult fitCalibration(const HostConfig& nominal, const CalibrationRecord& rec,
                         const FitOptions& options) {
  checkRecord(rec);
  if (!(options.position_sigma_m > 0.0) || !(options.heading_sigma_rad > 0.0)) {
    throw std::invalid_argument("calibration fit: prior sigmas must be > 0");
  }
  FitResult out;
  out.residuals_nominal = replayResiduals(nominal, rec);

  // Pass 1 with the prior sigmas; pass 2 with each kind's sigma from its own
  // residuals, so the covariance states what the data actually scatter by.
  // The floors (a tenth of the priors) only matter for a noise-free plant.
  const double p = options.position_sigma_m;
  const double h = options.heading_sigma_rad;
  // Heading priors as a rate: the measurement's sigma over a 10 s leg.
  const GroupSigmas prior{p, p, p, p, h / 10.0, h / 10.0};
  GroupSigmas floor{};
  for (std::size_t k = 0; k < floor.size(); ++k) floor[k] = 0.1 * prior[k];
  LmOutcome lm =
      levenbergMarquardt(nominal, rec, ParamVector::Zero(), prior, options.max_iterations);
  const GroupSigmas posterior =
      groupSigmas(replayResiduals(configFor(nominal, lm.theta), rec), rec, prior, floor);
  lm = levenbergMarquardt(nominal, rec, lm.theta, posterior, options.max_iterations);

  const Eigen::FullPivLU<ParamMatrix> lu(lm.information);
  if (lu.rank() < kParams || lu.rcond() < 1e-14) {
    std::ostringstream s;
    s << "calibration fit: the routine's data do not determine all " << kParams
      << " parameters (information rank " << lu.rank() << ", rcond " << lu.rcond()
      << "); the routine needs runs along body x and y and turns in place";
    throw std::invalid_argument(s.str());
  }
  const ParamMatrix cov = lm.information.inverse();
  out.iterations = lm.iterations;
  out.converged = lm.converged;

  Calibration& cal = out.calibration;
  cal.nominal_followers = nominal.followers;
  const HostConfig fitted = configFor(nominal, lm.theta);
  for (int k = 0; k < kNumFollowers; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    FollowerCalibration c = observableFollower(fitted.followers[ku]);
    const Eigen::Index i = 3 * static_cast<Eigen::Index>(k);
    c.diameter_m.sigma = nominal.followers[ku].wheel_diameter_m * std::sqrt(cov(i, i));
    c.direction_rad.sigma = std::sqrt(cov(i + 1, i + 1));
    c.lever_arm_m.sigma = std::sqrt(cov(i + 2, i + 2));
    cal.followers[ku] = c;
  }
  cal.gyro_z_scale = Estimate{fitted.estimator.gyro_z_scale,
                              nominal.estimator.gyro_z_scale * std::sqrt(cov(9, 9))};
  out.residuals = replayResiduals(fitted, rec);
  double pos = 0.0;
  double yaw = 0.0;
  for (const SegmentResidual& r : out.residuals) {
    pos += r.dx_m * r.dx_m + r.dy_m * r.dy_m;
    yaw += r.dyaw_rad * r.dyaw_rad;
  }
  const double segments = static_cast<double>(out.residuals.size());
  cal.residual_position_rms_m = std::sqrt(pos / segments);
  cal.residual_heading_rms_rad = std::sqrt(yaw / segments);

  fitAccelerometerLevel(rec, cal);
  out.mag_samples = fitMagnetometer(rec, cal, &out.mag_residual_rms_t);
  return out;
}

}  // namespace host
}  // namespace omni
