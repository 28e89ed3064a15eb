#include "omninav/io/atomic_output.h"

#include <gtest/gtest.h>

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
