/// @file report.hpp
/// @brief The run report: a table beside the paper's published numbers, JSON,
///        and the CSV/plot artefacts of --out.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "omni_cli/runner.hpp"

namespace omni {
namespace cli {

/// What the paper reported for one of its four tests (Sec. IV.B, V).
struct PaperFigures {
  std::string test;                          ///< "square", "triangle", ...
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

/// Writes DIR/<name>[-seedN].csv and, with gnuplot present, DIR/<name>.svg
/// (path and error over time). Returns the files written.
std::vector<std::string> writeArtefacts(const std::string& dir, const FileResults& file);

}  // namespace cli
}  // namespace omni
