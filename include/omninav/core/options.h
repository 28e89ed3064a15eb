#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "omninav/core/sensor_config.h"

namespace omninav {

// Every tunable of omninav, as plain data with the defaults the paper gives (section
// numbers refer to ../shared/reference/paper.txt). data/config/default.yaml spells the
// same values out; a YAML file may set any subset, and an unknown key is an error.

struct GridOptions {
  double resolution_m = 0.05;  // Sec. V: 5 cm cells
  int window_cells = 200;      // Sec. V: 200 x 200 robot-centred window
};

// Observation model of one sensor for Bayes' rule, eqs. (1) and (2).
struct SensorModelOptions {
  double p_detect_given_occupied = 0.7;  // P(O|E)
  double p_detect_given_free = 0.3;      // P(O|not E)
  int observation_threshold = 5;         // Sec. II-B.2: "undecided with observation" above it
};

enum class VisibilityMode { kOff, kRay, kCell };

// Moving obstacles seen by the LRF (issue 17, mapping::MoverTracker): a scan's returns in
// cells the LRF layer already holds free are segmented into person-sized clusters, tracked
// with a constant-velocity Kalman filter, and kept out of the static layers.
struct MoverOptions {
  bool enabled = true;
  double cluster_gap_m = 0.2;      // consecutive returns nearer than this: one cluster
  double max_extent_m = 0.9;       // ... no wider than this (a person, not a wall)
  int min_points = 3;              // ... of at least this many returns
  double dynamic_share = 0.5;      // a new track: this share of its returns in free cells
  double person_radius_m = 0.25;   // a mover's footprint; its centre lies behind the returns
  double gate_m = 0.6;             // a cluster continues the track predicted this near
  double accel_sigma_mps2 = 2.0;   // the filter's process noise
  double position_sigma_m = 0.05;  // ... and its measurement noise
  int confirm_hits = 3;            // a track is a mover after this many detections
  double confirm_move_m = 0.3;     // ... and once it has moved this far
  double tentative_s = 2.0;        // a track not a mover by then is static: dropped
  double lost_s = 1.0;             // a track unseen this long is dropped
  double stationary_mps = 0.1;     // a mover slower than this ...
  double stationary_s = 5.0;       // ... for this long is static again: dropped
  double mask_margin_m = 0.1;      // its returns and stereo points within this of its disc
  double predict_s = 1.5;          // the planner keeps clear of where it will be so long
};

struct MappingOptions {
  GridOptions grid;
  double prior = 0.5;               // P(E) before any observation
  double obstacle_threshold = 0.7;  // Sec. II-B.2: obstacle if P > 0.7
  double free_threshold = 0.2;      // Sec. II-B.2: free space if P < 0.2
  double clamp_min = 0.02;          // probabilities are kept within [clamp_min, clamp_max]
  double clamp_max = 0.98;          // so that a cell can still change its mind
  SensorModelOptions stereo{0.7, 0.3, 5};
  SensorModelOptions lrf{0.9, 0.1, 1};
  double stereo_range_k = 2.0;            // occupied interval from d -/+ k * disparity_sigma
  double lrf_range_halfwidth_m = 0.05;    // occupied interval R -/+ this (constant, footnote 1)
  double floor_margin_m = 0.05;           // stereo points below this height are floor
  double stereo_max_range_m = 4.5;        // stereo clears free space out to this range
  double stereo_obstacle_range_m = 4.5;   // and marks obstacles out to this one
  double floor_sigma_k = 3.0;             // a pixel is floor within d_floor -/+ k * sigma
  int stereo_min_support = 2;             // obstacle points needed to accept a column's R
  int stereo_interval_pixels = 16;        // R's interval shrinks as 1/sqrt(min(pixels, this))
  double stereo_interval_ref_m = 0.0;     // O over a wider interval is weaker (0: the paper)
  bool lrf_resolves_stereo_range = true;  // stereo O at the LRF's obstacle in its interval
  bool stereo_snap_to_range = true;       // a column's surface pixels go into OctoMap at R
  // A stereo column shows a cell free only where its lines of sight pass through every height
  // there from this one up to the robot's, neighbouring lines no more than this many rows
  // apart (0 m: off, the paper's free space up to R). 8 for disparity logs, whose source leaves
  // holes where it cannot match; image-pair logs take StereoMatcherOptions::free_sight_gap_rows.
  double stereo_free_sight_height_m = 0.15;
  double stereo_free_sight_gap_rows = 8.0;
  // The thinnest obstacle the stereo's free evidence is weighed against: where neighbouring
  // lines of sight pass a cell farther apart than this, a free event there counts only this
  // share of the gap (0: off, every free event counts fully).
  double stereo_thin_obstacle_m = 0.0;
  // Whether a cell a column leaves uncovered, or one in a direction without a measurement,
  // counts as observed (the paper's "undecided with observation", which takes the LRF's
  // word): yes for a source that leaves holes where it cannot match; image-pair logs take
  // StereoMatcherOptions::count_uncovered (no).
  bool stereo_count_uncovered = true;
  bool fusion_height_check = false;      // LRF free beats a stereo obstacle spanning its plane
  int fusion_min_views = 3;              // ... in at least this many views
  double fusion_surface_radius_m = 0.3;  // ... and within this of an LRF obstacle (0 = anywhere)
  // The OctoMap tree's sensor model (octomap_server's sensor_model/hit, miss, min, max): a
  // stereo obstacle point's voxel is a hit, a voxel a line of sight passes through a miss.
  double octree_prob_hit = 0.7;
  double octree_prob_miss = 0.4;
  double octree_clamp_min = 0.1192;
  double octree_clamp_max = 0.971;
  // A column's height statistics (the views counted in its voxels) hold while one of its
  // voxels is at or above this probability: one looked through until all are below it is
  // observed free and has none. OctoMap's occupied/free threshold is 0.5; a voxel beside a
  // thin object, hit by some views and looked through by others, hovers around it; 0.25
  // takes a voxel hit once out after five looks through it.
  double octree_free_below = 0.25;
  // A surface goes into the tree (hits) only where its range interval is at most this wide
  // either side (with stereo_snap_to_range: the run's interval); farther views of it only
  // look through the tree's voxels in front of it. Wider intervals would smear voxels in
  // front of and behind every surface, and those behind no later view can clear.
  double octree_max_halfwidth_m = 0.15;
  // The LRF's returns (those within lrf_max_range_m, not on a tracked mover) go into the tree
  // as hits at the scan plane's voxel: the tree is the store of the obstacle geometry both
  // sensors measure (a chair leg 3 cm thick, which the stereo resolves only near, the LRF
  // sees at 4 m). Its misses stay the stereo's lines of sight; the LRF layer stays 2D, and
  // the height statistics count the stereo's views only.
  bool octree_lrf_hits = true;
  double lrf_max_range_m = 15.0;     // LRF returns farther than this only clear space
  bool floor_free_evidence = true;   // beyond the paper: free floor seen past obstacles
  double no_return_range_m = 5.0;    // directions without a measurement count up to here
  double stereo_blank_share = 0.01;  // a frame matching fewer pixels is a blackout: left out
  VisibilityMode visibility = VisibilityMode::kCell;  // Sec. III, eq. (3)
  double visibility_sigma_factor = 2.0;               // the 2.0 of eq. (3)
  int visibility_min_heights = 3;       // height observations an old obstacle needs to count
  int visibility_conflict_heights = 7;  // ... and to make `ray` update the whole ray
  MoverOptions movers;
};

// Sensor faults the simulator can inject (all off by default; `omninav simulate --fault NAME`
// switches one on with the values of sim::ApplyFaultPreset).
struct FaultOptions {
  double lrf_outage_rate = 0.0;         // per scan: chance that an LRF outage starts there
  int lrf_outage_scans = 5;             // whole scans missing per outage
  double stereo_blackout_rate = 0.0;    // per frame: chance that a stereo blackout starts there
  int stereo_blackout_frames = 10;      // frames without a single match per blackout
  double stuck_wheel_start_s = 0.0;     // the left wheel's encoder stops counting here ...
  double stuck_wheel_duration_s = 0.0;  // ... for this long (0: never)
  double wheel_track_m = 0.5;           // distance between the wheels, for the stuck wheel
  double timestamp_jitter_s = 0.0;      // 1-sigma error of LASER and STEREO time stamps

