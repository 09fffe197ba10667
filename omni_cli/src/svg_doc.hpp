// The few SVG elements the plots of `omni run --out` are drawn with, written
// as text (no plotting program, no generated script). Every string from the
// user (a route's name) goes through xmlText.
#pragma once

#include <string>
#include <vector>

namespace omni {
namespace cli {

/// One line of text for a comment or a label: control characters become spaces.
std::string oneLine(const std::string& s);
/// `s` on one line with & < > " ' escaped for XML text and attribute values.
std::string xmlText(const std::string& s);
/// `v` with 7 significant digits (the CSV's and the SVG's coordinates).
void appendNumber(std::string& out, double v);

/// A pixel point; y grows downwards as in SVG.
struct Px {
  double x = 0.0;
  double y = 0.0;
};

/// A pixel box: left, top, width, height.
struct Box {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;
};

/// Text at (x, y); anchor "start" | "middle" | "end"; `attrs` holds extra
/// trusted attributes (fill, font-weight, transform), `text` is escaped.
void svgText(std::string& out, Px at, const std::string& text, const char* anchor = "start",
             double font_px = 12.0, const std::string& attrs = "");
/// A straight line with a trusted style ("stroke=... stroke-width=...").
void svgLine(std::string& out, Px a, Px b, const std::string& style);
void svgRect(std::string& out, const Box& b, const std::string& style);
/// An open polyline; nothing for fewer than two points.
void svgPolyline(std::string& out, const std::vector<Px>& points, const std::string& style);
/// A marker centred on `at`: "circle", "diamond" or "square", `r` its half size.
void svgMarker(std::string& out, Px at, const char* shape, double r, const std::string& style);

}  // namespace cli
}  // namespace omni
