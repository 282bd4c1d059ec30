#include "export/timed_points.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/trajectory.hpp"

namespace cfplan::firmware {
namespace {

constexpr double kMinTimeStep_s = 1e-6;
const char* const kFieldNames[5] = {"t", "x", "y", "z", "yaw"};

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool isBlank(std::string_view s) { return trim(s).empty(); }

std::string printable(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (char c : s.substr(0, kMax)) out += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) ? '?' : c;
  if (s.size() > kMax) out += "...";
  return out;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  if (sep == ' ') {  // tabs or runs of spaces
    std::size_t pos = 0;
    while (true) {
      pos = line.find_first_not_of(" \t\r", pos);
      if (pos == std::string_view::npos) break;
      const std::size_t end = std::min(line.find_first_of(" \t\r", pos), line.size());
      out.push_back(line.substr(pos, end - pos));
      pos = end;
    }
    return out;
  }
  std::size_t pos = 0;
  while (true) {
    const std::size_t at = line.find(sep, pos);
    const std::size_t end = at == std::string_view::npos ? line.size() : at;
    out.push_back(trim(line.substr(pos, end - pos)));
    if (at == std::string_view::npos) break;
    pos = at + 1;
  }
  while (!out.empty() && out.back().empty()) out.pop_back();  // a trailing separator
  return out;
}

char separatorOf(std::string_view header) {
  return header.find(',') != std::string_view::npos ? ',' : header.find(';') != std::string_view::npos ? ';' : ' ';
}

std::optional<double> number(std::string_view v) {
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) v = trim(v.substr(1, v.size() - 2));
  if (v.empty()) return std::nullopt;
  const char* first = v.data();
  const char* last = v.data() + v.size();
  if (*first == '+') ++first;
  double x = 0.0;
  const auto r = std::from_chars(first, last, x);
  if (r.ec != std::errc() || r.ptr != last) return std::nullopt;
  return x;
}

// The field a header name stands for (0 t, 1 x, 2 y, 3 z, 4 yaw), or -1.
int fieldOf(std::string_view name) {
  std::string n;
  for (char c : name) {
    if (c == '(' || c == '[') break;  // a unit
    if (c == ' ' || c == '"' || c == '\'' || c == '-' || c == '.' || c == '\t') continue;
    n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  for (const char* unit : {"_s", "_sec", "_m", "_rad"}) {
    const std::string u = unit;
    if (n.size() > u.size() && n.compare(n.size() - u.size(), u.size(), u) == 0) {
      n.resize(n.size() - u.size());
      break;
    }
  }
  std::erase(n, '_');
  if (n == "t" || n == "time" || n == "timestamp" || n == "times") return 0;
  for (int a = 0; a < 3; ++a) {
    const std::string c(1, static_cast<char>('x' + a));
    if (n == c || n == "p" + c || n == "pos" + c || n == "position" + c) return 1 + a;
  }
  if (n == "yaw" || n == "psi" || n == "heading") return 4;
  return -1;
}

}  // namespace

