#include "core/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

#include "core/error.hpp"

namespace cfplan {

namespace {

namespace fs = std::filesystem;

/// A new, empty temporary file beside `path` (`.NAME.cfplan-tmp.PID.RANDOM`), created
/// exclusively so that two runs never share one. Mode 0666 less the umask, as a plain
/// create gives (mkstemp's 0600 would make the outputs private).
std::string createTemporary(const std::string& path, int* fd) {
  thread_local std::mt19937_64 rng(std::random_device{}());
  const fs::path target(path);
  // NAME_MAX is 255: keep room for the marker, the pid and the random part.
  const std::string name = target.filename().string().substr(0, 200);
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%016llx", static_cast<unsigned long long>(rng()));
    const std::string tmp =
        (target.parent_path() / ("." + name + std::string(kTemporaryMarker) + std::to_string(::getpid()) + "." + suffix)).string();
    *fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (*fd >= 0) return tmp;
    if (errno != EEXIST) throw OutputError(path + ": cannot write: " + std::strerror(errno));
  }
  throw OutputError(path + ": cannot create a temporary file beside it");
}

/// The process that wrote temporary `name`, from the pid in it (0 when there is none).
long writerOf(const std::string& name) {
  const auto at = name.find(kTemporaryMarker);
  if (name.empty() || name[0] != '.' || at == std::string::npos) return 0;
  const std::size_t first = at + kTemporaryMarker.size();
  const std::size_t last = name.find('.', first);
  const std::string digits = name.substr(first, last == std::string::npos ? std::string::npos : last - first);
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return 0;
  return std::stol(digits);
}

/// Once per folder and process: the first write into a folder clears what a killed run
/// left there (a run in progress keeps its temporaries, its pid is alive).
void removeStaleTemporariesOnce(const fs::path& folder) {
  static std::mutex mutex;
  static std::set<std::string> done;
  std::error_code ec;
  const std::string key = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec).string();
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (ec || !done.insert(key).second) return;
  }
  removeStaleTemporaries(key);
}

/// A symbolic link whose target is missing, as the output or one of its folders, would make
/// the write create that target (and its folders) wherever the link points: refused.
void refuseDanglingLinks(const std::string& path) {
  std::error_code ec;
  fs::path prefix;
  for (const fs::path& part : fs::path(path)) {
    prefix /= part;
    if (!fs::is_symlink(fs::symlink_status(prefix, ec)) || fs::exists(fs::status(prefix, ec))) continue;
    const fs::path link = fs::read_symlink(prefix, ec);
    throw OutputError(path + ": " + (prefix == fs::path(path) ? std::string("is") : prefix.string() + " is") +
                      " a symbolic link to " + link.string() + ", which does not exist; refusing to create it through the link");
  }
}

/// Where `path` really is: through symlinks (renaming onto a symlink replaced the link, not
/// the file it points to). An existing target that is not a regular file (a device such as
/// /dev/full, a folder, a pipe) is refused: renaming over it would replace the node.
std::string resolveTarget(const std::string& path) {
  std::error_code ec;
  refuseDanglingLinks(path);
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
  std::error_code ec;
  fs::path target(path);
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw OutputError(path + ": cannot create folder " + target.parent_path().string() + ": " + ec.message());
  }
  removeStaleTemporariesOnce(target.parent_path());
  int fd = -1;
  const std::string tmp = createTemporary(path, &fd);
  std::size_t written = 0;
  int error = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
      break;
    }
    written += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    fs::remove(tmp, ec);
    throw OutputError(path + ": write failed: " + std::strerror(error));
  }
  return tmp;
}

void renameIntoPlace(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw OutputError(path + ": cannot rename the temporary file into place: " + ec.message());
  }
}

}  // namespace

