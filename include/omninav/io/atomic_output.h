#pragma once

#include <string>

namespace omninav::io {

// Writes `content` to a temporary file beside `path`, then renames it over `path`, so
// that a reader sees either the old file or the whole new one. Throws IoError.
void WriteFileAtomic(const std::string& path, const std::string& content);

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
