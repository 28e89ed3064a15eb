#include "omninav/io/atomic_output.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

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

namespace {

fs::path TargetPath(const std::string& target) {
  fs::path t(target);
  if (t.filename().empty()) t = t.parent_path();  // "out/" -> "out"
  return t;
}

// The process id of a staging directory's name ".NAME.partial-PID[.old]", or 0.
long StagingPid(const std::string& entry, const std::string& prefix) {
  if (entry.compare(0, prefix.size(), prefix) != 0) return 0;
  std::string digits = entry.substr(prefix.size());
  if (digits.size() > 4 && digits.compare(digits.size() - 4, 4, ".old") == 0) {
    digits.resize(digits.size() - 4);
  }
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos) {
    return 0;
  }
  return std::stol(digits);
}

}  // namespace

std::vector<std::string> RemoveStaleStaging(const std::string& target) {
  std::vector<std::string> done;
  const fs::path t = TargetPath(target);
  const fs::path parent = t.has_parent_path() ? t.parent_path() : fs::path(".");
  const std::string prefix = "." + t.filename().string() + ".partial-";
  std::error_code ec;
  std::vector<std::pair<fs::path, long>> stale;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const long pid = StagingPid(it->path().filename().string(), prefix);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    stale.emplace_back(it->path(), pid);
  }
  for (const auto& [path, pid] : stale) {
    const std::string gone = " (process " + std::to_string(pid) + " no longer exists)";
    std::error_code fs_ec;
    // A run killed while replacing its output had moved the old one aside: put it back.
    if (path.extension() == ".old" && !fs::exists(t, fs_ec)) {
      fs::rename(path, t, fs_ec);
      if (!fs_ec) done.push_back("restored " + t.string() + " from " + path.string() + gone);
      continue;
    }
    fs::remove_all(path, fs_ec);
    if (!fs_ec) done.push_back("removed the stale staging directory " + path.string() + gone);
  }
  return done;
}

StagedDirectory::StagedDirectory(const std::string& target, bool overwrite)
    : target_(target), overwrite_(overwrite) {
  std::error_code ec;
  const fs::path t = TargetPath(target);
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
  RemoveStaleStaging(target_);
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

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError(path, "cannot read");
  return s.str();
}

void WriteBeside(const std::string& path, const std::string& content,
                 const std::string& what_differs) {
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (ReadWholeFile(path) == content) return;
    throw IoError(path, what_differs);
  }
  fs::create_directories(fs::path(path).parent_path(), ec);
  WriteFileAtomic(path, content);
}

}  // namespace omninav::io
