# omninav's defaults, spelled out. Every key is optional in a config file; an unknown key
# is an error. Section numbers refer to the paper (Miura et al.) that omninav implements.
input:
  clock:                      # time stamps of logs (docs/formats.md, Clocks); file order is the truth
    backwards_tolerance_s: 0.1  # a stamp this much earlier than the record before is kept in
                              # file order, held at that record's time; later than that it is unusable
    nominal_rate_hz: 5.0      # a log with no usable clock at all: LRF times rebuilt at this rate
ros:                          # ROS 1 bags and nodes (docs/formats.md, ROS bags): topics, tf frames
  scan_topic: "/scan"                   # sensor_msgs/LaserScan
  disparity_topic: "/stereo/disparity"  # stereo_msgs/DisparityImage or sensor_msgs/Image
  odom_topic: "/odom"                   # nav_msgs/Odometry
  tf_topic: "/tf"                       # tf2_msgs/TFMessage: the truth transform, when present
  tf_static_topic: "/tf_static"         # ... and the sensors' mounting, when present
  base_frame: "base_link"
  odom_frame: "odom"
  laser_frame: "laser"
  camera_frame: "stereo"                # the lower (reference) viewpoint
  truth_parent_frame: "world"           # truth: world -> base_link_truth on /tf
  truth_frame: "base_link_truth"
  map_frame: "map"                      # omninav_node: the maps' frame (map -> odom on /tf)
  goal_topic: "/move_base_simple/goal"  # geometry_msgs/PoseStamped (rviz's 2D Nav Goal)
  cmd_vel_topic: "/cmd_vel"             # geometry_msgs/Twist
  node:
    scan_timeout_s: 0.5       # no scan for this long: zero twist, status "sensors stale"
    stereo_max_age_s: 0.3     # a stereo frame older than the newest scan by more is dropped
    map_publish_rate_hz: 1.0  # the maps and the obstacle cloud
