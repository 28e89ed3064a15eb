#include "omninav/pipeline/build.h"
#include "omninav/core/enum_names.h"

#include "omninav/core/statistics.h"
#include "omninav/core/trajectory_metrics.h"
#include "omninav/egomotion/evaluation.h"
#include "omninav/egomotion/log_tracker.h"
#include "omninav/pipeline/log_input.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "object_accuracy.h"
#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/bag.h"
#include "omninav/io/config_io.h"
#include "omninav/io/log_summary.h"
#include "omninav/io/map_server.h"
#include "omninav/io/record_source.h"
#include "omninav/io/sensor_config_io.h"
#include "omninav/io/tum.h"
#include "omninav/mapping/map_evaluation.h"
#include "omninav/mapping/map_export.h"
#include "omninav/mapping/sensor_health.h"
#include "omninav/sim/world_io.h"
#include "omninav/viz/map_panel.h"
#include "omninav/viz/map_picture.h"
#include "printf.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace omninav::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

json Timing(const std::vector<double>& ms) {
  return {
      {"count", ms.size()}, {"median_ms", Percentile(ms, 0.5)}, {"p95_ms", Percentile(ms, 0.95)}};
}

long StreamCount(const io::LogSummary& s, const std::string& type) {
  for (const auto& stream : s.streams) {
    if (stream.type == type) return stream.count;
  }
  return 0;
}

// Odometry moved so that it starts where `start` does, for the plot.
Trajectory Aligned(const Trajectory& odometry, const Pose2& start) {
  Trajectory out;
  if (odometry.empty()) return out;
  const Pose2 first = odometry.poses().front().pose;
  for (const StampedPose& sp : odometry.poses()) {
    out.Add(sp.time_s, start * Between(first, sp.pose));
  }
  return out;
}

json TimingJson(const mapping::StreamTiming& s) {
  return {{"records", s.records},
          {"median_period_s", s.median_period_s},
          {"gaps", s.gaps},
          {"missing_records", s.missing_records},
          {"longest_gap_s", s.longest_gap_s},
          {"stamp_jitter_s", s.stamp_jitter_s}};
}

// What the log's streams say about the sensors (faults the mapping had to live with), for
// the report, and a line for each thing worth a user's attention.
json SensorHealth(const mapping::MapLogResult& result, const mapping::MapBuilder& map,
                  mapping::PoseSource pose_source, std::vector<std::string>* notes) {
  json health;
  const mapping::StreamTiming lrf = mapping::AnalyzeStream(result.lrf_times);
  const mapping::StreamTiming stereo = mapping::AnalyzeStream(result.stereo_times);
  health["lrf"] = TimingJson(lrf);
  health["stereo"] = TimingJson(stereo);
  health["stereo"]["blank_frames_left_out"] = map.counters().stereo_frames_blank;
  constexpr double kJitterWorthNoting_s = 0.002;
  for (const auto& [name, s] : {std::pair{"LRF", lrf}, std::pair{"stereo", stereo}}) {
    if (s.gaps > 0) {
      notes->push_back(
          Printf("%s: %ld gaps in the stream, about %ld records missing (longest "
                 "gap %.2f s, period %.3f s)",
                 name, s.gaps, s.missing_records, s.longest_gap_s, s.median_period_s));
    }
    if (s.stamp_jitter_s > kJitterWorthNoting_s) {
      notes->push_back(Printf("%s: time stamps jitter by %.1f ms (1-sigma) around a %.3f s period",
                              name, 1e3 * s.stamp_jitter_s, s.median_period_s));
    }
  }
  if (map.counters().stereo_frames_blank > 0) {
    notes->push_back(Printf("stereo: %ld frames without matches (blackout) left out of the map",
                            map.counters().stereo_frames_blank));
  }
  // Odometry against the map poses (or truth, when odometry is the pose source).
  const bool against_truth = pose_source == mapping::PoseSource::kOdometry;
  const Trajectory& reference = against_truth ? result.truth : result.poses;
  if (!result.odometry.empty() && !reference.empty()) {
    const mapping::OdometryCheck c =
        mapping::CheckOdometry(result.odometry, reference, result.lrf_times);
    json intervals = json::array();
    for (const auto& [a, b] : c.intervals) intervals.push_back({a, b});
    const char* ref_name = against_truth ? "truth" : NameOf(pose_source);
    health["odometry"] = {{"reference", ref_name},
                          {"steps", c.steps},
                          {"disagreeing", c.disagreeing},
                          {"intervals_s", intervals},
                          {"max_heading_error_deg", c.max_heading_error_rad * 180.0 / M_PI}};
    for (const auto& [a, b] : c.intervals) {
      notes->push_back(
          Printf("odometry and %s disagree from %.1f s to %.1f s (a wheel slipped "
                 "or stuck, or the scans were matched wrongly)%s",
                 ref_name, a, b,
                 pose_source == mapping::PoseSource::kOdometry ? ": the map's poses are wrong there"
                                                               : ""));
    }
  }
  health["notes"] = *notes;
  return health;
}

