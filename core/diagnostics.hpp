#pragma once
// Problems found in an input file, each with its location and key path, so that every
// problem in a file can be reported at once instead of stopping at the first.
#include <string>
#include <vector>

namespace cfplan {

/// Where something came from in a text file; line and column are 1-based, 0 = unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

enum class Severity { kError, kWarning };

struct Diagnostic {
  Severity severity = Severity::kError;
  SourceLocation where;
  std::string key_path;  ///< e.g. "waypoints[3].position"; empty for the whole file
  std::string message;   ///< what is wrong and what was expected

  /// "file:line:column: error: key_path: message", the shape compilers use.
  std::string format() const;
};

class Diagnostics {
 public:
  void error(SourceLocation where, std::string key_path, std::string message);
  void warning(SourceLocation where, std::string key_path, std::string message);
  void add(Diagnostic d) { items_.push_back(std::move(d)); }

  bool hasErrors() const;
  std::size_t errorCount() const;
  const std::vector<Diagnostic>& items() const { return items_; }
  bool empty() const { return items_.empty(); }
  /// Every diagnostic, one per line.
  std::string format() const;

 private:
  std::vector<Diagnostic> items_;
};

}  // namespace cfplan