egomotion:                    # beyond the paper: poses a map can trust (docs/design.md, Ego-motion)
  method: hybrid              # features (Sec. IV alone), icp (PCL ICP alone) or hybrid
  odometry: auto              # none, fuse, fill (odometry only along a direction the scans leave free), or
                              # auto: fuse on the robot (navigate, the node), fill in build, none in `omninav egomotion`
  estimator:                  # scan to scan (egomotion::EstimateMotion)
    corner_points: true       # corners of fitted lines join the legs as point features
    search_skip_score: 0.9    # hybrid: a feature estimate aligning this well needs no search
    correlative_search: true  # hybrid: the correlative search may overrule the features
    odometry_window_m: 0.5    # with odometry the search window shrinks round it to these
    odometry_window_deg: 15
    odometry_gate_chi2: 16.27 # fusion refused beyond this disagreement (3 dof, 99.9%)
    scan_sigma_m: 0.03        # range noise behind the scan estimate's covariance
    disagreement_m: 0.1       # hybrid: features and the result disagree beyond these (counted)
    disagreement_deg: 2
    line_pair_hypotheses: true  # motions from pairs of lines too (beyond the paper)
    degenerate_ratio: 0.05    # eq. (11)'s normal matrix: smaller / larger eigenvalue below this
    degenerate_search_from_features: true  # scans alone: a search result that leaves a direction
                                           # free is refined from the features' estimate instead
    point_features:           # Sec. IV-A: small isolated segments (legs)
      jump_m: 0.1             # a range jump beyond jump_m + jump_per_m * r starts a segment
      jump_per_m: 0.03
      max_extent_m: 0.2       # a distinctive point's segment is at most this long
      min_clearance_m: 0.15   # ... standing this much nearer than both neighbours
    point_match:              # Sec. IV-A's pairs of pairs
      pair_tolerance_m: 0.1   # the two pairs' inter-point distances agree within this
      match_distance_m: 0.2   # eq. (4): a correspondence after the motion
      max_translation_m: 2    # motions beyond these are not considered
      max_rotation_deg: 45.83662361  # 0.8 rad
      min_inliers: 3
    lines:                    # Sec. IV-A: k-curvature runs fitted by total least squares
      k: 3
      straight_deg: 15        # a candidate where the angle is within this of 180
      jump_m: 0.1
      jump_per_m: 0.03
      min_points: 8
      min_length_m: 0.4
      max_rms_m: 0.02
    corners:                  # where two fitted lines meet
      min_angle_deg: 30
      max_gap_m: 0.3
      max_reach_m: 0.25
    line_match:               # Sec. IV-B
      max_center_distance_m: 0.5
      max_direction_deg: 10
    icp:                      # the cross-check's PCL ICP (from near the answer)
      max_correspondence_m: 0.3
      max_iterations: 20
      transformation_epsilon: 1e-06
    icp_alone:                # method icp: PCL ICP alone from identity (the baseline)
      max_correspondence_m: 0.5
      max_iterations: 50
      transformation_epsilon: 1e-08
    correlative:              # the branch-and-bound correlative search and its likelihood field
      resolution_m: 0.05
      sigma_m: 0.1            # a point's likelihood exp(-d^2 / 2 sigma^2)
      max_range_m: 20
      window_m: 1.6           # half-widths of the search window
      window_deg: 60
      angular_step_deg: 1
      search_spacing_m: 0.1   # the search's points at least this far apart
    point_to_line:            # the refinement (scan to scan and against the local map)
      max_distance_m: 0.2     # nearest target point within this, else no correspondence
      iterations: 15
      cauchy_m: 0.05          # robust weight 1 / (1 + (r / c)^2)
    odometry_noise:           # odometry fused: its sigma per step
      sigma_xy_min_m: 0.02
      sigma_xy_per_m: 0.1
      sigma_theta_min_deg: 0.5
      sigma_theta_per_rad: 0.1
      sigma_theta_deg_per_m: 2
  local_map:                  # the tracker matches each scan against key scans of the area
    enabled: true             # false: scan to scan alone, as the paper
    max_scans: 30             # key scans kept; beyond, the one farthest from the robot goes
    key_range_m: 20           # a key keeps its returns within this of its LRF
    key_distance_m: 0.3       # a scan becomes a key when no key is within both of these
    key_angle_deg: 10
    max_correction_m: 0.3     # a refinement moving the prediction farther is refused
    max_correction_deg: 5
    search_below_score: 0.5   # a prediction aligning worse (mean likelihood) is searched for
    search_window_m: 0.5      # ... within this window
    search_window_deg: 15
    max_score_drop: 0.02      # the refinement may align at most this much worse than the prediction
    match_first_score: 0.75   # matched first from the predicted motion; this good a match is the
                              # estimate, else the scan-to-scan estimator runs (> 1: always)
    match_first_min_conditioning: 0.15 # ... and only where the map fixes its weakest direction this
                              # well (smaller / larger eigenvalue): in a corridor the match slides
    match_first_from_features: true # no odometry: a match the map refuses from the last motion (a
                              # turn it did not predict) is tried again from the features' estimate
    target_cell_m: 0.03       # the keys' points on lines averaged per cell this size and normal
                              # direction: one wall seen by many keys is one line, not a band
                              # (0: as they are)
  pose_graph:                 # build --pose slam (the default): loop closures, optimised by Ceres
    submap_scans: 40          # consecutive scans per submap
    closure_every_scans: 5    # a scan is searched for in older submaps every this many scans
    closure_radius_m: 8       # ... in those with a scan this near (online poses)
    closure_submaps: 3        # ... the nearest this many
    closure_min_travel_m: 8   # ... that ended at least this much travel before
    closure_window_m: 1.5     # the search's half-widths round the online relative pose
    closure_window_deg: 20
    closure_min_score: 0.6    # mean likelihood a closure needs
    closure_grids_cached: 24  # submap likelihood fields kept at a time
    odometry_sigma_m: 0.01    # consecutive scans' edge: sigma, growing with the step
    odometry_sigma_per_m: 0.05
    odometry_sigma_deg: 0.05
    odometry_sigma_per_rad: 0.02
    closure_sigma_m: 0.05     # a closure's sigma
    closure_sigma_deg: 1
    closure_huber: 1          # robust loss on closures, in sigmas
    closure_reject_chi2: 16.27  # a closure the optimised graph contradicts beyond this is rejected
    max_iterations: 100
    degenerate_ratio: 0.05    # a closure that leaves a direction free (a corridor) is refused
    doubt_score: 0.5          # a scan matching its predecessor and the local map below this: a doubtful link
    global_search_scans: 30   # ... ends the submap; the next this many scans are searched for
    global_every_scans: 2     # ... every this many, at every heading, in the submaps before it
    global_window_m: 6        # ... within this half-width at most (growing with the travel since)
    global_min_agreeing: 3    # ... until this many closures imply the same correction of the chain
    global_agree_m: 1         # ... within this at the scans
    global_agree_deg: 5
    global_far_every_scans: 10  # unresolved then: every this many scans, anywhere in those submaps
    global_far_window_m: 20   # ... within this half-width at most
