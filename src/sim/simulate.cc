#include "omninav/sim/simulate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <random>

#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/log_writer.h"
#include "omninav/io/map_server.h"
#include "omninav/sim/panorama_renderer.h"
#include "omninav/sim/path_follower.h"
#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/sim/truth_map.h"

namespace fs = std::filesystem;

namespace omninav::sim {
namespace {

enum class Sensor { kOdom, kLaser, kStereo };

// A periodic sensor clock: event k at offset + k / rate, counted in whole events so that
// times do not drift with repeated additions.
struct Clock {
  Sensor sensor;
  double rate_hz;
  double offset_s;
  long next = 0;
  double NextTime() const { return offset_s + next / rate_hz; }
};

// Records wait here until no later-emitted record can carry an earlier time stamp (with
// time stamp jitter, a record's stamp differs from the moment it was taken), then go to the
// writer in stamp order; ties keep their emission order.
class StampOrderedQueue {
 public:
  StampOrderedQueue(io::LogWriter* writer, double horizon_s)
      : writer_(writer), horizon_s_(horizon_s) {}
  void Push(Record r) {
    const double t = RecordTime(r);
    queue_.emplace(t, std::move(r));
  }
  // Everything stamped at or before now - horizon.
  void Release(double now_s) {
    while (!queue_.empty() && queue_.begin()->first <= now_s - horizon_s_ + 1e-12) {
      writer_->Write(queue_.begin()->second);
      queue_.erase(queue_.begin());
    }
  }
  void ReleaseAll() { Release(1e300); }

 private:
  io::LogWriter* writer_;
  double horizon_s_;
  std::multimap<double, Record> queue_;
};

std::string FaultComment(const FaultOptions& f) {
  char text[512];
  std::snprintf(text, sizeof(text),
                "faults: lrf_outage_rate %g x %d scans, stereo_blackout_rate %g x %d frames, "
                "stuck wheel from %g s for %g s (track %g m), timestamp jitter %g s",
                f.lrf_outage_rate, f.lrf_outage_scans, f.stereo_blackout_rate,
                f.stereo_blackout_frames, f.stuck_wheel_start_s, f.stuck_wheel_duration_s,
                f.wheel_track_m, f.timestamp_jitter_s);
  return text;
}

// What messages about the world name: its file, or its name for a world built in code.
const std::string& WorldSource(const World& world) {
  return world.file.empty() ? world.name : world.file;
}

// Throws InputError when the path gives the robot nothing to drive: the follower would be at
// the path's end from the start (every waypoint at the start, or a path that ends at the start
// with every waypoint within the lookahead, which it cuts).
void CheckPathMoves(const World& world, const SimulatorOptions& options) {
  const Eigen::Vector2d start = world.start.translation();
  if (PathFollower(start, world.path, options).Command(world.start, options.step_s)) return;
  double farthest = 0.0;
  for (const Eigen::Vector2d& p : world.path) farthest = std::max(farthest, (p - start).norm());
  char why[256];
  if (farthest < options.goal_tolerance_m) {
    std::snprintf(why, sizeof(why),
                  "every waypoint is within goal_tolerance_m (%g m) of robot.start (%g, %g)",
                  options.goal_tolerance_m, start.x(), start.y());
  } else {
    std::snprintf(why, sizeof(why),
                  "it ends within goal_tolerance_m (%g m) of robot.start (%g, %g) and its "
                  "farthest waypoint is %.2f m away, within what the follower cuts (lookahead_m "
                  "%g m)",
                  options.goal_tolerance_m, start.x(), start.y(), farthest, options.lookahead_m);
  }
  throw InputError(WorldSource(world), std::string("robot.path yields no motion: ") + why +
                                           "; the robot would not move");
}

// truth/walkers.tsv: each walker's centre from 0 to `duration` every `step` seconds.
std::string WalkerTrajectories(const World& world, double duration, double step) {
  std::string out = "# t\twalker\tx\ty (m; world frame; walkers in the world file's order)\n";
  char line[96];
  for (long i = 0; i * step <= duration + 1e-9; ++i) {
    const double t = i * step;
    for (size_t k = 0; k < world.walkers.size(); ++k) {
      const Eigen::Vector2d p = world.walkers[k].At(t);
      std::snprintf(line, sizeof(line), "%.3f\t%zu\t%.4f\t%.4f\n", t, k, p.x(), p.y());
      out += line;
    }
  }
  return out;
}

// A stereo frame as images (SimulatorOptions::stereo images): the rendered pair.
StereoRecord RenderedPair(PanoramaRenderer* renderer, const Pose2& world_T_robot) {
  const PanoramaPair pair = renderer->Render(world_T_robot, /*with_truth=*/false);
  auto gray = [](const cv::Mat& m) {
    GrayImage g{m.cols, m.rows, {}};
    g.data.assign(m.datastart, m.dataend);  // CV_8UC1, continuous
    return g;
  };
  StereoRecord r;
  r.lower = gray(pair.lower);
  r.upper = gray(pair.upper);
  return r;
}

// One simulated run: the robot follows the world's path (after its look-around) while each
// sensor emits at its own rate, with the configured faults, into a log in stamp order.
class LogSimulation {
 public:
  LogSimulation(const World& world, const SensorConfig& sensors, const SimulatorOptions& options,
                io::LogWriter* writer)
      : world_(world),
        options_(options),
        faults_(options.faults),
        pairs_(sensors.has_stereo && options.stereo == StereoInput::kImages),
        caster_(world),  // its walkers move with the sensors' times
        // Independent random streams per sensor, so that changing one sensor's settings does
        // not change another's noise.
        lrf_(caster_, sensors.lrf, options, options.seed * 4 + 1),
        stereo_(caster_, sensors.stereo, options, options.seed * 4 + 2),
        renderer_(caster_, sensors.stereo, options.images, options.seed * 4 + 2),
        odometry_(world.start, options, options.seed * 4 + 3),
        follower_(world.start.translation(), world.path, options),
        // Each fault draws from its own stream: switching one on leaves the sensors' noise and
        // the other faults as they were.
        lrf_fault_rng_(FaultStream(options.seed, 1)),
        stereo_fault_rng_(FaultStream(options.seed, 2)),
        stamp_rng_(FaultStream(options.seed, 3)),
        // Jitter is clipped to 3 sigma and to under half a period, so that a sensor's own
        // records never swap places.
        jitter_limit_(std::min({3.0 * faults_.timestamp_jitter_s, 0.45 / options.lrf_rate_hz,
                                0.45 / options.stereo_rate_hz})),
        queue_(writer, jitter_limit_) {
    clocks_ = {{Sensor::kOdom, options.odom_rate_hz, 0.0},
               {Sensor::kLaser, options.lrf_rate_hz, options.lrf_time_offset_s}};
    if (sensors.has_stereo) {
      clocks_.push_back({Sensor::kStereo, options.stereo_rate_hz, options.stereo_time_offset_s});
    }
  }

