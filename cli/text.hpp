#pragma once
// Text helpers shared by the commands' tables and XML (cli/ only).
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <string>

namespace cfplan::cli {

/// A number for a table: `precision` significant digits; "inf", "-inf" and "nan" spelled out.
inline std::string fmt(double v, int precision = 4) {
  if (std::isnan(v)) return "nan";
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-inf";
  // What `stream << setprecision(precision) << v` prints (the standard defines it as %g),
  // without a stream per number: a check prints hundreds of them.
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", precision, v);
  return text;
}

/// Text for an XML attribute or element (JUnit): the five entities, and control
/// characters (not allowed in XML 1.0) as spaces.
inline std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += static_cast<unsigned char>(ch) < 0x20 && ch != '\n' && ch != '\t' ? ' ' : ch;
    }
  }
  return o;
}

}  // namespace cfplan::cli