planning:                     # Sec. V: the two-arc planner and adaptive speed
  robot:
    radius_m: 0.3             # the footprint
    margin_m: 0.1             # kept free beyond it
    max_speed_mps: 0.6
    max_omega_deg_s: 57.29577951  # 1 rad/s
    max_accel_mps2: 0.5
    max_decel_mps2: 0.5       # the stopping law's braking
    max_curvature_per_m: 2    # 0.5 m turning radius
  planner:
    curvature_samples: 13     # per arc, symmetric, straight included
    sample_step_m: 0.05       # footprint checks along a path
    min_length_m: 0.4         # a shorter path is no plan
    route: when_stuck         # the distance left: the cheapest known way to the goal (RouteField):
                              # off, always, or when_stuck (once no progress for route_after_s)
    route_after_s: 30         # ... no 0.1 m nearer the goal (or no path) for this long
    unknown_cost: 2           # ... never-observed cells cost this many times their length
    undecided_cost: 4         # ... observed cells neither free nor an obstacle: this many times
    near_cost: 1              # ... cells at the footprint's edge 1 + this times (1 at clearance_cap_m beyond)
    w_goal: 1                 # cost = w_goal * distance left + w_length * length
    w_length: 0.1             #        - w_clearance * min(clearance, clearance_cap_m)
    w_clearance: 0.5
    clearance_cap_m: 0.5
  speed:                      # the speed law (design.md): stop before the first cell not free
    latency_s: 0.1            # ... reacting this late (one LRF period)
    sigma_k: 2                # ... the footprint grown by this many lateral pose sigmas
    slow_near_unknown_m: 0.6  # within this of never-observed cells:
    unknown_factor: 0.5       # ... this times the speed (the map's uncertainty)
  navigation:
    goal_tolerance_m: 0.3
    look_around_timeout_s: 30 # no path or no 0.1 m of progress for this long: unreachable
    look_around_rate_deg_s: 28.64788976  # 0.5 rad/s: turning on the spot without a path
    map_progress_radius_m: 1  # ... but the free cells within this of the goal growing
    map_progress_m2: 0.05     #     by this beyond their most so far is progress too
    keep_cells: 400           # window mode (--window): the map kept round the robot
    forget_every_m: 2         # ... trimmed after this much travel