// What the reader did with each stream's clock; the streams not in order also as notes.
json ClockReport(const std::vector<io::StreamClock>& clocks, std::vector<std::string>* notes) {
  json out = json::array();
  for (const io::StreamClock& c : clocks) {
    out.push_back({{"stream", c.stream},
                   {"records", c.count},
                   {"state", io::ClockStateName(c.state)},
                   {"held", c.held},
                   {"max_backwards_s", c.max_backwards_s},
                   {"unusable", c.unusable()},
                   {"note", c.Describe()}});
    if (c.state != io::ClockState::kInOrder) notes->push_back(c.stream + ": " + c.Describe());
  }
  return out;
}

// The first pass for the egomotion and slam pose sources: the robot's trajectory from the
// scans (and the pose graph for slam).
egomotion::LogTrackResult TrackPoses(const std::string& log, io::ReadOptions read,
                                     const BuildOptions& options, const EgomotionOptions& config) {
  read.load_images = false;  // the LRF alone
  auto source = io::OpenLog(log, read);
  egomotion::LogTrackOptions t;
  t.estimator = config.estimator;
  // auto: odometry fills what the scans leave free (a corridor's length), nothing else. The
  // pose graph's edges are the resulting motions.
  t.estimator.odometry =
      egomotion::ResolveOdometry(t.estimator.odometry, egomotion::TrackingSite::kLog);
  t.graph = config.pose_graph;
  t.optimise = options.pose == mapping::PoseSource::kSlam;
  t.from_s = options.from_s;
  t.to_s = options.to_s;
  t.stop = options.stop;
  t.keep_scans = true;
  egomotion::LogTrackResult r = egomotion::TrackLog(*source, t);
  if (r.stopped) throw Interrupted();  // before anything was mapped: no output
  if (r.online.empty()) {
    throw InputError(log, "no LRF scan between --from and --to to estimate the poses from");
  }
  if (t.optimise && r.scans < 2) {
    throw InputError(log,
                     "has a single LRF scan: too short to optimise a trajectory (use --pose "
                     "egomotion)");
  }
  if (t.optimise && !r.graph.usable) {
    throw InputError(log, "the pose graph could not be optimised (" + r.graph.solver_report +
                              "); map it with --pose egomotion");
  }
  return r;
}

// A trajectory against the reference at its own times: consecutive pairs within 10 cm and
// 2 degrees (egomotion::WithinSuccess), errors, travelled distance, the error at the end,
// ATE and the relative pose error over 1 m and 10 m (core/trajectory_metrics.h).
struct PoseFigures {
  long pairs = 0, success = 0;
  double median_translation_m = 0.0, median_rotation_deg = 0.0, travelled_m = 0.0;
  std::optional<double> end_error_m;
  std::optional<AbsoluteTrajectoryError> ate;
  std::optional<RelativePoseError> rpe_1m, rpe_10m;
  json ToJson() const {
    auto rpe = [](const std::optional<RelativePoseError>& e) {
      return e ? json{{"mean_translation_m", e->mean_translation_m},
                      {"mean_rotation_deg", e->mean_rotation_rad * 180.0 / M_PI},
                      {"pairs", e->count}}
               : json();
    };
    return {{"pairs", pairs},
            {"success_share", pairs ? static_cast<double>(success) / pairs : 0.0},
            {"median_translation_error_m", median_translation_m},
            {"median_rotation_error_deg", median_rotation_deg},
            {"travelled_m", travelled_m},
            {"end_error_m", end_error_m ? json(*end_error_m) : json()},
            {"ate_m", ate ? json(ate->rmse_m) : json()},
            {"rpe_1m", rpe(rpe_1m)},
            {"rpe_10m", rpe(rpe_10m)}};
  }
};

// The turn by which two trajectories' 1 m windows must differ to count as off the reference
// ("1 m windows off it" in the summary): the RPE over 1 m asked of issue 13 (0.5 degree).
constexpr double kWindowOffRad = 0.5 * M_PI / 180.0;

