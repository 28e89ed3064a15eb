#include "omninav/io/convert.h"

#include <filesystem>

#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/bag.h"
#include "omninav/io/log_writer.h"

namespace fs = std::filesystem;

namespace omninav::io {
namespace {

// A simulated log's truth map (truth/occupancy.{yaml,pgm}) goes beside the bag, where
// `build` looks for it.
void CopyTruthMapBeside(const std::string& in, const std::string& bag) {
  const fs::path from = fs::path(in) / "truth";
  std::error_code ec;
  if (!fs::is_directory(in, ec) || !fs::exists(from / "occupancy.yaml", ec)) return;
  for (const char* name : {"occupancy.pgm", "occupancy.yaml"}) {
    WriteBeside((fs::path(bag).parent_path() / "truth" / name).string(),
                ReadWholeFile((from / name).string()),
                "a different truth map is already beside the bag");
  }
}

}  // namespace

ConvertResult ConvertLog(const std::string& in, const ReadOptions& read, const std::string& out,
                         bool overwrite) {
  ReadOptions with_images = read;
  with_images.load_images = true;
  with_images.match_pairs = nullptr;  // a log v1 keeps the pairs as they are
  auto source = OpenLog(in, with_images);
  ConvertResult result{source->format(), "", 0};
  const SensorConfig& sensors = source->sensors();
  if (IsBagPath(out) && sensors.has_stereo && sensors.stereo.input == StereoInput::kImages) {
    throw InputError(in,
                     "holds stereo image pairs; a bag carries disparity images (map the log "
                     "itself, or convert it to a log v1)");
  }
  if (IsBagPath(out)) {
    std::error_code ec;
    if (fs::exists(out, ec) && !overwrite) {
      throw IoError(out, "already exists (--force replaces it)");
    }
    result.to_format = "ROS bag";
    result.records = WriteBag(*source, read.ros, out);
    CopyTruthMapBeside(in, out);
    return result;
  }
  result.to_format = "log v1";
  StagedDirectory staged(out, overwrite);
  {
    LogWriter writer(staged.path(), source->sensors());
    writer.Comment("converted by omninav from " + source->format() + " " + in);
    while (auto record = source->Next()) {
      writer.Write(*record);
      ++result.records;
    }
    writer.Close();
  }
  staged.Commit();
  return result;
}

}  // namespace omninav::io
