#pragma once
// Outputs are written to a temporary file beside the target and renamed, so a reader
// never sees a half-written file and a failure leaves the old file (or none).
#include <string>
#include <string_view>

namespace cfplan {

/// Writes `bytes` to `path` atomically; creates missing parent folders.
/// Throws OutputError naming the path and the reason.
void writeFileAtomically(const std::string& path, std::string_view bytes);

/// Reads a whole file; throws InputError naming the path when it cannot be read.
std::string readFile(const std::string& path);

}  // namespace cfplan