// The scans the tracker kept, put together by `poses` and by `truth`: consecutive pairs
// (ComparePairAlignment) and 1 m windows (CompareWindowAlignment).
struct Alignments {
  egomotion::PairAlignment pairs, windows_1m;
};
std::optional<Alignments> AlignmentAgainst(const egomotion::LogTrackResult& track,
                                           const Trajectory& poses, const Trajectory& truth,
                                           const LrfConfig& lrf) {
  const Pose2 robot_T_lrf = lrf.mount.planar();
  std::vector<const egomotion::Points2*> scans;
  std::vector<Pose2> est, ref;
  for (size_t i = 0; i < track.scan_times.size(); ++i) {
    const auto e = poses.At(track.scan_times[i]);
    const auto r = truth.At(track.scan_times[i]);
    if (!e || !r) continue;
    scans.push_back(&track.scan_points[i]);
    est.push_back(*e * robot_T_lrf);
    ref.push_back(*r * robot_T_lrf);
  }
  if (scans.size() < 2) return std::nullopt;
  return Alignments{egomotion::ComparePairAlignment(scans, est, ref),
                    egomotion::CompareWindowAlignment(scans, est, ref, 1.0, kWindowOffRad)};
}

json AlignmentJson(const egomotion::PairAlignment& a) {
  return {{"pairs", a.pairs},
          {"median_residual_estimate_m", a.median_estimate_m},
          {"median_residual_reference_m", a.median_reference_m},
          {"misses", a.misses},
          {"misses_estimate_aligns_tighter", a.misses_estimate_tighter}};
}

PoseFigures EvaluatePoses(const Trajectory& poses, const Trajectory& truth) {
  PoseFigures f;
  std::vector<Pose2> est, ref;
  for (const StampedPose& p : poses.poses()) {
    if (const auto t = truth.At(p.time_s)) {
      est.push_back(p.pose);
      ref.push_back(*t);
    }
  }
  std::vector<double> terr, rerr;
  for (size_t i = 1; i < est.size(); ++i) {
    const Pose2 err = Between(Between(ref[i - 1], ref[i]), Between(est[i - 1], est[i]));
    ++f.pairs;
    terr.push_back(err.translation().norm());
    rerr.push_back(std::fabs(err.theta) * 180.0 / M_PI);
    f.success += egomotion::WithinSuccess(err);
    f.travelled_m += (ref[i].translation() - ref[i - 1].translation()).norm();
  }
  f.median_translation_m = Percentile(terr, 0.5);
  f.median_rotation_deg = Percentile(rerr, 0.5);
  if (!est.empty()) f.end_error_m = (est.back().translation() - ref.back().translation()).norm();
  f.ate = ComputeAte(est, ref);
  f.rpe_1m = ComputeRpe(est, ref, 1.0);
  f.rpe_10m = ComputeRpe(est, ref, 10.0);
  return f;
}

json TrackReport(const egomotion::LogTrackResult& t) {
  return {{"pairs", t.pairs},
          {"failed", t.failed},
          {"degenerate", t.degenerate},
          {"features_icp_disagreed", t.disagreements},
          {"local_map_matched", t.map_matched}};
}

json GraphReport(const egomotion::PoseGraphSummary& g) {
  return {{"nodes", g.nodes},
          {"submaps", g.submaps},
          {"closure_searches", g.closure_searches},
          {"closures_found", g.closures_found},
          {"closures_accepted", g.closures_accepted},
          {"closures_rejected", g.closures_rejected},
          {"closures_refused_degenerate", g.closures_refused},
          {"closures_inconsistent", g.closures_inconsistent},
          {"doubt_episodes", g.doubt_episodes},
          {"doubt_episodes_resolved", g.episodes_resolved},
          {"global_searches", g.global_searches},
          {"cost_before", g.cost_before},
          {"cost_after", g.cost_after},
          {"iterations", g.iterations},
          {"converged", g.converged},
          {"usable", g.usable},
          {"solver", g.solver_report},
          {"memory_bytes", g.memory_bytes},
          {"search_ms", g.search_ms},
          {"optimise_ms", g.optimise_ms}};
}

// The log's contents (a pass without images), checked for what the pose source needs.
io::LogSummary InspectLog(const std::string& log, io::ReadOptions read, mapping::PoseSource pose) {
  read.load_images = false;
  io::LogSummary contents;
  {
    auto first = io::OpenLog(log, read);
    contents = io::SummarizeLog(*first);
  }
  if (StreamCount(contents, "LASER") == 0) {
    throw InputError(log, "has no LASER records: the LRF is needed (ego-motion, LRF layer)");
  }
  if (pose == mapping::PoseSource::kTruth && !contents.has_truth) {
    throw InputError(log, "has no TRUTH records (or corrected poses) for --pose truth");
  }
  if (pose == mapping::PoseSource::kOdometry && StreamCount(contents, "ODOM") == 0) {
    throw InputError(log, "has no ODOM records for --pose odometry");
  }
  return contents;
}