  // Drives to the path's end; the records are all written when it returns.
  SimulationResult Run(const std::function<void(double)>& progress) {
    Pose2 truth = world_.start;
    Pose2 odom = odometry_.odom_T_robot();
    EmitUntil(0.0, 0.0, truth, truth, odom, odom, true);
    double t = 0.0, next_progress = 0.0;
    for (long step = 0;; ++step) {
      const std::optional<Twist> cmd = NextCommand(truth);
      if (!cmd) break;
      const double t_next = (step + 1) * options_.step_s;
      if (t_next > options_.max_duration_s) {
        throw InputError(WorldSource(world_), "the robot did not finish its path within " +
                                                  std::to_string(options_.max_duration_s) + " s");
      }
      const Pose2 truth_next = IntegrateUnicycle(truth, *cmd, options_.step_s);
      const Pose2 odom_next = StepOdometry(t, truth, truth_next);
      result_.path_length_m += (truth_next.translation() - truth.translation()).norm();
      EmitUntil(t, t_next, truth, truth_next, odom, odom_next, false);
      truth = truth_next;
      odom = odom_next;
      t = t_next;
      if (progress && t >= next_progress) {
        progress(t);
        next_progress = t + 1.0;
      }
    }
    result_.duration_s = t;
    result_.odometry_error_m = (odom.translation() - truth.translation()).norm();
    result_.odometry_heading_error_rad = std::fabs(NormalizeAngle(odom.theta - truth.theta));
    result_.stereo_match_share = pixels_ > 0 ? static_cast<double>(matched_) / pixels_ : 0.0;
    queue_.ReleaseAll();
    return result_;
  }