TimedPoints readTimedPoints(std::string_view text, const std::string& source) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  if (isBlank(text)) throw InputError(source + ": empty file, expected a header line `t,x,y,z[,yaw]` and one timed point per line");
  TimedPoints out;
  std::array<int, 5> column{-1, -1, -1, -1, -1};  // field -> column index
  std::size_t columns_needed = 0;
  char sep = ',';
  bool header_seen = false;
  std::size_t line_start = 0;
  for (std::size_t line_number = 1; line_start < text.size(); ++line_number) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string_view::npos) line_end = text.size();
    const std::string_view line = trim(text.substr(line_start, line_end - line_start));
    line_start = line_end + 1;
    const std::string where = source + ":" + std::to_string(line_number);
    if (line.empty()) continue;
    std::string_view body = line;
    if (line.front() == '#') {
      if (header_seen) continue;
      // "# t,x,y,z" as some exporters write it still names the columns; other comments are skipped.
      body = trim(line.substr(1));
      const std::vector<std::string_view> names = split(body, separatorOf(body));
      if (names.empty() || fieldOf(names.front()) != 0) continue;
    }
    if (!header_seen) {
      header_seen = true;
      sep = separatorOf(body);
      const std::vector<std::string_view> names = split(body, sep);
      bool numeric = !names.empty();
      for (std::string_view n : names) numeric = numeric && number(n).has_value();
      if (numeric) {
        if (names.size() != 4 && names.size() != 5) {
          throw InputError(where + ": expected a header line `t,x,y,z[,yaw]` (a line of " + std::to_string(names.size()) +
                           " numbers cannot be read as t,x,y,z[,yaw] without one)");
        }
        for (std::size_t f = 0; f < names.size(); ++f) column[f] = static_cast<int>(f);
        // no header: this line is the first point, read below
      } else {
        if (!names.empty() && names.front().substr(0, 8) == "duration") {
          throw InputError(where + ": this is a trajectory of polynomial pieces (`duration,x^0,...`), not timed points; `cfplan check` and "
                                   "`cfplan export` read it as it is");
        }
        for (std::size_t c = 0; c < names.size(); ++c) {
          const int f = fieldOf(names[c]);
          if (f < 0 || column[static_cast<std::size_t>(f)] >= 0) {
            out.ignored.emplace_back(names[c]);
            continue;
          }
          column[static_cast<std::size_t>(f)] = static_cast<int>(c);
        }
        for (int f = 0; f < 4; ++f) {
          if (column[static_cast<std::size_t>(f)] < 0) {
            throw InputError(where + ": the header `" + printable(body) + "` has no column " + kFieldNames[f] +
                             " (expected t,x,y,z[,yaw]; also read: time, timestamp, pos_x, x (m), ...)");
          }
        }
        for (int c : column) columns_needed = std::max(columns_needed, static_cast<std::size_t>(c + 1));
        continue;
      }
      for (int c : column) columns_needed = std::max(columns_needed, static_cast<std::size_t>(c + 1));
    }
    out.has_yaw = column[4] >= 0;
    const std::vector<std::string_view> fields = split(body, sep);
    TimedPoint p;
    for (int f = 0; f < 5; ++f) {
      const int c = column[static_cast<std::size_t>(f)];
      if (c < 0) continue;
      const std::string at = where + ": point " + std::to_string(out.points.size()) + ", column " + std::to_string(c + 1) + " (" + kFieldNames[f] + ")";
      if (static_cast<std::size_t>(c) >= fields.size()) {
        throw InputError(at + ": missing (" + std::to_string(fields.size()) + " values, expected at least " + std::to_string(columns_needed) + ")");
      }
      if (fields[static_cast<std::size_t>(c)].empty()) throw InputError(at + ": empty, expected a number");
      const std::optional<double> v = number(fields[static_cast<std::size_t>(c)]);
      if (!v) throw InputError(at + ": `" + printable(fields[static_cast<std::size_t>(c)]) + "` is not a number");
      if (!std::isfinite(*v)) throw InputError(at + ": " + printable(fields[static_cast<std::size_t>(c)]) + " is not a finite number");
      if (f >= 1 && f <= 3 && std::abs(*v) > kMaxTimedPointCoordinate_m) {
        std::ostringstream s;
        s << at << ": " << *v << " m is beyond " << kMaxTimedPointCoordinate_m << " m (positions are in metres; a file in millimetres?)";
        throw InputError(s.str());
      }
      if (f == 0) p.t_s = *v;
      else if (f == 4) p.yaw_rad = *v;
      else p.p_W[f - 1] = *v;
    }
    if (!out.points.empty()) {
      const double previous = out.points.back().t_s;
      std::ostringstream s;
      s << std::setprecision(10);
      if (!(p.t_s - previous >= kMinTimeStep_s)) {
        s << where << ": point " << out.points.size() << ", t: " << p.t_s << " s does not come after the previous point's " << previous
          << " s (times must increase, by at least 1 us)";
        throw InputError(s.str());
      }
      if (p.t_s - out.points.front().t_s > kMaxFlightDuration_s) {
        s << where << ": point " << out.points.size() << ", t: " << p.t_s << " s is more than " << kMaxFlightDuration_s / 3600.0
          << " h after the first point's " << out.points.front().t_s << " s (the firmware's float32 clock; a battery lasts minutes)";
        throw InputError(s.str());
      }
    }
    if (out.points.size() == kMaxTimedPoints) {
      throw InputError(where + ": more than " + std::to_string(kMaxTimedPoints) + " timed points; thin the recording first");
    }
    out.points.push_back(p);
  }
  if (out.points.size() < 2) {
    throw InputError(source + ": " + std::to_string(out.points.size()) + " timed point(s) after the header, expected at least 2");
  }
  return out;
}

}  // namespace cfplan::firmware