bool Estimated(mapping::PoseSource pose) {
  return pose == mapping::PoseSource::kEgomotion || pose == mapping::PoseSource::kSlam;
}

// The progress callback of the mapping pass: the share of the log's time span between --from
// and --to that is mapped, at the pass's first frame (the user sees it start), then about
// twice a second.
std::function<void(double)> ProgressReporter(const io::LogSummary& contents,
                                             const BuildOptions& options, Clock::time_point wall0,
                                             long* frames) {
  double t_first = 1e300, t_last = -1e300;
  for (const auto& s : contents.streams) {
    if (s.count == 0) continue;
    t_first = std::min(t_first, s.first_time_s);
    t_last = std::max(t_last, s.last_time_s);
  }
  t_first = std::max(t_first, options.from_s);
  t_last = std::min(t_last, options.to_s);
  const double span = std::max(1e-9, t_last - t_first);
  return [=, &options, last_report = Clock::time_point{}](double t) mutable {
    ++*frames;
    if (!options.progress) return;
    const auto now = Clock::now();
    if (now - last_report < std::chrono::milliseconds(500)) return;
    last_report = now;
    BuildProgress p;
    p.fraction = std::clamp((t - t_first) / span, 0.0, 1.0);
    p.frames = *frames;
    const double elapsed = std::chrono::duration<double>(now - wall0).count();
    p.frames_per_s = elapsed > 0 ? *frames / elapsed : 0.0;
    p.eta_s = p.fraction > 0 ? elapsed * (1.0 - p.fraction) / p.fraction : 0.0;
    options.progress(p);
  };
}

// --save-clouds: each stereo frame's cloud under d/clouds/, and a row of frames.tsv.
std::function<void(const StereoRecord&, const Pose2&)> CloudWriter(const SensorConfig& sensors,
                                                                   const fs::path& d,
                                                                   std::string* frames_tsv) {
  fs::create_directories(d / "clouds");
  *frames_tsv = "# file time_s x_m y_m theta_rad (the robot pose the frame was mapped at)\n";
  return [&sensors, d, frames_tsv, index = 0L](const StereoRecord& st, const Pose2& pose) mutable {
    char name[32], row[160];
    std::snprintf(name, sizeof(name), "%06ld.pcd", index++);
    mapping::WriteFrameCloud(sensors, st.disparity, pose, (d / "clouds" / name).string());
    std::snprintf(row, sizeof(row), "%s %.6f %.6f %.6f %.6f\n", name, st.time_s, pose.x, pose.y,
                  pose.theta);
    *frames_tsv += row;
  };
}

// The mapping pass: every record into the map at the pose source's poses.
mapping::MapLogResult MapRecords(const std::string& log, io::RecordSource& source,
                                 const egomotion::LogTrackResult& track,
                                 const io::LogSummary& contents, const BuildOptions& options,
                                 Clock::time_point wall0, const fs::path& d,
                                 mapping::MapBuilder* map, std::string* frames_tsv) {
  long frames = 0;
  mapping::MapLogOptions run;
  run.pose_source = options.pose;
  if (Estimated(options.pose)) {
    run.poses = options.pose == mapping::PoseSource::kSlam ? &track.optimised : &track.online;
  }
  run.from_s = options.from_s;
  run.to_s = options.to_s;
  run.stop = options.stop;
  if (options.save_clouds) run.on_stereo = CloudWriter(source.sensors(), d, frames_tsv);
  run.progress = ProgressReporter(contents, options, wall0, &frames);
  mapping::MapLogResult result = mapping::MapLog(source, map, run);
  if (result.lrf_scans == 0 && result.stereo_frames == 0) {
    if (result.stopped) throw Interrupted();  // stopped before anything was mapped: no output
    throw InputError(log, "nothing to map between --from and --to (or no poses for it)");
  }
  map->Finish();
  return result;
}

// The maps and the panel, over the whole map or the final window; the block exported.
mapping::CellBox WriteMaps(const mapping::MapBuilder& map, const Trajectory& poses, bool window,
                           const fs::path& d) {
  const Pose2 final_pose = poses.empty() ? Pose2() : poses.poses().back().pose;
  const mapping::CellBox block = window ? map.Window(final_pose) : mapping::ExportBounds(map);
  mapping::WriteLayers(map, block, d.string());
  mapping::WriteOctree(map, (d / "map.bt").string());
  mapping::WriteObstacleCloud(map, (d / "obstacles.pcd").string());
  viz::WritePanel((d / "panel.png").string(), map, block, final_pose, &poses);
  return block;
}

