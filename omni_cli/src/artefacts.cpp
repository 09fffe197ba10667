// The CSV artefact of `omni run --out`: each trial's rows, streamed while it
// runs (the SVG plot of a file's first trial: plot_figure.cpp).
#include <cctype>
#include <cmath>
#include <string>

#include "omni_cli/report.hpp"
#include "svg_doc.hpp"

#include "omni_core/angles.hpp"
#include "omni_core/units.hpp"

namespace omni {
namespace cli {

std::string artefactStem(const std::string& route_name) {
  std::string base = route_name.empty() ? std::string("route") : route_name;
  for (char& c : base) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  }
  return base;
}

CsvArtefact::CsvArtefact(const std::string& path, const RunResult& r) : file_(path) {
  file_.write("# " + oneLine(r.name) + ": mode " + r.mode + ", noise " + oneLine(r.noise) +
              ", seed " + std::to_string(r.seed) + ", estimator " + r.estimator +
              "; route frame, metres, degrees, rad/s\n");
  // tracking_error_m: |true position - the moving reference point| (the
  // report's cross-track error is to the nearest point of the polyline).
  file_.write(
      "t_s,ref_x_m,ref_y_m,ref_heading_deg,true_x_m,true_y_m,true_heading_deg,est_x_m,est_y_m,"
      "est_heading_deg,other_est_x_m,other_est_y_m,other_est_heading_deg,"
      "setpoint1_rad_s,setpoint2_rad_s,setpoint3_rad_s,setpoint4_rad_s,"
      "speed1_rad_s,speed2_rad_s,speed3_rad_s,speed4_rad_s,tracking_error_m\n");
  buf_.reserve(1 << 16);
}

void CsvArtefact::add(const RunRow& row) {
  const double values[] = {row.t_s,
                           row.reference.x_m,
                           row.reference.y_m,
                           radToDeg(row.reference.yaw_rad),
                           row.truth.x_m,
                           row.truth.y_m,
                           radToDeg(row.truth.yaw_rad),
                           row.estimate.x_m,
                           row.estimate.y_m,
                           radToDeg(row.estimate.yaw_rad),
                           row.other_estimate.x_m,
                           row.other_estimate.y_m,
                           radToDeg(row.other_estimate.yaw_rad)};
  bool first = true;
  for (double v : values) {
    if (!first) buf_ += ',';
    first = false;
    appendNumber(buf_, v);
  }
  for (double v : row.setpoint_rad_s) {
    buf_ += ',';
    appendNumber(buf_, v);
  }
  for (double v : row.wheel_speed_rad_s) {
    buf_ += ',';
    appendNumber(buf_, v);
  }
  buf_ += ',';
  appendNumber(buf_,
               std::hypot(row.truth.x_m - row.reference.x_m, row.truth.y_m - row.reference.y_m));
  buf_ += '\n';
  if (buf_.size() > (1 << 15)) {
    file_.write(buf_);
    buf_.clear();
  }
}

std::string CsvArtefact::close() {
  file_.write(buf_);
  buf_.clear();
  file_.commit();
  return file_.path();
}

}  // namespace cli
}  // namespace omni
