#pragma once
// Outputs are written to a temporary file beside the target and renamed, so a reader
// never sees a half-written file and a failure leaves the old file (or none).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cfplan {

/// Writes `bytes` to `path` atomically; creates missing parent folders.
/// Throws OutputError naming the path and the reason.
void writeFileAtomically(const std::string& path, std::string_view bytes);

/// Several files that appear together: stage() writes each to a temporary file beside its
/// target, commit() renames them all into place. A failure before commit() (or a
/// StagedFiles destroyed without one) removes the temporaries and leaves the old files.
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();

  /// Throws OutputError naming the path when the temporary cannot be written.
  void stage(const std::string& path, std::string_view bytes);
  /// Renames in staging order; throws OutputError naming the path that failed.
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> staged_;  // temporary, target
};

/// Reads a whole file; throws InputError naming the path when it cannot be read.
std::string readFile(const std::string& path);

}  // namespace cfplan
