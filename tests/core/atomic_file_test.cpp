// Staged outputs appear together or not at all, and a killed run's temporaries are cleared.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "support/temp_dir.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public testing::TempDirTest {
 protected:
  std::set<std::string> names() const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.insert(e.path().filename().string());
    return out;
  }
};

TEST_F(AtomicFile, CommitReplacesEveryStagedFileAndRemovesTheStaleOnes) {
  write("a", "old a");
  write("stale", "old blob");
  StagedFiles staged;
  staged.stage(path("a"), "new a");
  staged.stage(path("b"), "new b");
  staged.removeOnCommit(path("stale"));
  staged.removeOnCommit(path("a"));  // also staged: kept
  EXPECT_EQ(read("a"), "old a");     // nothing visible before the commit
  staged.commit();
  EXPECT_EQ(read("a"), "new a");
  EXPECT_EQ(read("b"), "new b");
  EXPECT_EQ(names(), (std::set<std::string>{"a", "b"}));
}

TEST_F(AtomicFile, AFailedStageLeavesEveryOldFileAndNoTemporary) {
  write("a", "old a");
  fs::create_directories(dir_ / "b");  // a folder where a file should go
  {
    StagedFiles staged;
    staged.stage(path("a"), "new a");
    EXPECT_THROW(staged.stage(path("b"), "new b"), OutputError);
  }
  EXPECT_EQ(read("a"), "old a");
  EXPECT_EQ(names(), (std::set<std::string>{"a", "b"}));
}

TEST_F(AtomicFile, AFailedRenamePutsBackTheFilesRenamedBeforeIt) {
  write("a", "old a");
  StagedFiles staged;
  staged.stage(path("a"), "new a");
  staged.stage(path("c"), "new c");
  staged.stage(path("b"), "new b");
  // Between staging and committing, a folder appears where b goes: its rename fails after
  // a's and c's succeeded.
  fs::create_directories(dir_ / "b" / "inside");
  try {
    staged.commit();
    FAIL() << "commit should fail";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("no output was replaced"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read("a"), "old a");
  EXPECT_EQ(names(), (std::set<std::string>{"a", "b"}));
}

TEST_F(AtomicFile, TemporariesOfDeadWritersAreRemovedAndLiveOnesKept) {
  // pid_max is at most 2^22 on Linux: no process has pid 999999999.
  const std::string dead = ".out.csv.cfplan-tmp.999999999.0123456789abcdef";
  const std::string live = ".out.csv.cfplan-tmp." + std::to_string(::getpid()) + ".0123456789abcdef";
  for (const std::string& n : {dead, live, std::string(".out.csv.tmp"), std::string("notes.cfplan-tmp.999999999.x")}) write(n, "x");
  EXPECT_EQ(removeStaleTemporaries(dir_.string()), 1u);
  EXPECT_EQ(names(), (std::set<std::string>{live, ".out.csv.tmp", "notes.cfplan-tmp.999999999.x"}));
  // A write into a folder clears them too.
  write(dead, "x");
  writeFileAtomically(path("out.csv"), "new");
  EXPECT_EQ(names(), (std::set<std::string>{live, ".out.csv.tmp", "notes.cfplan-tmp.999999999.x", "out.csv"}));
}

TEST_F(AtomicFile, ReadsRegularFilesOnlyAndBoundsTheSize) {
  // /dev/zero never ends and a FIFO blocks: both used to run until killed.
  EXPECT_THROW(readFile("/dev/zero"), InputError);
  const std::string fifo = path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    readFile(fifo);
    ADD_FAILURE() << "a FIFO was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  write("big", std::string(5000, 'x'));
  EXPECT_EQ(readFile(path("big")).size(), 5000u);
  EXPECT_THROW(readFile(path("big"), 4096), InputError);
}

TEST_F(AtomicFile, ADanglingSymlinkIsNeverWrittenThrough) {
  const auto target = dir_ / "elsewhere" / "sub" / "out.txt";
  std::filesystem::create_symlink(target, dir_ / "link.txt");
  EXPECT_THROW(writeFileAtomically((dir_ / "link.txt").string(), "x"), OutputError);
  // A dangling link as a folder of the output: not created at the link's target either.
  std::filesystem::create_symlink(dir_ / "elsewhere" / "folder", dir_ / "outdir");
  StagedFiles staged;
  EXPECT_THROW(staged.stage((dir_ / "outdir" / "a" / "b.txt").string(), "x"), OutputError);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "elsewhere"));
  // A link to an existing file is written through, as before.
  writeFileAtomically((dir_ / "real.txt").string(), "old");
  std::filesystem::create_symlink(dir_ / "real.txt", dir_ / "good.txt");
  writeFileAtomically((dir_ / "good.txt").string(), "new");
  EXPECT_EQ(readFile((dir_ / "real.txt").string()), "new");
  EXPECT_TRUE(std::filesystem::is_symlink(dir_ / "good.txt"));
}

}  // namespace
}  // namespace cfplan