  bool any() const {
    return lrf_outage_rate > 0 || stereo_blackout_rate > 0 || stuck_wheel_duration_s > 0 ||
           timestamp_jitter_s > 0;
  }
};

// The simulator's sensor rates and noise, beyond the geometry in sensors.yaml.
// The simulator's panoramic intensity images (sim::PanoramaRenderer, issue 16): rendered at
// `scale` times the stereo configuration's resolution (the matcher works there; its
// disparities are taken back to the configured panorama), every surface with a texture
// fixed in the world, and the cameras' faults a real pair has.
struct ImageOptions {
  int scale = 2;                   // 720 x 100 pixels for the paper's 360 x 50 panorama
  double texture_cell_m = 0.04;    // the texture's finest detail on the surfaces
  double texture_contrast = 0.35;  // its amplitude, as a share of the mean intensity
  double noise_sigma = 2.0;        // image noise, grey levels (of 255)
  double upper_gain = 1.06;        // the upper camera's gain against the lower's
  double vignetting = 0.15;        // intensity lost at the top and bottom rows
  // Rays per pixel side: a pixel is the mean of samples^2 rays over its area, as a camera's
  // pixel integrates the light over its footprint (single rays alias on surfaces seen at a
  // grazing angle, a table top or the far floor, into a pattern the two views do not share).
  int samples = 2;
};

struct SimulatorOptions {
  bool noise = true;  // false: exact ranges and disparities, no dropouts, exact odometry
  // What the stereo records carry: disparities from the noise model, or the rendered image
  // pairs (ImageOptions) that `build` matches (StereoMatcherOptions).
  StereoInput stereo = StereoInput::kDisparity;
  uint64_t seed = 1;
  double speed_mps = 0.4;          // cruise speed of the unicycle
  double max_turn_rate_rps = 0.8;  // angular speed limit
  double lookahead_m = 0.6;        // pure-pursuit lookahead
  double goal_tolerance_m = 0.1;   // the last waypoint counts as reached within this
  double step_s = 0.01;            // integration step of the motion
  double max_duration_s = 900.0;   // a path that takes longer is an error
  double lrf_rate_hz = 10.0;
  double lrf_time_offset_s = 0.0;
  double lrf_dropout = 0.002;  // share of beams with no return
  double stereo_rate_hz = 10.0;
  double stereo_time_offset_s = 0.05;  // not synchronous with the LRF
  double stereo_dropout = 0.10;        // share of textured pixels the matcher misses
  double stereo_outlier = 0.003;       // share of pixels with a random disparity
  double odom_rate_hz = 50.0;
  double odom_scale_error = 0.01;               // systematic: wheels 1% too large
  double odom_heading_drift_rad_per_m = 0.004;  // systematic heading drift per metre driven
  double odom_trans_sigma_per_sqrt_m = 0.01;    // random walk on the distance
  double odom_rot_sigma_per_sqrt_rad = 0.02;    // random walk on the heading, per turned radian
  double odom_rot_sigma_per_sqrt_m = 0.005;     // random walk on the heading, per metre driven
  FaultOptions faults;
  ImageOptions images;
};

// The stereo matcher that turns a panoramic image pair into disparities
// (stereo::MatchPanoramas): OpenCV's semi-global matcher (or block matcher) along the
// vertical epipolar lines, at the images' resolution. Sizes and ranges in the images'
// pixels.
enum class MatcherKind { kSgbm, kBm };
struct StereoMatcherOptions {
  MatcherKind kind = MatcherKind::kSgbm;
  int block_size = 5;
  int uniqueness_ratio = 10;     // per cent: the best cost must beat the second by this
  int speckle_window = 100;      // connected regions of fewer pixels are removed
  int speckle_range = 2;         // ... a region: neighbours within this disparity
  int disp12_max_diff = 1;       // left-right check: at most this apart
  double min_valid_share = 0.5;  // of a panorama pixel's block, for it to get a disparity
  // A match needs texture: the lower image's standard deviation over the block, in grey
  // levels, at least this (StereoBM's texture threshold in spirit; SGBM has none). Set it
  // above the camera's noise: uniform surfaces otherwise match their noise.
  double min_texture = 5.0;
  // The matcher's stated 1-sigma disparity error, in panorama pixels (its 1/16 px subpixel
  // step, 1/32 panorama px at scale 2, is inside it): what the mapper takes for a log of
  // image pairs in place of sensors.yaml's disparity_sigma. 0.25: 1.48 times the largest
  // median error on textured surfaces bench/stereo_eval measured (0.16 px, office_loop).
  double disparity_sigma_px = 0.25;
  // Beyond SGBM: a sweep of horizontal planes (Gallup et al.'s plane sweep along the floor's
  // normal) for the surfaces a vertical pair sees slanted - table tops and seats from above,
  // whose disparity changes about a pixel per row, where a block matcher takes the
  // background's. Per plane the upper image is warped onto the lower one and compared by NCC
  // over a window; a pixel takes the plane's disparity where the best plane's NCC is at least
  // sweep_min_ncc and beats by sweep_margin every plane sweep_separation_m or more away, the
  // floor, and every constant disparity a pixel or more from its own (the block matcher's
  // hypothesis: a repetitive texture's shifted copies do as well), and only where it puts the
  // pixel nearer than the matcher did (or the matcher found nothing): a wrong plane can hide
  // nothing.
  bool plane_sweep = true;
  double sweep_min_height_m = 0.2;
  double sweep_max_height_m = 0.9;
  double sweep_step_m = 0.04;
  double sweep_separation_m = 0.08;
  int sweep_window_rows = 3;
  int sweep_window_cols = 5;
  double sweep_min_ncc = 0.7;
  double sweep_margin = 0.15;
  // The sweep also checks the matcher's answers below the horizon. One stands only where its
  // own window agrees with the upper image (NCC over the sweep's window at least
  // sweep_min_match_ncc: SGBM's smoothness fills a patch it cannot match - a table top seen
  // at a grazing angle - with the disparity around it), and where no plane that puts the
  // pixel a pixel or more nearer explains it about as well (NCC at least sweep_veto_min_ncc
  // and within sweep_veto_margin of the answer's): a far answer a nearer surface explains as
  // well is no evidence that the space before it is free. -1: the check is off.
  double sweep_min_match_ncc = 0.5;
  double sweep_veto_margin = 0.0;
  double sweep_veto_min_ncc = 0.5;
  // What the mapper takes for an image-pair log in place of mapping.stereo_free_sight_gap_rows:
  // SGBM fills a patch it cannot match with the disparity around it, so the rows it leaves
  // out may be all there is of a thin surface seen edge-on (a table top from afar), and the
  // rows beside a hole take the background's disparity. 1.5: no missing row is bridged (lines
  // are whole rows apart: at 1 or 2 the test would be decided by rounding).
  double free_sight_gap_rows = 1.5;
  // ... and in place of mapping.stereo_count_uncovered: neither a cell the columns leave
  // uncovered nor a direction without a measurement counts as observed, or the fusion would
  // take the LRF's word for what the matcher lost (a table top: the LRF sees its legs only).
  bool count_uncovered = false;
  // ... and in place of mapping.stereo_thin_obstacle_m: with no row bridged the lines of sight
  // are a row apart (4.8 cm at 2.9 m), and a seat 4 cm thick seen from afar lies between two
  // of them in view after view from the same place, so that free events from afar outvote
  // the few near views that see it. The views from one place are not independent (they miss
  // the seat the same way), so the value is well under the seat's thickness: 1 cm, a free
  // event where the rows are 4.8 cm apart counts 3 of 16 levels.
  double thin_obstacle_m = 0.01;
};

// How the log readers treat time stamps (docs/formats.md "Clocks"). The record order in the
// file is what the robot wrote and is taken as the truth; the stamps are evidence of when
// each record was taken.
struct ClockOptions {
  // A stamp at most this much earlier than the record before it is kept in file order and
  // held at that record's time; one earlier than its own stream by more is unusable.
  double backwards_tolerance_s = 0.1;
  // A log in which no stream has a usable clock: the LRF stream's times are rebuilt from
  // the record order at this rate (neither log format states its rates).
  double nominal_rate_hz = 5.0;
};

// ROS 1 (docs/formats.md "ROS bags", README "ROS"): the topics and tf frames of bags and of
// the nodes. Frame names are compared without a leading '/'.
struct RosOptions {
  std::string scan_topic = "/scan";  // sensor_msgs/LaserScan
  std::string disparity_topic =
      "/stereo/disparity";                     // stereo_msgs/DisparityImage, or
                                               // sensor_msgs/Image (16UC1 as log v1, 32FC1 px)
  std::string odom_topic = "/odom";            // nav_msgs/Odometry
  std::string tf_topic = "/tf";                // tf2_msgs/TFMessage
  std::string tf_static_topic = "/tf_static";  // ... the sensors' mounting, when present
  std::string base_frame = "base_link";
  std::string odom_frame = "odom";
  std::string laser_frame = "laser";
  std::string camera_frame = "stereo";  // the reference (lower) viewpoint
  // A reference pose (truth) when /tf holds truth_parent_frame -> truth_frame.
  std::string truth_parent_frame = "world";
  std::string truth_frame = "base_link_truth";
  // The navigation node (omninav_node): its map frame, what it listens to and drives.
  std::string map_frame = "map";
  std::string goal_topic = "/move_base_simple/goal";  // geometry_msgs/PoseStamped (rviz)
  std::string cmd_vel_topic = "/cmd_vel";             // geometry_msgs/Twist
  struct Node {
    double scan_timeout_s = 0.5;       // no scan for this long: stop, status "sensors stale"
    double stereo_max_age_s = 0.3;     // a stereo frame older than the newest scan by more
                                       // is dropped (counted), not mapped late
    double map_publish_rate_hz = 1.0;  // the maps and the obstacle cloud
  } node;
};

struct InputOptions {
  ClockOptions clock;
};

// Scan-to-map matching in the tracker (egomotion::LocalScanMap, egomotion/local_map.h).
struct LocalMapOptions {
  bool enabled = true;        // false: scan to scan alone, as the paper
  int max_scans = 30;         // key scans kept; beyond, the one farthest from the robot goes
  double key_range_m = 20.0;  // a key keeps its returns within this of its LRF
  // A scan becomes a key when no key is within both of these of its pose.
  double key_distance_m = 0.3;
  double key_angle_rad = 10.0 * M_PI / 180.0;
  // A refinement that moves the scan-to-scan prediction farther than this is refused.
  double max_correction_m = 0.3;
  double max_correction_rad = 5.0 * M_PI / 180.0;
  // A prediction aligning worse than this with the map (mean likelihood) is searched for
  // round it first (a lost scan, a bad pair) within the window below.
  double search_below_score = 0.5;
  double search_window_m = 0.5;
  double search_window_rad = 15.0 * M_PI / 180.0;
  // The refinement is kept only if it aligns no worse than the prediction by this much.
  double max_score_drop = 0.02;
  // The tracker first matches the scan against the map from the motion predicted by
  // odometry (when fused) or the last motion, as Cartographer's local matching does; a
  // match that aligns at least this well (mean likelihood) and fixes every direction is
  // the estimate, and the scan-to-scan estimator runs only otherwise (> 1: always).
  double match_first_score = 0.75;
  // ... and only when the map fixes its weakest direction this well (smaller / larger
  // eigenvalue of the refinement's normal matrix): from the last motion, a near-degenerate
  // match (a corridor) slides along the map and the slide feeds the next prediction.
  double match_first_min_conditioning = 0.15;
  // Without odometry, a match the map does not accept from the last motion (a turn it did not
  // predict, beyond the search window) is tried once more from the features' estimate (Sec.
  // IV), before the scan-to-scan estimator runs.
  bool match_first_from_features = true;
  // The keys' points with a normal are averaged per cell of this size and normal direction
  // (their normals too): a wall that many keys saw, each at a slightly different pose, is one
  // line in the map, not a band whose nearest points jitter the refinement. Points without a
  // normal stay as they are (0: every key's points as they are).
  double target_cell_m = 0.03;
};

// The offline pose graph (egomotion::PoseGraph, egomotion/pose_graph.h).
struct PoseGraphOptions {
  int submap_scans = 40;  // consecutive scans per submap
  // Loop closure search: every this many scans, in the submaps one of whose scans lies
  // within the radius of the scan (at the online poses), that ended at least min_travel_m
  // of travel before it; the nearest closure_submaps of them.
  int closure_every_scans = 5;
  double closure_radius_m = 8.0;
  int closure_submaps = 3;
  double closure_min_travel_m = 8.0;
  double closure_window_m = 1.5;  // the search's half-widths round the online relative pose
  double closure_window_rad = 20.0 * M_PI / 180.0;
  double closure_min_score = 0.60;  // mean likelihood of the scan in the submap
  int closure_grids_cached = 24;    // submap likelihood fields kept at a time (built on demand)
  // Edge noise (1 sigma): consecutive scans (growing with the step), and closures.
  double odometry_sigma_m = 0.01;
  double odometry_sigma_per_m = 0.05;
  double odometry_sigma_rad = 0.05 * M_PI / 180.0;
  double odometry_sigma_rad_per_rad = 0.02;
  double closure_sigma_m = 0.05;
  double closure_sigma_rad = 1.0 * M_PI / 180.0;
  double closure_huber = 1.0;  // the robust loss on closures, in units of their sigma
  // After optimising, a closure whose squared whitened residual exceeds this (3 degrees of
  // freedom, 99.9%) is rejected, and the graph optimised again (up to 3 rounds).
  double closure_reject_chi2 = 16.27;
  int max_iterations = 100;
  double degenerate_ratio = 0.05;  // a closure whose refinement leaves a direction free is refused
  // Doubtful links (a robot spinning among people, a scan that matches its predecessor
  // poorly): a consecutive motion aligning below doubt_score (mean likelihood against the
  // previous scan) ends the submap and opens a doubt episode; the next
  // global_search_scans scans are searched for, every global_every_scans, at every heading
  // in the submaps finished before it (window growing with the travel since, up to
  // global_window_m). The episode is resolved when global_min_agreeing of those closures
  // imply the same correction of the chain after it (within global_agree_m at the scans and
  // global_agree_rad): they are kept, the others found for it rejected, the closure search
  // goes on at the corrected poses. A correction beyond that tolerance happened among the
  // episode's doubtful links: between the last of its scans located at its online pose and
  // the first located at its corrected one (egomotion::LocateTurn); the correction's turn is
  // spread evenly over the doubtful links between, each share as uncertain as itself, and
  // their steps keep their length, not their direction. An episode left unresolved changes
  // nothing.
  double doubt_score = 0.5;
  int global_search_scans = 30;
  int global_every_scans = 2;
  double global_window_m = 6.0;
  int global_min_agreeing = 3;
  double global_agree_m = 1.0;
  double global_agree_rad = 5.0 * M_PI / 180.0;
  // An episode still unresolved after its global_search_scans is searched for farther: every
  // global_far_every_scans scans, the scan in each submap finished before it, anywhere in
  // the submap (half-widths up to global_far_window_m), until resolved.
  int global_far_every_scans = 10;
  double global_far_window_m = 20.0;
};

// The scan-to-scan estimator (egomotion::EstimateMotion, egomotion/estimator.h) and its
// parts: configuration egomotion (method, odometry, ...) and its sections.
namespace egomotion {

struct PointFeatureOptions {
  double jump_m = 0.10;           // consecutive returns further apart than jump_m + jump_per_m * r
  double jump_per_m = 0.03;       // start a new segment
  double max_extent_m = 0.20;     // a distinctive point is a segment this small...
  double min_clearance_m = 0.15;  // ...standing this much nearer than both neighbouring segments
};

struct PointMatchOptions {
  double pair_tolerance_m = 0.1;   // step 1: the two pairs' inter-point distances agree
  double match_distance_m = 0.2;   // eq. (4): sqrt(t_dist), a correspondence after transform
  double max_translation_m = 2.0;  // motions beyond these are not considered
  double max_rotation_rad = 0.8;
  int min_inliers = 3;
};

struct LineOptions {
  int k = 3;                   // k-curvature: the points k before and k after
  double straight_deg = 15.0;  // candidate when the angle there is within this of 180
  double jump_m = 0.10;        // no range jump inside a run (as for point features)
  double jump_per_m = 0.03;
  int min_points = 8;
  double min_length_m = 0.4;
  double max_rms_m = 0.02;
};

struct CornerOptions {
  double min_angle_deg = 30.0;  // between the two lines' directions
  double max_gap_m = 0.30;      // between one line's last point and the next one's first
  double max_reach_m = 0.25;    // from the intersection to either end point
};

struct LineMatchOptions {
  double max_center_distance_m = 0.5;  // after applying the motion guess
  double max_direction_deg = 10.0;
};

struct IcpOptions {
  double max_correspondence_m = 0.5;
  int max_iterations = 50;
  double transformation_epsilon = 1e-8;
};

struct PointToLineOptions {
  double max_distance_m = 0.2;  // nearest previous point within this, else no correspondence
  int iterations = 15;
  double cauchy_m = 0.05;  // robust weight 1 / (1 + (r / c)^2): clutter and people count less
};

struct CorrelativeOptions {
  double resolution_m = 0.05;
  double sigma_m = 0.10;      // the likelihood of a point: exp(-d^2 / 2 sigma^2), d to the scan
  double max_range_m = 20.0;  // farther returns are too sparse to help
  double window_m = 1.6;      // half-widths of the search window round its centre
  double window_rad = 60.0 * M_PI / 180.0;
  double angular_step_rad = 1.0 * M_PI / 180.0;
  double search_spacing_m = 0.10;  // the search uses current points at least this far apart
};

// features: the paper's Sec. IV alone. icp: PCL ICP alone, from identity (or odometry).
// hybrid: the features, a correlative search that can overrule them, PCL ICP from the best,
// a point-to-line refinement, and the cross-check of features against the result.
enum class Method { kFeatures, kIcp, kHybrid };
// none: the paper's default, scans alone. fuse: odometry centres the search and is fused
// with the scan estimate by their covariances (a Kalman update); it also fills a direction
// the scans leave free. fill: the scans alone decide, but for the translation along a
// direction they leave free (a corridor's length), which odometry's step gives.
// auto (the configuration's default): fuse on the robot (navigate, the ROS node), fill for
// a log's map (build), none in `omninav egomotion` (the paper's scan-to-scan estimator
// evaluated); the estimator itself takes auto as none.
enum class OdometryUse { kNone, kFuse, kFill, kAuto };

struct OdometryNoise {
  double sigma_xy_min_m = 0.02;  // per step, and growing with the distance travelled
  double sigma_xy_per_m = 0.10;
  double sigma_theta_min_rad = 0.5 * M_PI / 180.0;
  double sigma_theta_per_rad = 0.10;
  double sigma_theta_per_m = 2.0 * M_PI / 180.0;
};

struct EstimatorOptions {
  Method method = Method::kHybrid;
  OdometryUse odometry = OdometryUse::kAuto;
  PointFeatureOptions points;
  PointMatchOptions point_match;
  LineOptions lines;
  CornerOptions corners;
  bool corner_points = true;  // corners join the legs as point features
  LineMatchOptions line_match;
  // The cross-check's ICP starts near the answer and is refined point-to-line after it.
  IcpOptions icp{0.3, 20, 1e-6};
  // Method icp: PCL ICP alone, the baseline (0.5 m correspondences from identity).
  IcpOptions icp_alone{0.5, 50, 1e-8};
  // Hybrid: a feature estimate aligning this well (mean likelihood) needs no search.
  double search_skip_score = 0.9;
  CorrelativeOptions correlative;
  PointToLineOptions point_to_line;
  bool correlative_search = true;  // hybrid: the search may overrule the features
  // With odometry the search window shrinks round it to these half-widths.
  double odometry_window_m = 0.5;
  double odometry_window_rad = 15.0 * M_PI / 180.0;
  // Fusion is refused when odometry and the scans disagree beyond this chi-square (3
  // degrees of freedom, 99.9%): a wheel that slips or sticks does not drag the estimate.
  double odometry_gate_chi2 = 16.27;
  OdometryNoise odometry_noise;
  double scan_sigma_m = 0.03;    // range noise behind the scan estimate's covariance
  double disagreement_m = 0.10;  // hybrid: features and the result disagree beyond these
  double disagreement_rad = 2.0 * M_PI / 180.0;
  bool line_pair_hypotheses = true;  // beyond the paper: motions from pairs of lines too
  double degenerate_ratio = 0.05;    // smaller / larger eigenvalue of eq. (11)'s normal matrix
  // Hybrid, scans alone: where the search's result leaves a direction free (degenerate_ratio),
  // the refinement starts from the features' estimate instead (a corridor).
  bool degenerate_search_from_features = true;
  // The tracker refines each scan-to-scan estimate against a local map of key scans.
  LocalMapOptions local_map;
};

}  // namespace egomotion

// Configuration egomotion: method, odometry and the estimator's sections; local_map is the
// estimator's (estimator.local_map), pose_graph the offline back end's.
struct EgomotionOptions {
  egomotion::EstimatorOptions estimator;
  PoseGraphOptions pose_graph;
};

// Planning and speed control (planning::PlanTwoArcs, SpeedCommand).
// The robot and its limits as planning and speed control need them.
struct RobotLimits {
  double radius_m = 0.30;
  double margin_m = 0.10;  // kept free beyond the radius
  double max_speed_mps = 0.6;
  double max_omega_radps = 1.0;
  double max_accel_mps2 = 0.5;
  double max_decel_mps2 = 0.5;       // the stopping law uses this
  double max_curvature_per_m = 2.0;  // 0.5 m turning radius
};

// When the planner's distance left is the route field's (planning::RouteField) rather than the
// straight one: never, always, or once the robot has made no progress for route_after_s.
enum class RouteUse { kOff, kAlways, kWhenStuck };

// Sec. V and its reference [12]: candidate paths of up to two circular arcs from the robot's
// pose, curvature and length of each sampled within the limits.
struct PlannerOptions {
  int curvature_samples = 13;  // per arc, symmetric, including straight
  std::vector<double> first_lengths{0.4, 0.8, 1.2, 1.8};
  std::vector<double> second_lengths{0.0, 0.6, 1.2, 1.8};
  double sample_step_m = 0.05;  // footprint checks along the path
  double min_length_m = 0.4;    // a shorter path is no plan
  // cost = w_goal * distance left to the goal + w_length * length
  //        - w_clearance * min(clearance beyond the footprint, clearance_cap_m)
  // The distance left is the route field's (planning::RouteField: the cheapest known way round
  // obstacles, never-observed cells at unknown_cost times their length, cells at the
  // footprint's edge at 1 + near_cost times, falling to 1 at clearance_cap_m beyond) when
  // `route` says so (see design.md), else the straight distance to the goal (or its direction
  // at the map's edge).
  RouteUse route = RouteUse::kWhenStuck;
  // kWhenStuck: no 0.1 m of progress (or no path) for this long - where, by default, the
  // straight distance would give up (NavigationOptions::look_around_timeout_s).
  double route_after_s = 30.0;
  double unknown_cost = 2.0;
  double undecided_cost = 4.0;  // observed cells neither free nor an obstacle (Space::kUndecided)
  double near_cost = 1.0;
  double w_goal = 1.0;
  double w_length = 0.1;
  double w_clearance = 0.5;
  double clearance_cap_m = 0.5;
};

// The speed law (planning::SpeedCommand; after the paper's reference [12], "adaptive robot
// speed control by considering map and localization uncertainty"): the largest speed at which
// the robot, reacting latency_s late and braking at max_decel_mps2, stops before the first
// point of its path where the footprint, grown by sigma_k times the pose's lateral standard
// deviation there, meets a cell that is not free; times unknown_factor within
// slow_near_unknown_m of never-observed cells (the map's uncertainty).
struct SpeedOptions {
  double latency_s = 0.1;  // from a scan to its command acting: one LRF period
  double sigma_k = 2.0;
  double slow_near_unknown_m = 0.6;
  double unknown_factor = 0.5;
};

// How the navigation loop gives up, and window mode (nav::NavigatorOptions).
struct NavigationOptions {
  double goal_tolerance_m = 0.3;
  // Without a path (turning on the spot to look around), or without getting 0.1 m nearer the
  // goal, for this long: unreachable.
  double look_around_timeout_s = 30.0;
  double look_around_rate_radps = 0.5;
  // ... unless the map is still opening the way: the free cells within map_progress_radius_m
  // of the goal grew by map_progress_m2 beyond their most so far in that time (views from
  // elsewhere clearing stereo-only evidence the robot cannot check from close by).
  double map_progress_radius_m = 1.0;
  double map_progress_m2 = 0.05;
  // Window mode, for long runs: the map beyond keep_cells x keep_cells round the robot is
  // freed whenever the robot has moved forget_every_m since the last time (memory stays flat).
  int keep_cells = 400;  // twice the planning window
  double forget_every_m = 2.0;
};

struct PlanningOptions {
  RobotLimits robot;
  PlannerOptions planner;
  SpeedOptions speed;
  NavigationOptions navigation;
};

struct Config {
  InputOptions input;
  StereoMatcherOptions matcher;
  RosOptions ros;
  EgomotionOptions egomotion;
  PlanningOptions planning;
  MappingOptions mapping;
  SimulatorOptions simulator;
};

}  // namespace omninav
