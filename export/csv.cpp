#include "export/csv.hpp"

#include <charconv>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace cfplan::firmware {
namespace {

const char* const kAxisPrefixes[4] = {"x", "y", "z", "yaw"};

void appendNumber(std::string& out, double v) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  out.append(buf, result.ptr);
}

std::string columnName(int column) {
  if (column == 0) return "duration";
  const int a = (column - 1) / 8;
  return std::string(kAxisPrefixes[a]) + "^" + std::to_string((column - 1) % 8);
}

// (A plain loop: find_first_not_of's search of a character set cost more than the number
// it trims, at 33 fields per line.)
std::string_view trim(std::string_view s) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  std::size_t b = 0, e = s.size();
  while (b < e && space(s[b])) ++b;
  while (e > b && space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

bool isBlank(std::string_view s) { return trim(s).empty(); }

bool looksLikeHeader(std::string_view line) {
  std::string_view s = trim(line);
  if (!s.empty() && s.front() == '#') s = trim(s.substr(1));
  if (s.size() < 8) return false;
  std::string head(s.substr(0, 8));
  for (char& c : head) c = static_cast<char>(c | 0x20);  // ASCII lower case
  return head == "duration";
}

}  // namespace

std::string writeCsv(const Trajectory& trajectory) {
  std::string out = "duration";
  for (int column = 1; column < kCsvColumns; ++column) {
    out += ',';
    out += columnName(column);
  }
  out += "\n";
  for (const Segment& s : trajectory.segments()) {
    appendNumber(out, s.duration_s);
    for (const Polynomial& p : s.axes) {
      for (double c : p.c) {
        out += ',';
        appendNumber(out, c);
      }
    }
    out += '\n';
  }
  return out;
}

Trajectory readCsv(std::string_view text, const std::string& source) {
  // Spreadsheet programs save "CSV UTF-8" with a byte-order mark; it is no part of the header.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<Segment> segments;
  if (isBlank(text)) throw InputError(source + ": empty file, expected a header line and one row per piece");
  bool header_seen = false;
  std::size_t line_start = 0;
  std::vector<std::pair<std::string_view, std::size_t>> fields;  // of one line: text, byte offset in the line (reused)
  for (int line_number = 1; line_start < text.size(); ++line_number) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string_view::npos) line_end = text.size();
    const std::string_view line = text.substr(line_start, line_end - line_start);
    const std::size_t line_offset = line_start;
    line_start = line_end + 1;
    // Error contexts are built only for an error: a check reads thousands of numbers.
    auto where = [&] { return source + ":" + std::to_string(line_number); };

    if (!header_seen) {
      if (isBlank(line)) continue;
      if (!looksLikeHeader(line)) {
        throw InputError(where() + ": expected the header line `duration,x^0,...,yaw^7` (Crazyswarm loaders skip "
                                 "the first line, so a file without one loses its first piece)");
      }
      header_seen = true;
      continue;
    }
    if (isBlank(line) || trim(line).front() == '#') continue;

    // Split on commas; trailing empty fields (a trailing comma, as in crazyswarm2's
    // figure8.csv) are dropped, empty fields in between are errors.
    fields.clear();
    std::size_t pos = 0;
    while (true) {
      const std::size_t comma = line.find(',', pos);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      fields.emplace_back(line.substr(pos, end - pos), pos);
      if (comma == std::string_view::npos) break;
      pos = comma + 1;
    }
    while (!fields.empty() && isBlank(fields.back().first)) fields.pop_back();
    auto piece = [&] { return "piece " + std::to_string(segments.size()); };
    if (fields.size() != kCsvColumns) {
      throw InputError(where() + ": " + piece() + " (byte offset " + std::to_string(line_offset) + "): " +
                       std::to_string(fields.size()) + " values, expected 33 (duration and 8 coefficients each for x, y, z, yaw)");
    }
    Segment s;
    for (int column = 0; column < kCsvColumns; ++column) {
      const auto& [field, field_offset] = fields[static_cast<std::size_t>(column)];
      const std::string_view value = trim(field);
      auto at = [&, field_offset = field_offset] {
        return where() + ":" + std::to_string(field_offset + 1) + ": " + piece() + ", column " + std::to_string(column + 1) + " (" +
               columnName(column) + ", byte offset " + std::to_string(line_offset + field_offset) + ")";
      };
      double v = 0.0;
      const char* first = value.data();
      const char* last = value.data() + value.size();
      if (!value.empty() && *first == '+') ++first;  // from_chars rejects a leading '+'
      const auto result = std::from_chars(first, last, v);
      if (value.empty() || result.ec != std::errc() || result.ptr != last) {
        throw InputError(at() + ": `" + std::string(value) + "` is not a number");
      }
      if (!std::isfinite(v)) throw InputError(at() + ": " + std::string(value) + " is not a finite number");
      if (column == 0) {
        if (v <= 0.0) throw InputError(at() + ": duration " + std::string(value) + " must be positive");
        s.duration_s = v;
      } else {
        s.axes[static_cast<std::size_t>((column - 1) / 8)].c[static_cast<std::size_t>((column - 1) % 8)] = v;
      }
    }
    segments.push_back(s);
  }
  if (segments.empty()) throw InputError(source + ": no pieces after the header line");
  return Trajectory(std::move(segments));
}

}  // namespace cfplan::firmware
