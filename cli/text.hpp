#pragma once
// Text helpers shared by the commands' tables and XML (cli/ only).
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace cfplan::cli {

/// A number for a table: `precision` significant digits; "inf", "-inf" and "nan" spelled out.
inline std::string fmt(double v, int precision = 4) {
  if (std::isnan(v)) return "nan";
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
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
