#include "core/diagnostics.hpp"

#include <algorithm>

namespace cfplan {

std::string Diagnostic::format() const {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  // (append, not "a" + b: GCC 12 warns falsely about the temporary's memcpy.)
  if (where.line > 0) {
    out.append(":").append(std::to_string(where.line));
    if (where.column > 0) out.append(":").append(std::to_string(where.column));
  }
  out += severity == Severity::kError ? ": error: " : ": warning: ";
  if (!key_path.empty()) out += key_path + ": ";
  out += message;
  return out;
}

void Diagnostics::error(SourceLocation where, std::string key_path, std::string message) {
  items_.push_back({Severity::kError, std::move(where), std::move(key_path), std::move(message)});
}

void Diagnostics::warning(SourceLocation where, std::string key_path, std::string message) {
  items_.push_back({Severity::kWarning, std::move(where), std::move(key_path), std::move(message)});
}

bool Diagnostics::hasErrors() const { return errorCount() > 0; }

std::size_t Diagnostics::errorCount() const {
  return static_cast<std::size_t>(std::count_if(items_.begin(), items_.end(), [](const Diagnostic& d) {
    return d.severity == Severity::kError;
  }));
}

std::string Diagnostics::format() const {
  std::string out;
  for (const auto& d : items_) out += d.format() + "\n";
  return out;
}

}  // namespace cfplan
