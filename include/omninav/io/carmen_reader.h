#pragma once

#include <deque>
#include <memory>
#include <string>

#include "omninav/io/record_source.h"

namespace omninav::io {

class LineReader;
class RecordClock;

// Reads a Carmen log (.log/.clf, plain or gzipped): FLASER, ROBOTLASER1 and ODOM records
// become LaserRecord, OdomRecord and, from the pose fields of each scan, TruthRecord (the
// reference trajectory: public "corrected" logs carry SLAM-corrected poses there). Other
// record types (PARAM, NEFF, SYNC, ...) are passed over; PARAM robot_frontlaser_offset and
// robot_front_laser_max set the LRF's mounting and range.
//
// FLASER n: n bearings spanning 180 degrees from -90 degrees (1 degree apart for n = 180
// or 181), unless ReadOptions overrides them. Corrected logs follow every scan with an
// ODOM record that repeats the scan's corrected pose under a bogus time (mostly 0): an
// ODOM right after a scan with the scan's pose is dropped and counted in dropped_count().
// Time stamps (the ipc timestamp field) follow the clock rules of RecordSource: ODOM and
// LASER are the streams, and a scan's reference pose takes the scan's time.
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
  std::vector<StreamClock> clocks() const override;

 private:
  struct RawStamps {};
  struct Numbered {
    int line = 0;
    Record record;
  };
  // Reads the stamps as written, with no clock (the first pass of PlanClock()).
  CarmenReader(const std::string& path, const ReadOptions& options, RawStamps);
  void Open();
  void PlanClock();
  std::optional<Numbered> NextNumbered();
  // Reads one line into pending_ (0, 1 or 2 records); false at the end of the file.
  bool ReadRecordLine();
  void ParseLine(const std::string& line);
  // A scan, its reference (robot) pose, and the pose as the record wrote it (which a
  // corrected log's next ODOM record may repeat).
  void AddScan(double t, std::vector<double> ranges, const Pose2& reference, const Pose2& written);

  std::string path_;
  ReadOptions options_;
  SensorConfig sensors_;
  bool lrf_known_ = false;
  std::unique_ptr<LineReader> lines_;
  std::deque<Numbered> pending_;        // records of the lines read so far, with their line
  std::unique_ptr<RecordClock> clock_;  // null in the first pass
  int timed_line_ = 0;                  // the line whose time was asked last, and its time
  double timed_line_s_ = 0.0;
  bool timed_line_bad_ = false;
  std::optional<Pose2> last_scan_reference_;  // as written, until the next ODOM record
};

}  // namespace omninav::io
