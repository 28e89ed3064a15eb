#pragma once

#include <deque>
#include <memory>
#include <string>

#include "omninav/io/record_source.h"

namespace omninav::io {

class LineReader;

// Reads a Carmen log (.log/.clf, plain or gzipped): FLASER, ROBOTLASER1 and ODOM records
// become LaserRecord, OdomRecord and, from the pose fields of each scan, TruthRecord (the
// reference trajectory: public "corrected" logs carry SLAM-corrected poses there). Other
// record types (PARAM, NEFF, SYNC, ...) are passed over; PARAM robot_frontlaser_offset and
// robot_front_laser_max set the LRF's mounting and range.
//
// FLASER n: n bearings spanning 180 degrees from -90 degrees (1 degree apart for n = 180
// or 181), unless ReadOptions overrides them. ODOM records with time 0, which corrected
// logs carry after every scan (holding the corrected pose, not odometry), are dropped and
// counted in skipped().
class CarmenReader : public RecordSource {
 public:
  // Reads ahead to the first scan to learn the LRF. Throws IoError when the file cannot be
  // read and InputError when it holds no laser record.
  explicit CarmenReader(const std::string& path, const ReadOptions& options = {});
  ~CarmenReader() override;

  const SensorConfig& sensors() const override { return sensors_; }
  std::optional<Record> Next() override;
  std::string format() const override { return "carmen"; }
  const std::string& path() const override { return path_; }

 private:
  // Reads one line into pending_ (0, 1 or 2 records); false at the end of the file.
  bool ReadRecordLine();
  void ParseLine(const std::string& line);
  void AddScan(double t, std::vector<double> ranges, const Pose2& reference);

  std::string path_;
  ReadOptions options_;
  SensorConfig sensors_;
  bool lrf_known_ = false;
  std::unique_ptr<LineReader> lines_;
  std::deque<Record> pending_;
  double last_time_s_ = -1e300;
};

}  // namespace omninav::io
