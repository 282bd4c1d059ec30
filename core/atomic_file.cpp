#include "core/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "core/error.hpp"

namespace cfplan {

namespace {

std::string temporaryFor(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

/// Writes `bytes` to a temporary file beside `path` (creating missing folders) and
/// returns its name.
std::string writeTemporary(const std::string& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path target(path);
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw OutputError(path + ": cannot create folder " + target.parent_path().string() + ": " + ec.message());
  }
  std::string tmp = temporaryFor(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(path + ": cannot write: " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw OutputError(path + ": write failed (disk full?)");
    }
  }
  return tmp;
}

void renameIntoPlace(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw OutputError(path + ": cannot rename the temporary file into place: " + ec.message());
  }
}

}  // namespace

void writeFileAtomically(const std::string& path, std::string_view bytes) { renameIntoPlace(writeTemporary(path, bytes), path); }

StagedFiles::~StagedFiles() {
  for (const auto& [tmp, target] : staged_) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
  }
}

void StagedFiles::stage(const std::string& path, std::string_view bytes) { staged_.emplace_back(writeTemporary(path, bytes), path); }

void StagedFiles::commit() {
  while (!staged_.empty()) {
    const auto [tmp, target] = staged_.front();
    staged_.erase(staged_.begin());
    renameIntoPlace(tmp, target);
  }
}

std::string readFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace cfplan
