#include "omninav/io/atomic_output.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "helpers/test_helpers.h"
#include "omninav/core/errors.h"

namespace fs = std::filesystem;

namespace omninav::io {
namespace {

using omninav::testing::ReadText;
using omninav::testing::TempDir;
using omninav::testing::WriteText;

int Entries(const std::string& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

// The id of a process that has exited (and been reaped): no process has it now.
pid_t DeadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

TEST(AtomicOutputTest, StagingLeftByAKilledRunIsRemovedByTheNextOne) {
  TempDir dir;
  const std::string dead = std::to_string(DeadPid());
  const std::string alive = std::to_string(getppid());  // the test runner's parent lives
  fs::create_directories(dir / (".out.partial-" + dead) + "/clouds");
  WriteText(dir / (".out.partial-" + dead) + "/map.bt", "half");
  fs::create_directories(dir / (".out.partial-" + alive));
  fs::create_directories(dir / (".other.partial-" + dead));
  const auto done = RemoveStaleStaging(dir / "out");
  ASSERT_EQ(done.size(), 1u);
  EXPECT_NE(done[0].find("removed the stale staging directory"), std::string::npos) << done[0];
  EXPECT_NE(done[0].find("process " + dead + " no longer exists"), std::string::npos) << done[0];
  EXPECT_FALSE(fs::exists(dir / (".out.partial-" + dead)));
  EXPECT_TRUE(fs::exists(dir / (".out.partial-" + alive)));   // its process may still write it
  EXPECT_TRUE(fs::exists(dir / (".other.partial-" + dead)));  // another output's
  // StagedDirectory cleans up the same way.
  fs::create_directories(dir / (".out.partial-" + dead));
  StagedDirectory staged(dir / "out", false);
  EXPECT_FALSE(fs::exists(dir / (".out.partial-" + dead)));
}

TEST(AtomicOutputTest, AnOldOutputMovedAsideByAKilledRunIsPutBack) {
  TempDir dir;
  const std::string aside = dir / (".out.partial-" + std::to_string(DeadPid()) + ".old");
  fs::create_directories(aside);
  WriteText(aside + "/map.bt", "the user's map");
  const auto done = RemoveStaleStaging(dir / "out");
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].rfind("restored " + (dir / "out"), 0), 0u) << done[0];
  EXPECT_EQ(ReadText(dir / "out/map.bt"), "the user's map");
  EXPECT_FALSE(fs::exists(aside));
}

TEST(AtomicOutputTest, FileIsReplacedWholeAndLeavesNoTemporary) {
  TempDir dir;
  WriteFileAtomic(dir / "a.txt", "first");
  WriteFileAtomic(dir / "a.txt", "second");
  EXPECT_EQ(ReadText(dir / "a.txt"), "second");
  EXPECT_EQ(Entries(dir.path()), 1);
}

TEST(AtomicOutputTest, UnwritableTargetIsAnIoError) {
  EXPECT_THROW(WriteFileAtomic("/nonexistent-dir/a.txt", "x"), IoError);
}

TEST(AtomicOutputTest, StagedDirectoryAppearsOnlyOnCommit) {
  TempDir dir;
  {
    StagedDirectory out(dir / "log", false);
    WriteText(out.path() + "/f.txt", "data");
    EXPECT_FALSE(fs::exists(dir / "log"));
    out.Commit();
  }
  EXPECT_EQ(ReadText(dir / "log/f.txt"), "data");
  EXPECT_EQ(Entries(dir.path()), 1);
}

TEST(AtomicOutputTest, UncommittedStagingIsRemovedOnError) {
  TempDir dir;
  try {
    StagedDirectory out(dir / "log", false);
    WriteText(out.path() + "/f.txt", "half");
    throw std::runtime_error("failure while writing");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Entries(dir.path()), 0);
}

TEST(AtomicOutputTest, ExistingTargetIsRefusedUnlessOverwriting) {
  TempDir dir;
  fs::create_directory(dir / "log");
  WriteText(dir / "log/old.txt", "old");
  EXPECT_THROW(StagedDirectory(dir / "log", false), IoError);
  {
    StagedDirectory out(dir / "log", true);
    WriteText(out.path() + "/new.txt", "new");
    EXPECT_TRUE(fs::exists(dir / "log/old.txt"));  // untouched until the commit
    out.Commit();
  }
  EXPECT_FALSE(fs::exists(dir / "log/old.txt"));
  EXPECT_EQ(ReadText(dir / "log/new.txt"), "new");
  EXPECT_EQ(Entries(dir.path()), 1);
}

TEST(AtomicOutputTest, MissingParentIsAnIoError) {
  TempDir dir;
  EXPECT_THROW(StagedDirectory(dir / "no/such/parent", false), IoError);
}

}  // namespace
}  // namespace omninav::io