 private:
  static std::mt19937_64 FaultStream(uint64_t seed, uint64_t k) {
    std::seed_seq seq{seed, uint64_t{0xfa017}, k};
    return std::mt19937_64(seq);
  }

  // A look-around first (robot.look_around): one full turn on the spot, so that the
  // forward-looking LRF has seen all round the start before the robot drives off; then the
  // path (none at its end).
  std::optional<Twist> NextCommand(const Pose2& truth) {
    if (turned_ >= world_.look_around_rad) return follower_.Command(truth, options_.step_s);
    const double omega = options_.max_turn_rate_rps;
    turned_ += omega * options_.step_s;
    return Twist{0.0, omega};
  }

  // The wheels' odometry over one step, a stuck wheel's while the fault lasts.
  Pose2 StepOdometry(double t, const Pose2& truth, const Pose2& truth_next) {
    const bool stuck = faults_.stuck_wheel_duration_s > 0 && t >= faults_.stuck_wheel_start_s &&
                       t < faults_.stuck_wheel_start_s + faults_.stuck_wheel_duration_s;
    odometry_.Step(truth, truth_next, stuck ? faults_.wheel_track_m : 0.0);
    result_.faults.stuck_wheel_s += stuck ? options_.step_s : 0.0;
    return odometry_.odom_T_robot();
  }