// The trajectories (TUM) and their figure: odometry moved to the map poses' start, the
// online estimate beside the optimised one for slam, the reference.
void WriteTrajectories(const mapping::MapLogResult& result, const egomotion::LogTrackResult& track,
                       mapping::PoseSource pose, const fs::path& d) {
  const Trajectory& poses = result.poses;
  io::WriteTum((d / "trajectory.tum").string(), poses);
  io::WriteTum((d / "odometry.tum").string(), result.odometry);
  if (!result.truth.empty()) io::WriteTum((d / "reference.tum").string(), result.truth);
  const Pose2 start = poses.empty() ? Pose2() : poses.poses().front().pose;
  const Trajectory odometry_plot = Aligned(result.odometry, start);
  std::vector<viz::Estimate> estimates;
  if (pose == mapping::PoseSource::kSlam) {
    estimates.push_back({&track.online, "online ego-motion (before the pose graph)"});
  }
  estimates.push_back({&poses, std::string("map poses (") + NameOf(pose) + ")"});
  viz::WriteTrajectoryFigure((d / "trajectory.png").string(), result.truth, "truth / reference",
                             odometry_plot, estimates);
}

json InputsReport(const std::string& log, const io::RecordSource& source,
                  const BuildOptions& options) {
  return {{"log", log},
          {"format", source.format()},
          {"config_file", options.config_path},
          {"pose_source", NameOf(options.pose)},
          {"from_s", options.from_s > -1e299 ? json(options.from_s) : json()},
          {"to_s", options.to_s < 1e299 ? json(options.to_s) : json()},
          {"window", options.window},
          {"save_clouds", options.save_clouds},
          {"skip_bad", options.skip_bad}};
}

json CountsReport(const mapping::MapLogResult& result, const mapping::MapBuilder& map,
                  const io::RecordSource& source, const mapping::CellBox& block) {
  json skipped = json::array();
  for (const auto& r : source.skipped())
    skipped.push_back({{"line", r.line}, {"reason", r.reason}});
  return {{"lrf_scans", result.lrf_scans},
          {"stereo_frames", result.stereo_frames},
          {"stereo_frames_blank", map.counters().stereo_frames_blank},
          {"without_pose", result.without_pose},
          {"skipped_records", source.skipped_count()},
          {"skipped_examples", skipped},
          {"obstacle_voxels_inserted", map.counters().obstacle_voxels_inserted},
          {"lrf_voxels_inserted", map.counters().lrf_voxels_inserted},
          {"stereo_cells_skipped_by_visibility", map.counters().stereo_cells_skipped},
          {"map_cells_exported", block.width() * block.height()}};
}

json MoversReport(const mapping::MapBuilder& map, BuildSummary* s) {
  const mapping::MoverSummary movers = map.movers().Summary();
  s->movers = movers.movers;
  s->mover_longest_m = movers.longest_m;
  return {{"tracks_started", movers.tracks},
          {"tracks", movers.movers},
          {"longest_m", movers.longest_m},
          {"total_length_m", movers.total_m},
          {"lrf_returns_left_out", map.counters().lrf_mover_returns},
          {"stereo_points_left_out", map.counters().stereo_mover_points}};
}

// Per observation: its map update, plus ego-motion for the scans.
std::vector<double> ObservationMs(const mapping::MapLogResult& result,
                                  const egomotion::LogTrackResult& track) {
  std::vector<double> frame_ms = result.stereo_ms;
  for (size_t i = 0; i < result.lrf_ms.size(); ++i) {
    frame_ms.push_back(result.lrf_ms[i] + (i < track.ms.size() ? track.ms[i] : 0.0));
  }
  return frame_ms;
}

