// Ipopt and FCL live in cfplan's modules (core/module.hpp), loaded by the commands that
// need them: a check of a file loads neither, a solve with Ipopt and a mesh load theirs,
// and a missing module is a clear error naming it, exit 2.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

using testing::runCfplan;

// An environment variable set for one scope (the binary inherits it).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

class ModulesCli : public testing::TempDirTest {};

// What the dynamic loader reported loading (LD_DEBUG=files, one file per process).
std::string loaderLog(const std::string& prefix) {
  std::string log;
  const std::filesystem::path dir = std::filesystem::path(prefix).parent_path();
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().filename().string().rfind(std::filesystem::path(prefix).filename().string(), 0) == 0) {
      log += testing::slurp(e.path().string());
      std::filesystem::remove(e.path());
    }
  }
  return log;
}

bool loaded(const std::string& log, const std::string& library) { return log.find("/" + library) != std::string::npos; }

TEST_F(ModulesCli, ACheckLoadsNeitherIpoptNorFclAndASolveLoadsWhatItUses) {
  const std::string mission = write("f8.yaml", "cfplan: 1\nname: f8\nworkspace: {min: [-2, -2, 0], max: [2, 2, 2]}\n"
                                               "start: {position: [0, 0, 1]}\nfinish: start\nwaypoints:\n"
                                               "  - {id: a, position: [0.8, 0, 1]}\n  - {id: b, position: [0, 0.8, 1.2]}\n"
                                               "solver: {order: as_given, trajectory: {backend: ipopt}}\n"
                                               "output: {formats: [poly4d]}\n");
  {
    const std::string log = path("ld");
    ScopedEnv debug("LD_DEBUG", "files"), to_file("LD_DEBUG_OUTPUT", log);
    const auto check = runCfplan("check tests/data/figure8_cfplan.csv");
    EXPECT_EQ(check.exit_code, 0) << check.err;
    const std::string check_log = loaderLog(log);
    ASSERT_TRUE(loaded(check_log, "libstdc++.so.6")) << "no loader log: " << check_log.substr(0, 200);
    for (const char* library : {"libcfplan_ipopt.so", "libcfplan_fcl.so", "libipopt.so", "libfcl.so"}) {
      EXPECT_FALSE(loaded(check_log, library)) << library << " was loaded by a check";
    }
    const auto solve = runCfplan("solve '" + mission + "' -o '" + path("out") + "' --no-report");
    EXPECT_EQ(solve.exit_code, 0) << solve.err;
    const std::string solve_log = loaderLog(log);
    EXPECT_TRUE(loaded(solve_log, "libcfplan_ipopt.so"));
    EXPECT_FALSE(loaded(solve_log, "libcfplan_fcl.so")) << "a mission without a mesh loaded FCL";
    const auto order = runCfplan("order missions/demo.yaml");
    EXPECT_EQ(order.exit_code, 0) << order.err;
    EXPECT_TRUE(loaded(loaderLog(log), "libcfplan_fcl.so")) << "the demo's mesh obstacles are measured with FCL";
  }
  // Moved away (CFPLAN_MODULE_DIR is then the one place looked in): a clear error naming the
  // file and the folder, exit 2; what needs no module still works.
  ScopedEnv elsewhere("CFPLAN_MODULE_DIR", path("nowhere"));
  const auto solve = runCfplan("solve '" + mission + "' -o '" + path("out2") + "' --no-report");
  EXPECT_EQ(solve.exit_code, 2) << solve.err;
  EXPECT_NE(solve.err.find("libcfplan_ipopt.so"), std::string::npos) << solve.err;
  EXPECT_NE(solve.err.find(path("nowhere")), std::string::npos) << solve.err;
  EXPECT_NE(solve.err.find("CFPLAN_MODULE_DIR"), std::string::npos) << solve.err;
  const auto check = runCfplan("check tests/data/figure8_cfplan.csv");
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

}  // namespace
}  // namespace cfplan