  // Events due in (t0, t1] ([t0, t1] with inclusive_start), in time order (ties: odometry,
  // laser, stereo), at the poses interpolated to their times.
  void EmitUntil(double t0, double t1, const Pose2& truth0, const Pose2& truth1, const Pose2& odom0,
                 const Pose2& odom1, bool inclusive_start) {
    while (true) {
      Clock* due = nullptr;
      for (Clock& c : clocks_) {
        const double te = c.NextTime();
        const bool in = (inclusive_start ? te >= t0 - 1e-9 : te > t0 + 1e-9) && te <= t1 + 1e-9;
        if (in && (due == nullptr || te < due->NextTime() - 1e-12)) due = &c;
      }
      if (due == nullptr) return;
      const double te = due->NextTime();
      const double alpha = t1 > t0 ? std::clamp((te - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
      Emit(due->sensor, te, Interpolate(truth0, truth1, alpha), Interpolate(odom0, odom1, alpha));
      ++due->next;
    }
  }

  void Emit(Sensor sensor, double t, const Pose2& truth, const Pose2& odom) {
    switch (sensor) {
      case Sensor::kOdom:
        queue_.Push(OdomRecord{t, odom});
        queue_.Push(TruthRecord{t, truth});
        ++result_.odom_records;
        ++result_.truth_records;
        break;
      case Sensor::kLaser:
        EmitScan(t, truth);
        break;
      case Sensor::kStereo:
        EmitStereo(t, truth);
        break;
    }
    queue_.Release(t);
  }

  void EmitScan(double t, const Pose2& truth) {
    if (lrf_outage_left_ == 0 && faults_.lrf_outage_rate > 0 &&
        uniform_(lrf_fault_rng_) < faults_.lrf_outage_rate) {
      lrf_outage_left_ = faults_.lrf_outage_scans;
    }
    if (lrf_outage_left_ > 0) {
      --lrf_outage_left_;
      ++result_.faults.lrf_scans_dropped;
      return;
    }
    caster_.SetTime(t);
    LaserRecord scan = lrf_.Scan(t, truth);
    scan.time_s = Stamp(t);
    queue_.Push(std::move(scan));
    ++result_.laser_records;
  }

  void EmitStereo(double t, const Pose2& truth) {
    caster_.SetTime(t);
    StereoRecord frame = pairs_ ? RenderedPair(&renderer_, truth) : stereo_.Frame(t, truth);
    if (stereo_blackout_left_ == 0 && faults_.stereo_blackout_rate > 0 &&
        uniform_(stereo_fault_rng_) < faults_.stereo_blackout_rate) {
      stereo_blackout_left_ = faults_.stereo_blackout_frames;
    }
    if (stereo_blackout_left_ > 0) {  // a dark frame: no match anywhere
      --stereo_blackout_left_;
      std::fill(frame.disparity.data.begin(), frame.disparity.data.end(), uint16_t{0});
      std::fill(frame.lower.data.begin(), frame.lower.data.end(), uint8_t{0});
      std::fill(frame.upper.data.begin(), frame.upper.data.end(), uint8_t{0});
      ++result_.faults.stereo_frames_blacked_out;
    }
    for (uint16_t v : frame.disparity.data) matched_ += v != 0;
    pixels_ += static_cast<long>(frame.disparity.data.size());
    frame.time_s = Stamp(t);
    queue_.Push(std::move(frame));
    ++result_.stereo_records;
  }

  // A record's time stamp: the moment it was taken, with the jitter fault.
  double Stamp(double t) {
    if (faults_.timestamp_jitter_s <= 0) return t;
    const double e =
        std::clamp(faults_.timestamp_jitter_s * gauss_(stamp_rng_), -jitter_limit_, jitter_limit_);
    return std::max(0.0, t + e);
  }

  const World& world_;
  const SimulatorOptions& options_;
  const FaultOptions& faults_;
  const bool pairs_;
  RayCaster caster_;
  LrfSimulator lrf_;
  StereoSimulator stereo_;
  PanoramaRenderer renderer_;
  OdometrySimulator odometry_;
  PathFollower follower_;
  std::mt19937_64 lrf_fault_rng_, stereo_fault_rng_, stamp_rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> gauss_{0.0, 1.0};
  const double jitter_limit_;
  StampOrderedQueue queue_;
  std::vector<Clock> clocks_;
  SimulationResult result_;
  int lrf_outage_left_ = 0, stereo_blackout_left_ = 0;
  long matched_ = 0, pixels_ = 0;
  double turned_ = 0.0;
};

// truth/: the occupancy the robot could hit, and the walkers' trajectories over the run.
void WriteTruth(const World& world, const SensorConfig& sensors, const SimulatorOptions& options,
                double duration_s, const fs::path& dir) {
  std::error_code ec;
  fs::create_directory(dir / "truth", ec);
  if (ec) throw IoError(dir.string(), "cannot create truth/: " + ec.message());
  io::WriteMapServer((dir / "truth" / "occupancy").string(),
                     RenderTruthOccupancy(world, sensors.robot.height_m, 0.05));
  if (!world.walkers.empty()) {
    io::WriteFileAtomic((dir / "truth" / "walkers.tsv").string(),
                        WalkerTrajectories(world, duration_s, 1.0 / options.odom_rate_hz));
  }
}

}  // namespace

bool ApplyFaultPreset(const std::string& name, FaultOptions* faults) {
  if (name == "lrf-dropout") {
    faults->lrf_outage_rate = 0.02;
    faults->lrf_outage_scans = 5;
  } else if (name == "stereo-blackout") {
    faults->stereo_blackout_rate = 0.02;
    faults->stereo_blackout_frames = 10;
  } else if (name == "stuck-wheel") {
    faults->stuck_wheel_start_s = 20.0;
    faults->stuck_wheel_duration_s = 10.0;
  } else if (name == "jitter") {
    faults->timestamp_jitter_s = 0.01;
  } else {
    return false;
  }
  return true;
}

SimulationResult SimulateLog(const World& world, const SensorConfig& sensors,
                             const SimulatorOptions& options, const std::string& out_dir,
                             bool overwrite, const std::string& world_text,
                             const std::function<void(double)>& progress) {
  if (world.path.empty()) {
    throw InputError(WorldSource(world), "the world has no robot.path to follow");
  }
  CheckPathMoves(world, options);
  io::StagedDirectory out(out_dir, overwrite);
  SensorConfig written = sensors;
  if (sensors.has_stereo) written.stereo.input = options.stereo;
  io::LogWriter writer(out.path(), written);
  writer.Comment("simulated from world '" + world.name + "', seed " + std::to_string(options.seed) +
                 (options.noise ? "" : ", noise off"));
  if (options.faults.any()) writer.Comment(FaultComment(options.faults));
  const SimulationResult result = LogSimulation(world, sensors, options, &writer).Run(progress);
  writer.Close();
  const fs::path dir(out.path());
  if (!world_text.empty()) io::WriteFileAtomic((dir / "world.yaml").string(), world_text);
  WriteTruth(world, sensors, options, result.duration_s, dir);
  out.Commit();
  return result;
}

}  // namespace omninav::sim
