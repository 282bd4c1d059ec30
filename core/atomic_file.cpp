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

/// Where `path` really is: through symlinks (renaming onto a symlink replaced the link, not
/// the file it points to). An existing target that is not a regular file (a device such as
/// /dev/full, a folder, a pipe) is refused: renaming over it would replace the node.
std::string resolveTarget(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // The link chain by hand first: weakly_canonical stops at a link whose target is missing.
  fs::path p(path);
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    if (hops == 40) throw OutputError(path + ": too many levels of symbolic links");
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw OutputError(path + ": cannot read the symbolic link: " + ec.message());
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  const fs::path resolved = fs::weakly_canonical(p, ec);
  if (ec) throw OutputError(path + ": cannot resolve the path: " + ec.message());
  const fs::file_status st = fs::status(resolved, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw OutputError(path + ": exists and is not a regular file (" +
                      std::string(fs::is_directory(st) ? "a folder" : fs::is_character_file(st) || fs::is_block_file(st) ? "a device" : "a special file") +
                      "); refusing to replace it");
  }
  return resolved.string();
}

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

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  const std::string target = resolveTarget(path);
  renameIntoPlace(writeTemporary(target, bytes), target);
}

StagedFiles::~StagedFiles() {
  for (const auto& [tmp, target] : staged_) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
  }
}

void StagedFiles::stage(const std::string& path, std::string_view bytes) {
  const std::string target = resolveTarget(path);
  staged_.emplace_back(writeTemporary(target, bytes), target);
}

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
