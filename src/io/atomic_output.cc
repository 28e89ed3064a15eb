#include "omninav/io/atomic_output.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "omninav/core/errors.h"

namespace fs = std::filesystem;

namespace omninav::io {

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path, std::string("cannot write: ") + std::strerror(errno));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw IoError(path, "write failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw IoError(path, "cannot rename into place: " + why);
  }
}

StagedDirectory::StagedDirectory(const std::string& target, bool overwrite)
    : target_(target), overwrite_(overwrite) {
  std::error_code ec;
  fs::path t(target);
  if (t.filename().empty()) t = t.parent_path();  // "out/" -> "out"
  target_ = t.string();
  if (fs::exists(t, ec) && !overwrite_) {
    throw IoError(target_, "already exists (use --force to replace it)");
  }
  fs::path parent = t.has_parent_path() ? t.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) {
    throw IoError(target_, "the parent directory '" + parent.string() + "' does not exist");
  }
  staging_ =
      (parent / ("." + t.filename().string() + ".partial-" + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec)) {
    throw IoError(target_, "cannot create the output directory: " + ec.message());
  }
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedDirectory::Commit() {
  std::error_code ec;
  if (overwrite_ && fs::exists(target_, ec)) {
    // Move the old output aside first so that a failed rename loses nothing.
    const std::string old = staging_ + ".old";
    fs::rename(target_, old, ec);
    if (ec) throw IoError(target_, "cannot replace: " + ec.message());
    fs::rename(staging_, target_, ec);
    if (ec) {
      std::error_code ignored;
      fs::rename(old, target_, ignored);
      throw IoError(target_, "cannot move the output into place: " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, target_, ec);
    if (ec) throw IoError(target_, "cannot move the output into place: " + ec.message());
  }
  committed_ = true;
}

}  // namespace omninav::io