std::size_t removeStaleTemporaries(const std::string& folder) {
  constexpr auto kMaxAge = std::chrono::hours(1);
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const long pid = writerOf(name);
    if (pid == 0 || !it->is_regular_file(ec)) continue;
    const bool gone = pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    const auto written = fs::last_write_time(it->path(), ec);
    const bool old = !ec && fs::file_time_type::clock::now() - written > kMaxAge;
    if (gone || old) stale.push_back(it->path());
  }
  std::size_t removed = 0;
  for (const fs::path& p : stale) removed += fs::remove(p, ec) ? 1 : 0;
  return removed;
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  const std::string target = resolveTarget(path);
  renameIntoPlace(writeTemporary(target, bytes), target);
}

StagedFiles::~StagedFiles() {
  for (const Entry& e : staged_) {
    std::error_code ignored;
    fs::remove(e.temporary, ignored);
  }
}

void StagedFiles::stage(const std::string& path, std::string_view bytes) {
  const std::string target = resolveTarget(path);
  staged_.push_back({writeTemporary(target, bytes), target, ""});
}

void StagedFiles::removeOnCommit(const std::string& path) { remove_.push_back(path); }

void StagedFiles::commit() {
  std::error_code ec;
  // Keep every old file under a second name (a hard link: no copy) until all are renamed,
  // so that a failing rename can put back the ones done before it.
  auto drop_backups = [&] {
    for (Entry& e : staged_) {
      if (!e.backup.empty()) fs::remove(e.backup, ec);
      e.backup.clear();
    }
  };
  for (Entry& e : staged_) {
    if (!fs::is_regular_file(fs::symlink_status(e.target, ec))) continue;  // nothing to keep (or refused when staged)
    int fd = -1;
    const std::string backup = createTemporary(e.target, &fd);
    ::close(fd);
    fs::remove(backup, ec);
    fs::create_hard_link(e.target, backup, ec);
    if (ec) fs::copy_file(e.target, backup, fs::copy_options::overwrite_existing, ec);
    if (ec) {
      drop_backups();
      throw OutputError(e.target + ": cannot keep the old file while replacing it: " + ec.message());
    }
    e.backup = backup;
  }
  for (std::size_t k = 0; k < staged_.size(); ++k) {
    fs::rename(staged_[k].temporary, staged_[k].target, ec);
    if (!ec) continue;
    const std::string reason = ec.message(), failed = staged_[k].target;
    for (std::size_t done = k; done-- > 0;) {
      const Entry& e = staged_[done];
      if (e.backup.empty()) fs::remove(e.target, ec);
      else fs::rename(e.backup, e.target, ec);
    }
    drop_backups();  // (those put back are gone already)
    for (std::size_t left = k; left < staged_.size(); ++left) fs::remove(staged_[left].temporary, ec);
    staged_.clear();
    throw OutputError(failed + ": cannot rename the temporary file into place: " + reason +
                      "; no output was replaced");
  }
  drop_backups();
  const std::vector<Entry> committed = std::move(staged_);
  staged_.clear();
  for (const std::string& old : remove_) {
    const bool replaced = std::any_of(committed.begin(), committed.end(), [&](const Entry& e) { return fs::equivalent(old, e.target, ec); });
    if (replaced || !fs::exists(fs::symlink_status(old, ec))) continue;
    fs::remove(old, ec);
    if (ec) throw OutputError(old + ": cannot remove this stale output of an earlier run: " + ec.message());
  }
  remove_.clear();
}

std::string readFile(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a folder, expected a file");
  // Regular files only: a device (/dev/zero), FIFO or socket never ends or blocks.
  const fs::file_status st = fs::status(path, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) {
    throw InputError(path + ": is not a regular file (a device, FIFO or socket), expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
  std::string out;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    out.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (out.size() > max_bytes) {
      throw InputError(path + ": larger than " + std::to_string(max_bytes / (1024 * 1024)) + " MiB, the most cfplan reads from one file");
    }
  }
  return out;
}

}  // namespace cfplan
