/// @file report.hpp
/// @brief The run report: a table beside the paper's published numbers
///        (report_text.cpp), JSON (report_json.cpp), and the CSV/plot
///        artefacts of --out (artefacts.cpp).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "omni_config/output_file.hpp"
#include "omni_cli/runner.hpp"

namespace omni {
namespace cli {

/// What the paper reported for one of its four tests (Sec. IV.B, V).
struct PaperFigures {
  std::string test;  ///< "square", "triangle", ...
  std::optional<double> max_abs_error_x_m;
  std::optional<double> max_abs_error_y_m;
  std::optional<double> final_position_error_m;
  std::optional<double> final_heading_error_deg;
  std::string note;
};

/// The paper's figures for a route, recognised by its file name or `name`.
std::optional<PaperFigures> paperFiguresFor(const RunResult& r);

/// Results of one file over one or more trials (seeds).
struct FileResults {
  std::vector<RunResult> trials;
  const RunResult& first() const { return trials.front(); }
};

/// Human-readable report (stdout).
void printReport(std::ostream& out, const std::vector<FileResults>& files);

/// One JSON object per file; an array when several files were given. With
/// several trials the metric keys hold the worst trial, and "trials" lists
/// every trial.
void printJson(std::ostream& out, const std::vector<FileResults>& files);

/// File stem of a route's artefacts: its name with every character other
/// than letters, digits, '-' and '_' replaced by '_'.
std::string artefactStem(const std::string& route_name);

/// DIR/<stem>.csv of one trial, written row by row while it runs (nothing is
/// kept in memory) and renamed into place by close(). Throws config::WriteError.
class CsvArtefact {
 public:
  CsvArtefact(const std::string& path, const RunResult& header);
  void add(const RunRow& row);
  /// Returns the path written.
  std::string close();

 private:
  config::OutputFile file_;
  std::string buf_;
};

/// The figure of one run as SVG text (docs/plots.md): the path against the
/// route polyline `route` (referencePolyline) with the deviation magnified
/// and coloured by the cross-track error; the tracking error and the
/// estimate's error over time in panels of their own, with the paper's
/// figures for the routes it measured. Without ground truth (serial) only the
/// path, and a note. Written directly (no plotting program, no generated
/// script); text from the route is escaped for XML.
std::string svgPlot(const RunResult& run, const std::vector<RunRow>& rows,
                    const std::vector<Pose2>& route);
/// DIR/<stem>.svg: svgPlot written through config::OutputFile. Throws config::WriteError.
std::string writeSvgPlot(const std::string& path, const RunResult& run,
                         const std::vector<RunRow>& rows, const std::vector<Pose2>& route);

/// A JSON number that reads back to the same double (shortest round-trip
/// form); null for NaN and infinities, which JSON does not have.
std::string jsonNumber(double v);
/// A JSON string literal of `v`: quotes, backslashes and control characters escaped.
std::string jsonString(const std::string& v);
/// A JSON array of the `n` numbers at `v` (each as jsonNumber).
std::string jsonArray(const double* v, int n);

}  // namespace cli
}  // namespace omni