// Against truth (or a Carmen log's corrected poses): the pose source's errors, scan to scan
// (success = within 10 cm and 2 degrees), accumulated, ATE and RPE; for slam also the
// online trajectory's, beside them.
void ReportPoseErrors(const mapping::MapLogResult& result, const egomotion::LogTrackResult& track,
                      mapping::PoseSource pose, const LrfConfig& lrf, BuildSummary* s,
                      json* report) {
  const Trajectory& poses = result.poses;
  if (result.truth.empty() || pose == mapping::PoseSource::kTruth || poses.size() <= 1) return;
  const PoseFigures f = EvaluatePoses(poses, result.truth);
  if (f.pairs > 0) s->egomotion_success = static_cast<double>(f.success) / f.pairs;
  s->end_error_m = f.end_error_m;
  s->travelled_m = f.travelled_m;
  if (f.ate) s->ate_m = f.ate->rmse_m;
  if (f.rpe_1m) s->rpe_1m = {f.rpe_1m->mean_translation_m, f.rpe_1m->mean_rotation_rad};
  (*report)["pose_errors"] = f.ToJson();
  if (const auto a = AlignmentAgainst(track, poses, result.truth, lrf)) {
    s->alignment = a->pairs;
    s->window_alignment = a->windows_1m;
    (*report)["pose_errors"]["scan_alignment"] = AlignmentJson(a->pairs);
    (*report)["pose_errors"]["window_alignment_1m"] = AlignmentJson(a->windows_1m);
    (*report)["pose_errors"]["window_alignment_1m"]["off_deg"] = kWindowOffRad * 180.0 / M_PI;
  }
  if (pose != mapping::PoseSource::kSlam) return;
  const PoseFigures online = EvaluatePoses(track.online, result.truth);
  (*report)["pose_errors_online"] = online.ToJson();
  if (online.ate) s->online_ate_m = online.ate->rmse_m;
  if (online.rpe_1m) {
    s->online_rpe_1m = {online.rpe_1m->mean_translation_m, online.rpe_1m->mean_rotation_rad};
  }
  if (online.pairs > 0) s->online_success = static_cast<double>(online.success) / online.pairs;
}

// Which of the world's objects the free-space map frees, and how much of each.
void ReportObjectsFreed(const std::string& world_file, const mapping::MapBuilder& map,
                        BuildSummary* s, json* report) {
  const sim::World world = sim::LoadWorld(world_file);
  const std::vector<ObjectFreed> freed = ObjectsFreed(world, map, map.sensors().robot.height_m);
  json list = json::array();
  for (const ObjectFreed& f : freed) {
    list.push_back({{"index", f.index},
                    {"world_line", f.source_line},
                    {"observed_cells", f.observed},
                    {"free_cells", f.free},
                    {"description", Describe(f)}});
    if (s->objects_freed_worst.size() < 5) s->objects_freed_worst.push_back(Describe(f));
  }
  s->objects_freed = static_cast<int>(freed.size());
  s->objects = static_cast<int>(world.objects.size());
  (*report)["map_accuracy"]["objects"] = world.objects.size();
  (*report)["map_accuracy"]["objects_with_free_cells"] = std::move(list);
}

// Map accuracy against the simulator's truth map, when the log has one (a log v1's
// truth/, or the truth/ beside a bag).
void ReportMapAccuracy(const std::string& log, const mapping::MapBuilder& map,
                       const mapping::MapLogResult& result, BuildSummary* s, json* report) {
  const fs::path truth_map = (io::IsBagPath(log) ? fs::path(log).parent_path() : fs::path(log)) /
                             "truth" / "occupancy.yaml";
  if (!(fs::is_directory(log) || io::IsBagPath(log)) || !fs::exists(truth_map) ||
      result.truth.empty()) {
    return;
  }
  const io::GrayMap truth = io::ReadMapServer(truth_map.string());
  const mapping::MapAccuracy acc = mapping::EvaluateMap(map, truth, result.truth);
  s->false_free_share = acc.false_free_share();
  s->free_coverage = acc.free_coverage();
  (*report)["map_accuracy"] = {{"truth_occupied_observed", acc.truth_occupied_observed},
                               {"false_free", acc.false_free},
                               {"false_free_share", acc.false_free_share()},
                               {"truth_free_near_path", acc.truth_free_near_path},
                               {"free_near_path", acc.free_near_path},
                               {"free_coverage", acc.free_coverage()}};
  const fs::path world_file = truth_map.parent_path().parent_path() / "world.yaml";
  if (!fs::exists(world_file)) return;
  try {
    ReportObjectsFreed(world_file.string(), map, s, report);
  } catch (const std::exception& e) {  // a figure of the evaluation: the maps stand without it
    (*report)["map_accuracy"]["objects_error"] = e.what();
  }
}