mapping:
  grid:
    resolution_m: 0.05        # Sec. V: 5 cm cells
    window_cells: 200         # Sec. V: 200 x 200 cells centred on the robot
  prior: 0.5                  # P(E) before any observation
  obstacle_threshold: 0.7     # Sec. II-B.2: obstacle if P > 0.7
  free_threshold: 0.2         # Sec. II-B.2: free space if P < 0.2
  clamp_min: 0.02             # probabilities stay within [clamp_min, clamp_max]
  clamp_max: 0.98
  stereo:                     # observation model for eqs. (1), (2)
    p_detect_given_occupied: 0.7    # P(O|E)
    p_detect_given_free: 0.3        # P(O|not E)
    observation_threshold: 5        # Sec. II-B.2: stereo threshold
  lrf:
    p_detect_given_occupied: 0.9
    p_detect_given_free: 0.1
    observation_threshold: 1        # Sec. II-B.2: LRF threshold
  stereo_range_k: 2.0         # occupied interval from d -/+ k * disparity_sigma
  lrf_range_halfwidth_m: 0.05 # occupied interval R -/+ this (constant, footnote 1)
  floor_margin_m: 0.05        # stereo points below this height are floor
  stereo_max_range_m: 4.5     # stereo clears free space out to this range (inside the 10 m window)
  stereo_obstacle_range_m: 4.5  # and marks obstacles out to this one (costmap_2d's obstacle_range)
  floor_sigma_k: 3.0          # a pixel is floor when its disparity is within k sigma of the floor's
  stereo_min_support: 2       # obstacle points needed in a column's interval to accept R
  stereo_interval_pixels: 16  # beyond the paper: R's interval shrinks as 1/sqrt(min(pixels, this))
  stereo_interval_ref_m: 0.0  # beyond the paper: O over a wider interval is weaker (0 = off)
  lrf_resolves_stereo_range: true  # beyond the paper: a stereo obstacle seen down to the LRF plane
                              # goes where the LRF layer has an obstacle inside its interval
  stereo_snap_to_range: true  # beyond the paper: a column's surface pixels go into OctoMap at its R
  stereo_free_sight_height_m: 0.15  # beyond the paper: a column shows a cell free only where its lines
                              # of sight pass every height there from this one up to the robot's
  stereo_free_sight_gap_rows: 8  # ... neighbouring lines no more rows apart (a line clears only the
                              # heights it passes; 0 m = off, the paper's free space up to R). Image-pair
                              # logs take stereo_matcher.free_sight_gap_rows instead
  stereo_thin_obstacle_m: 0.0  # beyond the paper: where the lines of sight pass a cell farther apart than
                              # this, a free event counts only this share of the gap (a seat between two
                              # lines is unseen); 0 = off
  stereo_count_uncovered: true  # a cell the columns leave uncovered, or one in a direction without a
                              # measurement, counts as observed (the fusion then takes the LRF's
                              # word); image-pair logs: stereo_matcher.count_uncovered
  fusion_height_check: false  # beyond the paper (off): LRF free beats a stereo obstacle whose heights span its plane
  fusion_min_views: 3         # ... in at least this many of the stereo's views of the cell
  fusion_surface_radius_m: 0.3  # ... and within this of an LRF obstacle: the blur of a surface the LRF
                              # sees; stereo evidence far from any (a glass panel the LRF looks through)
                              # stays (0 = anywhere)
  octree_prob_hit: 0.7        # the OctoMap tree's sensor model (octomap_server's hit, miss,
  octree_prob_miss: 0.4       # min, max): an obstacle point's voxel is a hit, a voxel a
  octree_clamp_min: 0.1192    # line of sight passes through a miss
  octree_clamp_max: 0.971
  octree_free_below: 0.25     # a column's heights hold while a voxel of it is at or above this
  octree_max_halfwidth_m: 0.15  # a surface goes into the tree only where its range interval is this tight
  octree_lrf_hits: true       # the LRF's returns are hits at the scan plane's voxel (misses: the stereo's)
  lrf_max_range_m: 15.0       # LRF returns farther than this only clear space up to it
  floor_free_evidence: true   # beyond the paper: free floor seen beyond obstacles
  no_return_range_m: 5.0      # directions without a measurement count up to this range
  stereo_blank_share: 0.01    # beyond the paper: a frame matching fewer pixels than this share is
                              # a camera/matcher failure (blackout) and is left out, not "no measurement"
  visibility: cell            # Sec. III: off (previous method), ray (eq. 3), cell (per cell)
  visibility_sigma_factor: 2.0  # the 2.0 of eq. (3)
  visibility_min_heights: 3   # height observations an old obstacle needs to take part in eq. (3)
  visibility_conflict_heights: 7  # ... and to make `ray` clear the whole ray when it fails it
  movers:                     # moving obstacles seen by the LRF (issue 17, mapping::MoverTracker)
    enabled: true
    cluster_gap_m: 0.2        # consecutive returns nearer than this: one cluster
    max_extent_m: 0.9         # ... no wider than this (a person, not a wall)
    min_points: 3             # ... of at least this many returns
    dynamic_share: 0.5        # a new track: this share of its returns in cells the LRF layer holds free
    person_radius_m: 0.25     # a mover's footprint (its centre: its returns' centroid, 2/pi of this farther on)
    gate_m: 0.6               # a cluster continues the track predicted this near
    accel_sigma_mps2: 2.0     # the constant-velocity filter's process noise
    position_sigma_m: 0.05    # ... and its measurement noise
    confirm_hits: 3           # a track is a mover after this many detections
    confirm_move_m: 0.3       # ... and once it has moved this far
    tentative_s: 2.0          # a track not a mover by then is static: dropped
    lost_s: 1.0               # a track unseen this long is dropped
    stationary_mps: 0.1       # a mover slower than this ...
    stationary_s: 5.0         # ... for this long is static again: dropped
    mask_margin_m: 0.1        # its returns and stereo points within this of its footprint stay out of the static layers
    predict_s: 1.5            # the planner keeps clear of where it will be over this long
