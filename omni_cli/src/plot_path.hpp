// The path panel of `omni run --out`: the route dashed, the ground truth's
// deviation from it magnified (a 1 cm error is invisible at the scale of a
// 1.2 m square) and coloured by the cross-track error, with a colour bar.
// Without ground truth (serial) it shows the estimate, unmagnified.
#pragma once

#include <string>
#include <vector>

#include "plot_data.hpp"
#include "svg_doc.hpp"

namespace omni {
namespace cli {

/// The round magnification (1, 2 or 5 x 10^k, 1 to 1000) at which the
/// largest deviation spans at most 10 % of the route's size.
double deviationScale(double max_deviation_m, double route_size_m);

/// The panel in `box` (square), its colour bar to the right of it.
void drawPathPanel(std::string& out, const Box& box, const std::vector<RunRow>& rows,
                   const std::vector<Pose2>& route, const PlotData& d, bool has_truth);

}  // namespace cli
}  // namespace omni