// report.json and the summary of a finished mapping pass.
json Report(const std::string& log, const Config& config, const BuildOptions& options,
            const io::RecordSource& source, const mapping::MapBuilder& map,
            const mapping::MapLogResult& result, const egomotion::LogTrackResult& track,
            const mapping::CellBox& block, Clock::time_point wall0, BuildSummary* s) {
  const Trajectory& poses = result.poses;
  s->partial = result.stopped;
  s->lrf_only = !map.stereo_present();
  s->lrf_scans = result.lrf_scans;
  s->stereo_frames = result.stereo_frames;
  s->skipped_records = source.skipped_count();
  s->log_duration_s =
      poses.empty() ? 0.0 : poses.poses().back().time_s - poses.poses().front().time_s;
  const std::vector<double> frame_ms = ObservationMs(result, track);
  s->median_frame_ms = Percentile(frame_ms, 0.5);
  s->p95_frame_ms = Percentile(frame_ms, 0.95);

  json report;
  report["omninav"] = "0.1.0";
  report["partial"] = s->partial;
  report["inputs"] = InputsReport(log, source, options);
  report["config_effective_yaml"] = io::ConfigToYaml(config);
  report["sensors_yaml"] = io::SensorConfigToYaml(source.sensors());
  report["lrf_only"] = s->lrf_only;
  if (s->lrf_only) {
    report["notes"] = json::array(
        {"no stereo in this log: the stereo layer and heights are absent, the free-space map "
         "is the LRF layer's"});
  }
  report["sensor_health"] = SensorHealth(result, map, options.pose, &s->health_notes);
  report["clock"] = ClockReport(source.clocks(), &s->clock_notes);
  report["counts"] = CountsReport(result, map, source, block);
  report["movers"] = MoversReport(map, s);
  s->wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  report["timings"] = {
      {"stereo_update", Timing(result.stereo_ms)},
      {"lrf_update", Timing(result.lrf_ms)},
      {"egomotion", Timing(track.ms)},
      {"per_observation", Timing(frame_ms)},
      {"wall_s", s->wall_s},
      {"log_duration_s", s->log_duration_s},
      {"faster_than_real_time", s->wall_s > 0 ? s->log_duration_s / s->wall_s : 0.0}};
  if (Estimated(options.pose)) report["egomotion"] = TrackReport(track);
  if (options.pose == mapping::PoseSource::kSlam) {
    report["pose_graph"] = GraphReport(track.graph);
    s->graph = track.graph;
  }
  ReportPoseErrors(result, track, options.pose, source.sensors().lrf, s, &report);
  ReportMapAccuracy(log, map, result, s, &report);
  return report;
}

}  // namespace

// A first pass without images (what the log holds; the poses for egomotion and slam), then
// the mapping pass into a staged directory, the exports and the report; the directory
// appears only when all of it is written.
BuildSummary BuildMaps(const std::string& log, const std::string& out,
                       const BuildOptions& options) {
  const auto wall0 = Clock::now();
  Config config;
  if (!options.config_path.empty()) config = io::LoadConfig(options.config_path);
  if (options.visibility) config.mapping.visibility = *options.visibility;
  io::ReadOptions read = ReadOptionsFor(config, options.skip_bad, options.sensors_path);
  const io::LogSummary contents = InspectLog(log, read, options.pose);
  // Staged before the poses are tracked, so that an output that exists is refused at once,
  // not after minutes of work.
  io::StagedDirectory dir(out, options.force);
  const fs::path d(dir.path());
  egomotion::LogTrackResult track;
  if (Estimated(options.pose)) track = TrackPoses(log, read, options, config.egomotion);

  read.load_images = true;
  auto source = io::OpenLog(log, read);
  mapping::MapBuilder map(MappingOptionsFor(source->sensors(), config),
                          MappingSensors(source->sensors(), config));
  std::string frames_tsv;
  const mapping::MapLogResult result =
      MapRecords(log, *source, track, contents, options, wall0, d, &map, &frames_tsv);
  const mapping::CellBox block = WriteMaps(map, result.poses, options.window, d);
  WriteTrajectories(result, track, options.pose, d);

  BuildSummary s;
  s.out_dir = out;
  const json report = Report(log, config, options, *source, map, result, track, block, wall0, &s);
  if (options.save_clouds) io::WriteFileAtomic((d / "clouds" / "frames.tsv").string(), frames_tsv);
  io::WriteFileAtomic((d / "report.json").string(), report.dump(2) + "\n");
  dir.Commit();
  return s;
}

