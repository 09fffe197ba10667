// SVG elements as text: escaping, numbers, text, lines, boxes, markers.
#include "svg_doc.hpp"

#include <cstdio>

namespace omni {
namespace cli {

std::string oneLine(const std::string& s) {
  std::string o = s;
  for (char& c : o) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return o;
}

std::string xmlText(const std::string& s) {
  std::string o;
  for (char c : oneLine(s)) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

void appendNumber(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  out += buf;
}

namespace {

/// A pixel coordinate: one decimal is finer than any screen.
std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

void svgText(std::string& out, Px at, const std::string& text, const char* anchor, double font_px,
             const std::string& attrs) {
  out += "<text x=\"" + px(at.x) + "\" y=\"" + px(at.y) + "\" text-anchor=\"" + anchor +
         "\" font-size=\"" + px(font_px) + "\"" + (attrs.empty() ? "" : " " + attrs) + ">" +
         xmlText(text) + "</text>\n";
}

void svgLine(std::string& out, Px a, Px b, const std::string& style) {
  out += "<line x1=\"" + px(a.x) + "\" y1=\"" + px(a.y) + "\" x2=\"" + px(b.x) + "\" y2=\"" +
         px(b.y) + "\" " + style + "/>\n";
}

void svgRect(std::string& out, const Box& b, const std::string& style) {
  out += "<rect x=\"" + px(b.x) + "\" y=\"" + px(b.y) + "\" width=\"" + px(b.w) + "\" height=\"" +
         px(b.h) + "\" " + style + "/>\n";
}

void svgPolyline(std::string& out, const std::vector<Px>& points, const std::string& style) {
  if (points.size() < 2) return;
  out += "<polyline fill=\"none\" " + style + " points=\"";
  for (const Px& p : points) out += px(p.x) + "," + px(p.y) + " ";
  out.back() = '"';
  out += "/>\n";
}

void svgMarker(std::string& out, Px at, const char* shape, double r, const std::string& style) {
  const std::string s(shape);
  if (s == "circle") {
    out += "<circle cx=\"" + px(at.x) + "\" cy=\"" + px(at.y) + "\" r=\"" + px(r) + "\" " + style +
           "/>\n";
  } else if (s == "diamond") {
    out += "<polygon points=\"" + px(at.x) + "," + px(at.y - r) + " " + px(at.x + r) + "," +
           px(at.y) + " " + px(at.x) + "," + px(at.y + r) + " " + px(at.x - r) + "," + px(at.y) +
           "\" " + style + "/>\n";
  } else {
    svgRect(out, Box{at.x - r, at.y - r, 2 * r, 2 * r}, style);
  }
}

}  // namespace cli
}  // namespace omni
