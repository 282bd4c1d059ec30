#pragma once
// Runs the built `cfplan` binary like a user's shell would, capturing stdout, stderr and
// the exit code, for end-to-end tests.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace cfplan::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The text with wrapped summary lines joined again: a newline followed by 4 or more spaces
/// (a continuation line) becomes one space.
inline std::string unwrapped(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' && text.compare(i + 1, 4, "    ") == 0) {
      std::size_t j = i + 1;
      while (j < text.size() && text[j] == ' ') ++j;
      out += ' ';
      i = j - 1;
      continue;
    }
    out += text[i];
  }
  return out;
}

/// Runs `cfplan <args>` (args are passed to /bin/sh as written) from `cwd`.
inline RunResult runCfplan(const std::string& args, const std::string& cwd = CFPLAN_SOURCE_DIR) {
  namespace fs = std::filesystem;
  static std::mt19937_64 rng(std::random_device{}());
  const fs::path dir = fs::temp_directory_path() / ("cfplan-test-" + std::to_string(rng()));
  fs::create_directories(dir);
  const std::string out = (dir / "out").string(), err = (dir / "err").string();
  const std::string cmd = "cd '" + cwd + "' && '" + std::string(CFPLAN_BINARY) + "' " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::error_code ec;
  fs::remove_all(dir, ec);
  return r;
}

}  // namespace cfplan::testing