simulator:
  noise: true
  stereo: disparity           # stereo records: disparity (the noise model) or images (rendered pairs, matched by build)
  seed: 1
  speed_mps: 0.4              # cruise speed while recording a log
  max_turn_rate_rps: 0.8
  lookahead_m: 0.6            # pure-pursuit lookahead
  goal_tolerance_m: 0.1
  step_s: 0.01                # integration step of the motion
  max_duration_s: 900.0
  lrf_rate_hz: 10.0
  lrf_time_offset_s: 0.0
  lrf_dropout: 0.002          # share of beams without a return
  stereo_rate_hz: 10.0        # Sec. II-A: a disparity image about every 0.1 s
  stereo_time_offset_s: 0.05  # stereo is not synchronous with the LRF
  stereo_dropout: 0.10        # share of textured pixels the matcher misses
  stereo_outlier: 0.003       # share of pixels with a random disparity
  odom_rate_hz: 50.0
  odom_scale_error: 0.01              # systematic: wheels 1% too large
  odom_heading_drift_rad_per_m: 0.004 # systematic heading drift
  odom_trans_sigma_per_sqrt_m: 0.01
  odom_rot_sigma_per_sqrt_rad: 0.02
  odom_rot_sigma_per_sqrt_m: 0.005
  faults:                     # sensor faults, all off (`omninav simulate --fault NAME` presets)
    lrf_outage_rate: 0.0      # per scan: chance that an LRF outage (whole scans missing) starts
    lrf_outage_scans: 5       # scans missing per outage
    stereo_blackout_rate: 0.0 # per frame: chance that a stereo blackout starts
    stereo_blackout_frames: 10  # frames without a single match per blackout
    stuck_wheel_start_s: 0.0  # the left wheel's encoder stops counting here ...
    stuck_wheel_duration_s: 0.0 # ... for this long (0: never)
    wheel_track_m: 0.5        # distance between the wheels
    timestamp_jitter_s: 0.0   # 1-sigma error of LASER and STEREO time stamps
  images:                     # the panoramic image pair (sim::PanoramaRenderer; stereo_eval)
    scale: 2                  # rendered at 2x the panorama: 720 x 100 for 360 x 50
    texture_cell_m: 0.04      # finest texture detail on the surfaces (fixed in the world)
    texture_contrast: 0.35    # texture amplitude, share of the mean intensity
    noise_sigma: 2            # image noise, grey levels
    upper_gain: 1.06          # the upper camera's gain against the lower one's
    vignetting: 0.15          # intensity lost at the top and bottom rows
    samples: 2                # rays per pixel side, averaged: a pixel integrates over its footprint
stereo_matcher:               # image pair -> disparities (stereo::MatchPanoramas), image pixels
  kind: sgbm                  # OpenCV StereoSGBM (or bm: StereoBM), along the vertical epipolar lines
  block_size: 5               # odd
  uniqueness_ratio: 10        # per cent
  speckle_window: 100         # speckle filter: regions of fewer pixels removed ...
  speckle_range: 2            # ... neighbours within this disparity form a region
  disp12_max_diff: 1          # left-right check
  min_valid_share: 0.5        # of a panorama pixel's block, for it to get a disparity
  min_texture: 5              # grey levels of standard deviation over the block a match needs (above the noise)
  disparity_sigma_px: 0.25    # stated 1-sigma error (panorama px) the mapper takes for image-pair logs
  plane_sweep: true           # beyond SGBM: horizontal planes swept for tops seen from above (table tops,
                              # seats), taken where unambiguous and nearer than SGBM's match
  sweep_min_height_m: 0.2     # the planes' heights, from ...
  sweep_max_height_m: 0.9     # ... to (and below the lower camera)
  sweep_step_m: 0.04          # ... in steps of
  sweep_separation_m: 0.08    # the best plane must beat every plane this far from it, and the floor,
  sweep_margin: 0.15          # ... by this much NCC
  sweep_min_ncc: 0.7          # and reach this NCC
  sweep_window_rows: 3        # the NCC window (rows x columns of the images)
  sweep_window_cols: 5
  sweep_min_match_ncc: 0.5    # the sweep checks SGBM's answers: dropped where their own window's NCC is
                              # below this (SGBM's smoothness filling a patch it cannot match; -1 = off)
  sweep_veto_margin: 0.0      # ... or where a plane a pixel or more nearer explains the pixel within this
  sweep_veto_min_ncc: 0.5     # ... NCC of the answer's and reaches this NCC (-1 margin = off)
  free_sight_gap_rows: 1.5    # mapping.stereo_free_sight_gap_rows for image-pair logs: SGBM fills what it
                              # cannot match, so its missing rows may be a thin top seen edge-on; 1.5
                              # bridges no missing row
  count_uncovered: false      # mapping.stereo_count_uncovered for image-pair logs: what the matcher lost
                              # (uncovered cells, directions without a measurement) is not left to the
                              # LRF's word (a table top: the LRF sees its legs)
  thin_obstacle_m: 0.01       # mapping.stereo_thin_obstacle_m for image-pair logs: with no row bridged the
                              # lines are a row apart, and a 4 cm seat seen from afar lies between two of
                              # them in view after view from the same place (not independent views:
                              # well under the seat's thickness)
