#include "omninav/io/record_source.h"

#include <filesystem>

#include "omninav/core/errors.h"
#include "omninav/io/bag.h"
#include "omninav/io/carmen_reader.h"
#include "omninav/io/log_reader.h"

namespace fs = std::filesystem;

namespace omninav::io {

void RecordSource::NoteSkipped(int line, const std::string& reason) {
  ++skipped_count_;
  if (skipped_.size() < 100) skipped_.push_back({line, reason});
}

void RecordSource::NoteDropped(const std::string& reason) {
  ++dropped_count_;
  if (dropped_reason_.empty()) dropped_reason_ = reason;
}

bool IsBagPath(const std::string& path) { return fs::path(path).extension() == ".bag"; }

std::unique_ptr<RecordSource> OpenLog(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(path, "no such file or directory");
  if (fs::is_directory(path, ec)) return std::make_unique<LogReader>(path, options);
  if (IsBagPath(path)) return OpenBag(path, options);
  return std::make_unique<CarmenReader>(path, options);
}

}  // namespace omninav::io