std::string FormatBuildSummary(const BuildSummary& s) {
  std::string out;
  auto add = [&](const char* name, const std::string& value) {
    out += Printf("  %-26s ", name) + value + "\n";
  };
  out += s.partial ? "partial maps (stopped before the end of the log) in " + s.out_dir + "\n"
                   : "maps in " + s.out_dir + "\n";
  add("LRF scans / stereo frames", std::to_string(s.lrf_scans) + " / " +
                                       std::to_string(s.stereo_frames) +
                                       (s.lrf_only ? " (LRF only)" : ""));
  if (s.skipped_records > 0) add("records skipped", std::to_string(s.skipped_records));
  add("per observation",
      Printf("median %.2f ms, 95th percentile %.2f ms", s.median_frame_ms, s.p95_frame_ms));
  add("throughput", Printf("%.1f s of log in %.1f s wall (%.0fx real time)", s.log_duration_s,
                           s.wall_s, s.wall_s > 0 ? s.log_duration_s / s.wall_s : 0));
  if (s.false_free_share) {
    add("false-free / coverage",
        Printf("%.3f%% / %.2f%%", 100.0 * *s.false_free_share, 100.0 * *s.free_coverage));
  }
  if (s.objects_freed) {
    add("objects with free cells", Printf("%d of %d", *s.objects_freed, *s.objects));
    for (const std::string& d : s.objects_freed_worst) add("  freed", d);
  }
  if (s.movers > 0) {
    add("movers", Printf("%ld tracked, kept out of the maps (longest track %.1f m)", s.movers,
                         s.mover_longest_m));
  }
  if (s.graph) {
    const egomotion::PoseGraphSummary& g = *s.graph;
    add("pose graph",
        Printf("%ld nodes, %ld submaps; loop closures %ld found, %ld accepted, "
               "%ld rejected; cost %.4g -> %.4g%s",
               g.nodes, g.submaps, g.closures_found, g.closures_accepted, g.closures_rejected,
               g.cost_before, g.cost_after, g.converged ? "" : " (not converged)"));
    if (g.doubt_episodes > 0) {
      add("doubtful links",
          Printf("%ld episodes, %ld resolved by global closures (%ld searches, %ld closures "
                 "inconsistent)",
                 g.doubt_episodes, g.episodes_resolved, g.global_searches,
                 g.closures_inconsistent));
    }
  }
  // With slam, each figure of the optimised trajectory has the online one's beside it.
  auto online = [&](const std::optional<double>& v, const char* format) {
    return v ? Printf(format, *v) : std::string();
  };
  if (s.egomotion_success) {
    add("pose pairs within 10cm/2deg",
        Printf("%.1f%%", 100.0 * *s.egomotion_success) +
            online(
                s.online_success ? std::optional<double>(100.0 * *s.online_success) : std::nullopt,
                " (online %.1f%%)"));
  }
  if (s.alignment && s.alignment->misses > 0) {
    const egomotion::PairAlignment& a = *s.alignment;
    add("pairs off the reference",
        Printf("%ld; on %ld of them the estimate aligns the two scans tighter (median "
               "nearest-point distance over all pairs: estimate %.1f cm, reference %.1f cm)",
               a.misses, a.misses_estimate_tighter, 100.0 * a.median_estimate_m,
               100.0 * a.median_reference_m));
  }
  if (s.window_alignment && s.window_alignment->misses > 0) {
    const egomotion::PairAlignment& a = *s.window_alignment;
    add("1 m windows off it",
        Printf("%ld of %ld turn over %.1f deg off; on %ld of them the estimate aligns the two "
               "scans tighter (median: estimate %.1f cm, reference %.1f cm)",
               a.misses, a.pairs, kWindowOffRad * 180.0 / M_PI, a.misses_estimate_tighter,
               100.0 * a.median_estimate_m, 100.0 * a.median_reference_m));
  }
  if (s.ate_m) add("ATE", Printf("%.3f m", *s.ate_m) + online(s.online_ate_m, " (online %.3f m)"));
  if (s.rpe_1m) {
    add("RPE over 1 m",
        Printf("%.3f m, %.2f deg", s.rpe_1m->first, s.rpe_1m->second * 180.0 / M_PI) +
            (s.online_rpe_1m ? Printf(" (online %.3f m, %.2f deg)", s.online_rpe_1m->first,
                                      s.online_rpe_1m->second * 180.0 / M_PI)
                             : std::string()));
  }
  if (s.end_error_m && s.travelled_m && *s.travelled_m > 0) {
    add("end error", Printf("%.2f m over %.1f m (%.1f%%)", *s.end_error_m, *s.travelled_m,
                            100.0 * *s.end_error_m / *s.travelled_m));
  }
  for (const std::string& note : s.clock_notes) add("clock note", note);
  for (const std::string& note : s.health_notes) add("sensor note", note);
  return out;
}

}  // namespace omninav::pipeline
