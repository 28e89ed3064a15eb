#pragma once

#include <string>
#include <vector>

namespace omninav::io {

// Writes `content` to a temporary file beside `path`, then renames it over `path`, so
// that a reader sees either the old file or the whole new one. Throws IoError.
void WriteFileAtomic(const std::string& path, const std::string& content);
// The whole file as bytes. Throws IoError when it cannot be read.
std::string ReadWholeFile(const std::string& path);
// Writes `content` at `path` when there is no file there, leaves one with the same bytes,
// and throws IoError (`what_differs`) for a different one: files that go beside an output.
void WriteBeside(const std::string& path, const std::string& content,
                 const std::string& what_differs);

// Cleans up after runs killed outright (SIGKILL, power loss) whose process no longer
// exists: removes their staging directories beside `target` (".NAME.partial-PID"), and
// puts back an old output that such a run had moved aside to replace it
// (".NAME.partial-PID.old") when `target` is missing (else removes it). Returns one line
// per thing done. StagedDirectory does it too; the CLI calls it first to say so.
std::vector<std::string> RemoveStaleStaging(const std::string& target);

// An output directory that appears whole or not at all: files are written into a hidden
// staging directory beside the target, and Commit() renames it into place. Destroying an
// uncommitted StagedDirectory removes the staging directory and everything in it.
class StagedDirectory {
 public:
  // Throws IoError when `target` exists and `overwrite` is false, or when the staging
  // directory cannot be made.
  StagedDirectory(const std::string& target, bool overwrite);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Where to write now.
  const std::string& path() const { return staging_; }
  const std::string& target() const { return target_; }
  // Moves the staging directory to the target (replacing it when overwrite was given).
  void Commit();

 private:
  std::string target_;
  std::string staging_;
  bool overwrite_ = false;
  bool committed_ = false;
};

}  // namespace omninav::io
