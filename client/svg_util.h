#pragma once
// Small helpers shared by the hand-written SVG figures (svg_plot, svg_animate, svg_surface).

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

namespace geodesic::cli {

/// Text and attribute values with &, <, > and " escaped.
inline std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// A coordinate in pixels, two decimals.
inline std::string Px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

/// Writes text to path. On failure returns false and sets *error ("cannot write plot.svg: No
/// such file or directory").
inline bool WriteTextFile(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (file) {
    file << text;
    file.close();
  }
  if (!file) {
    *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace geodesic::cli
