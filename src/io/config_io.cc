#include "omninav/io/config_io.h"

#include <cmath>
#include <functional>
#include <sstream>
#include <vector>

#include "yaml_reader.h"

namespace omninav::io {
namespace {

void ReadMovers(YamlMap map, MoverOptions* o);

void ReadModel(YamlMap map, SensorModelOptions* m) {
  map.Get("p_detect_given_occupied", &m->p_detect_given_occupied);
  map.Get("p_detect_given_free", &m->p_detect_given_free);
  map.Get("observation_threshold", &m->observation_threshold);
  map.CheckRange("p_detect_given_occupied", m->p_detect_given_occupied, 0.5, 1.0);
  map.CheckRange("p_detect_given_free", m->p_detect_given_free, 0.0, 0.5);
  map.CheckRange("observation_threshold", m->observation_threshold, 0, 1e6);
  map.Finish();
}

void ReadMapping(YamlMap map, MappingOptions* m) {
  {
    YamlMap grid = map.Child("grid");
    grid.Get("resolution_m", &m->grid.resolution_m);
    grid.Get("window_cells", &m->grid.window_cells);
    grid.CheckRange("resolution_m", m->grid.resolution_m, 0.005, 1.0);
    grid.CheckRange("window_cells", m->grid.window_cells, 10, 10000);
    grid.Finish();
  }
  map.Get("prior", &m->prior);
  map.Get("obstacle_threshold", &m->obstacle_threshold);
  map.Get("free_threshold", &m->free_threshold);
  map.Get("clamp_min", &m->clamp_min);
  map.Get("clamp_max", &m->clamp_max);
  ReadModel(map.Child("stereo"), &m->stereo);
  ReadModel(map.Child("lrf"), &m->lrf);
  map.Get("stereo_range_k", &m->stereo_range_k);
  map.Get("lrf_range_halfwidth_m", &m->lrf_range_halfwidth_m);
  map.Get("floor_margin_m", &m->floor_margin_m);
  map.Get("stereo_max_range_m", &m->stereo_max_range_m);
  map.Get("stereo_obstacle_range_m", &m->stereo_obstacle_range_m);
  map.Get("floor_sigma_k", &m->floor_sigma_k);
  map.Get("stereo_min_support", &m->stereo_min_support);
  map.Get("stereo_interval_pixels", &m->stereo_interval_pixels);
  map.Get("stereo_interval_ref_m", &m->stereo_interval_ref_m);
  map.Get("stereo_snap_to_range", &m->stereo_snap_to_range);
  map.Get("lrf_resolves_stereo_range", &m->lrf_resolves_stereo_range);
  map.Get("fusion_height_check", &m->fusion_height_check);
  map.Get("stereo_free_sight_height_m", &m->stereo_free_sight_height_m);
  map.Get("stereo_free_sight_gap_rows", &m->stereo_free_sight_gap_rows);
  map.Get("stereo_thin_obstacle_m", &m->stereo_thin_obstacle_m);
  map.Get("stereo_count_uncovered", &m->stereo_count_uncovered);
  map.Get("fusion_min_views", &m->fusion_min_views);
  map.Get("fusion_surface_radius_m", &m->fusion_surface_radius_m);
  map.Get("octree_prob_hit", &m->octree_prob_hit);
  map.Get("octree_prob_miss", &m->octree_prob_miss);
  map.Get("octree_clamp_min", &m->octree_clamp_min);
  map.Get("octree_clamp_max", &m->octree_clamp_max);
  map.Get("octree_free_below", &m->octree_free_below);
  map.Get("octree_max_halfwidth_m", &m->octree_max_halfwidth_m);
  map.Get("octree_lrf_hits", &m->octree_lrf_hits);
  map.Get("lrf_max_range_m", &m->lrf_max_range_m);
  map.Get("floor_free_evidence", &m->floor_free_evidence);
  map.Get("no_return_range_m", &m->no_return_range_m);
  map.Get("stereo_blank_share", &m->stereo_blank_share);
  map.GetEnum("visibility", &m->visibility);
  map.Get("visibility_sigma_factor", &m->visibility_sigma_factor);
  map.Get("visibility_min_heights", &m->visibility_min_heights);
  map.Get("visibility_conflict_heights", &m->visibility_conflict_heights);
  ReadMovers(map.Child("movers"), &m->movers);

  map.CheckRange("prior", m->prior, 0.01, 0.99);
  map.CheckRange("free_threshold", m->free_threshold, 0.0, m->prior);
  map.CheckRange("obstacle_threshold", m->obstacle_threshold, m->prior, 1.0);
  map.CheckRange("clamp_min", m->clamp_min, 1e-6, m->free_threshold);
  map.CheckRange("clamp_max", m->clamp_max, m->obstacle_threshold, 1.0 - 1e-6);
  map.CheckRange("stereo_range_k", m->stereo_range_k, 0.0, 10.0);
  map.CheckRange("lrf_range_halfwidth_m", m->lrf_range_halfwidth_m, 0.0, 1.0);
  map.CheckRange("floor_margin_m", m->floor_margin_m, 0.0, 0.5);
  map.CheckRange("stereo_max_range_m", m->stereo_max_range_m, 0.5, 100.0);
  map.CheckRange("stereo_obstacle_range_m", m->stereo_obstacle_range_m, 0.1, m->stereo_max_range_m);
  map.CheckRange("floor_sigma_k", m->floor_sigma_k, 0.0, 20.0);
  map.CheckRange("stereo_min_support", m->stereo_min_support, 1, 1000);
  map.CheckRange("stereo_interval_pixels", m->stereo_interval_pixels, 1, 1000);
  map.CheckRange("stereo_interval_ref_m", m->stereo_interval_ref_m, 0.0, 100.0);
  map.CheckRange("octree_max_halfwidth_m", m->octree_max_halfwidth_m, 0.0, 100.0);
  map.CheckRange("octree_prob_hit", m->octree_prob_hit, 0.5, 0.999);
  map.CheckRange("octree_prob_miss", m->octree_prob_miss, 0.001, 0.5);
  map.CheckRange("octree_clamp_min", m->octree_clamp_min, 0.001, 0.5);
  map.CheckRange("octree_clamp_max", m->octree_clamp_max, 0.5, 0.999);
  map.CheckRange("octree_free_below", m->octree_free_below, m->octree_clamp_min, 0.5);
  map.CheckRange("lrf_max_range_m", m->lrf_max_range_m, 0.5, 200.0);
  map.CheckRange("no_return_range_m", m->no_return_range_m, 0.0, 100.0);
  map.CheckRange("stereo_blank_share", m->stereo_blank_share, 0.0, 1.0);
  map.CheckRange("visibility_sigma_factor", m->visibility_sigma_factor, 0.0, 10.0);
  map.CheckRange("visibility_min_heights", m->visibility_min_heights, 1, 65535);
  map.CheckRange("fusion_min_views", m->fusion_min_views, 1, 65535);
  map.CheckRange("fusion_surface_radius_m", m->fusion_surface_radius_m, 0.0, 5.0);
  map.CheckRange("stereo_free_sight_height_m", m->stereo_free_sight_height_m, 0.0, 10.0);
  map.CheckRange("stereo_free_sight_gap_rows", m->stereo_free_sight_gap_rows, 0.5, 1000.0);
  map.CheckRange("stereo_thin_obstacle_m", m->stereo_thin_obstacle_m, 0.0, 10.0);
  map.CheckRange("visibility_conflict_heights", m->visibility_conflict_heights,
                 m->visibility_min_heights, 65535);
  map.Finish();
}

// The keys of a section read from a table (angles as degrees in YAML, radians in code), so
// that reading, range checks and writing the effective configuration share one list.
struct Key {
  const char* name;
  double* real = nullptr;
  int* integer = nullptr;
  bool* flag = nullptr;
  double lo = 0.0, hi = 0.0;
  bool degrees = false;  // name ends in _deg; the field is in radians
};

Key Real(const char* name, double* v, double lo, double hi) {
  return {name, v, nullptr, nullptr, lo, hi};
}
Key Degrees(const char* name, double* v, double lo, double hi) {
  return {name, v, nullptr, nullptr, lo, hi, true};
}
Key Integer(const char* name, int* v, int lo, int hi) {
  return {name, nullptr, v, nullptr, double(lo), double(hi)};
}
Key Flag(const char* name, bool* v) { return {name, nullptr, nullptr, v}; }

std::vector<Key> LocalMapKeys(LocalMapOptions* o) {
  return {Flag("enabled", &o->enabled),
          Integer("max_scans", &o->max_scans, 1, 10000),
          Real("key_range_m", &o->key_range_m, 0.5, 1000.0),
          Real("key_distance_m", &o->key_distance_m, 0.0, 100.0),
          Degrees("key_angle_deg", &o->key_angle_rad, 0.0, 180.0),
          Real("max_correction_m", &o->max_correction_m, 0.0, 10.0),
          Degrees("max_correction_deg", &o->max_correction_rad, 0.0, 180.0),
          Real("search_below_score", &o->search_below_score, 0.0, 1.0),
          Real("search_window_m", &o->search_window_m, 0.0, 10.0),
          Degrees("search_window_deg", &o->search_window_rad, 0.0, 180.0),
          Real("max_score_drop", &o->max_score_drop, 0.0, 1.0),
          Real("match_first_score", &o->match_first_score, 0.0, 2.0),
          Real("match_first_min_conditioning", &o->match_first_min_conditioning, 0.0, 1.0),
          Flag("match_first_from_features", &o->match_first_from_features),
          Real("target_cell_m", &o->target_cell_m, 0.0, 1.0)};
}

std::vector<Key> PoseGraphKeys(PoseGraphOptions* o) {
  return {Integer("submap_scans", &o->submap_scans, 2, 100000),
          Integer("closure_every_scans", &o->closure_every_scans, 1, 100000),
          Real("closure_radius_m", &o->closure_radius_m, 0.0, 1000.0),
          Integer("closure_submaps", &o->closure_submaps, 0, 10000),
          Real("closure_min_travel_m", &o->closure_min_travel_m, 0.0, 1e6),
          Real("closure_window_m", &o->closure_window_m, 0.05, 50.0),
          Degrees("closure_window_deg", &o->closure_window_rad, 0.0, 180.0),
          Real("closure_min_score", &o->closure_min_score, 0.0, 1.0),
          Integer("closure_grids_cached", &o->closure_grids_cached, 1, 100000),
          Real("odometry_sigma_m", &o->odometry_sigma_m, 1e-6, 10.0),
          Real("odometry_sigma_per_m", &o->odometry_sigma_per_m, 0.0, 10.0),
          Degrees("odometry_sigma_deg", &o->odometry_sigma_rad, 1e-6, 90.0),
          Real("odometry_sigma_per_rad", &o->odometry_sigma_rad_per_rad, 0.0, 10.0),
          Real("closure_sigma_m", &o->closure_sigma_m, 1e-6, 10.0),
          Degrees("closure_sigma_deg", &o->closure_sigma_rad, 1e-6, 90.0),
          Real("closure_huber", &o->closure_huber, 1e-3, 1e3),
          Real("closure_reject_chi2", &o->closure_reject_chi2, 0.0, 1e9),
          Integer("max_iterations", &o->max_iterations, 1, 100000),
          Real("degenerate_ratio", &o->degenerate_ratio, 0.0, 1.0),
          Real("doubt_score", &o->doubt_score, 0.0, 1.0),
          Integer("global_search_scans", &o->global_search_scans, 0, 100000),
          Integer("global_every_scans", &o->global_every_scans, 1, 100000),
          Real("global_window_m", &o->global_window_m, 0.05, 100.0),
          Integer("global_min_agreeing", &o->global_min_agreeing, 1, 100000),
          Real("global_agree_m", &o->global_agree_m, 0.0, 100.0),
          Degrees("global_agree_deg", &o->global_agree_rad, 0.0, 180.0),
          Integer("global_far_every_scans", &o->global_far_every_scans, 1, 100000),
          Real("global_far_window_m", &o->global_far_window_m, 0.05, 500.0)};
}

std::vector<Key> ImageKeys(ImageOptions* o) {
  return {Integer("scale", &o->scale, 1, 8),
          Real("texture_cell_m", &o->texture_cell_m, 0.001, 10.0),
          Real("texture_contrast", &o->texture_contrast, 0.0, 1.0),
          Real("noise_sigma", &o->noise_sigma, 0.0, 100.0),
          Real("upper_gain", &o->upper_gain, 0.1, 10.0),
          Real("vignetting", &o->vignetting, 0.0, 1.0),
          Integer("samples", &o->samples, 1, 8)};
}

std::vector<Key> MatcherKeys(StereoMatcherOptions* o) {
  return {Integer("block_size", &o->block_size, 1, 51),
          Integer("uniqueness_ratio", &o->uniqueness_ratio, 0, 100),
          Integer("speckle_window", &o->speckle_window, 0, 100000),
          Integer("speckle_range", &o->speckle_range, 0, 1000),
          Integer("disp12_max_diff", &o->disp12_max_diff, -1, 1000),
          Real("min_valid_share", &o->min_valid_share, 0.0, 1.0),
          Real("min_texture", &o->min_texture, 0.0, 255.0),
          Real("disparity_sigma_px", &o->disparity_sigma_px, 0.0, 100.0),
          Flag("plane_sweep", &o->plane_sweep),
          Real("sweep_min_height_m", &o->sweep_min_height_m, 0.0, 10.0),
          Real("sweep_max_height_m", &o->sweep_max_height_m, 0.0, 10.0),
          Real("sweep_step_m", &o->sweep_step_m, 0.001, 1.0),
          Real("sweep_separation_m", &o->sweep_separation_m, 0.001, 10.0),
          Integer("sweep_window_rows", &o->sweep_window_rows, 1, 31),
          Integer("sweep_window_cols", &o->sweep_window_cols, 1, 31),
          Real("sweep_min_ncc", &o->sweep_min_ncc, -1.0, 1.0),
          Real("sweep_margin", &o->sweep_margin, 0.0, 2.0),
          Real("sweep_min_match_ncc", &o->sweep_min_match_ncc, -1.0, 1.0),
          Real("sweep_veto_margin", &o->sweep_veto_margin, -1.0, 2.0),
          Real("sweep_veto_min_ncc", &o->sweep_veto_min_ncc, -1.0, 1.0),
          Real("free_sight_gap_rows", &o->free_sight_gap_rows, 0.5, 1000.0),
          Flag("count_uncovered", &o->count_uncovered),
          Real("thin_obstacle_m", &o->thin_obstacle_m, 0.0, 10.0)};
}

std::vector<Key> MoverKeys(MoverOptions* o) {
  return {Flag("enabled", &o->enabled),
          Real("cluster_gap_m", &o->cluster_gap_m, 0.01, 5.0),
          Real("max_extent_m", &o->max_extent_m, 0.05, 10.0),
          Integer("min_points", &o->min_points, 1, 1000),
          Real("dynamic_share", &o->dynamic_share, 0.0, 1.0),
          Real("person_radius_m", &o->person_radius_m, 0.01, 5.0),
          Real("gate_m", &o->gate_m, 0.01, 10.0),
          Real("accel_sigma_mps2", &o->accel_sigma_mps2, 0.01, 100.0),
          Real("position_sigma_m", &o->position_sigma_m, 0.001, 5.0),
          Integer("confirm_hits", &o->confirm_hits, 1, 1000),
          Real("confirm_move_m", &o->confirm_move_m, 0.0, 100.0),
          Real("tentative_s", &o->tentative_s, 0.01, 1e4),
          Real("lost_s", &o->lost_s, 0.01, 1e4),
          Real("stationary_mps", &o->stationary_mps, 0.0, 10.0),
          Real("stationary_s", &o->stationary_s, 0.01, 1e6),
          Real("mask_margin_m", &o->mask_margin_m, 0.0, 5.0),
          Real("predict_s", &o->predict_s, 0.0, 30.0)};
}

std::vector<Key> RobotKeys(RobotLimits* o) {
  return {Real("radius_m", &o->radius_m, 0.01, 10.0),
          Real("margin_m", &o->margin_m, 0.0, 10.0),
          Real("max_speed_mps", &o->max_speed_mps, 0.01, 20.0),
          Degrees("max_omega_deg_s", &o->max_omega_radps, 0.1, 3600.0),
          Real("max_accel_mps2", &o->max_accel_mps2, 0.01, 100.0),
          Real("max_decel_mps2", &o->max_decel_mps2, 0.01, 100.0),
          Real("max_curvature_per_m", &o->max_curvature_per_m, 0.01, 100.0)};
}

std::vector<Key> PlannerKeys(PlannerOptions* o) {
  return {Integer("curvature_samples", &o->curvature_samples, 1, 1001),
          Real("sample_step_m", &o->sample_step_m, 0.005, 1.0),
          Real("min_length_m", &o->min_length_m, 0.0, 100.0),
          Real("route_after_s", &o->route_after_s, 0.0, 1e6),
          Real("unknown_cost", &o->unknown_cost, 1.0, 1e3),
          Real("undecided_cost", &o->undecided_cost, 1.0, 1e3),
          Real("near_cost", &o->near_cost, 0.0, 1e3),
          Real("w_goal", &o->w_goal, 0.0, 1e6),
          Real("w_length", &o->w_length, 0.0, 1e6),
          Real("w_clearance", &o->w_clearance, 0.0, 1e6),
          Real("clearance_cap_m", &o->clearance_cap_m, 0.0, 100.0)};
}

std::vector<Key> SpeedKeys(SpeedOptions* o) {
  return {Real("latency_s", &o->latency_s, 0.0, 10.0), Real("sigma_k", &o->sigma_k, 0.0, 10.0),
          Real("slow_near_unknown_m", &o->slow_near_unknown_m, 0.0, 100.0),
          Real("unknown_factor", &o->unknown_factor, 0.0, 1.0)};
}

std::vector<Key> NavigationKeys(NavigationOptions* o) {
  return {Real("goal_tolerance_m", &o->goal_tolerance_m, 0.01, 100.0),
          Real("look_around_timeout_s", &o->look_around_timeout_s, 0.1, 1e6),
          Degrees("look_around_rate_deg_s", &o->look_around_rate_radps, 0.1, 3600.0),
          Real("map_progress_radius_m", &o->map_progress_radius_m, 0.05, 100.0),
          Real("map_progress_m2", &o->map_progress_m2, 1e-3, 1e6),
          Integer("keep_cells", &o->keep_cells, 10, 100000),
          Real("forget_every_m", &o->forget_every_m, 0.01, 1e6)};
}

// `also` reads the section's other keys (an enum) before the unknown ones are refused.
void ReadKeys(YamlMap map, const std::vector<Key>& keys,
              const std::function<void(YamlMap*)>& also = nullptr) {
  constexpr double kDeg = M_PI / 180.0;
  if (also) also(&map);
  for (const Key& k : keys) {
    if (k.flag) {
      map.Get(k.name, k.flag);
    } else if (k.integer) {
      map.Get(k.name, k.integer);
      map.CheckRange(k.name, *k.integer, k.lo, k.hi);
    } else {
      double v = k.degrees ? *k.real / kDeg : *k.real;
      map.Get(k.name, &v);
      map.CheckRange(k.name, v, k.lo, k.hi);
      *k.real = k.degrees ? v * kDeg : v;
    }
  }
  map.Finish();
}

void WriteKeys(std::ostream& out, const char* indent, const std::vector<Key>& keys) {
  for (const Key& k : keys) {
    out << indent << k.name << ": ";
    if (k.flag) {
      out << (*k.flag ? "true" : "false");
    } else if (k.integer) {
      out << *k.integer;
    } else {
      out << (k.degrees ? *k.real * 180.0 / M_PI : *k.real);
    }
    out << "\n";
  }
}

void ReadMovers(YamlMap map, MoverOptions* o) { ReadKeys(map, MoverKeys(o)); }

using egomotion::EstimatorOptions;
using egomotion::Method;
using egomotion::OdometryUse;

std::vector<Key> IcpKeys(egomotion::IcpOptions* o) {
  return {Real("max_correspondence_m", &o->max_correspondence_m, 0.0, 10.0),
          Integer("max_iterations", &o->max_iterations, 1, 10000),
          Real("transformation_epsilon", &o->transformation_epsilon, 0.0, 1.0)};
}

// The scan-to-scan estimator's sections (configuration egomotion.estimator).
std::vector<std::pair<const char*, std::vector<Key>>> EstimatorSections(EstimatorOptions* o) {
  return {
      {"point_features",
       {Real("jump_m", &o->points.jump_m, 0.0, 10.0),
        Real("jump_per_m", &o->points.jump_per_m, 0.0, 1.0),
        Real("max_extent_m", &o->points.max_extent_m, 0.0, 10.0),
        Real("min_clearance_m", &o->points.min_clearance_m, 0.0, 10.0)}},
      {"point_match",
       {Real("pair_tolerance_m", &o->point_match.pair_tolerance_m, 0.0, 10.0),
        Real("match_distance_m", &o->point_match.match_distance_m, 0.0, 10.0),
        Real("max_translation_m", &o->point_match.max_translation_m, 0.0, 100.0),
        Degrees("max_rotation_deg", &o->point_match.max_rotation_rad, 0.0, 180.0),
        Integer("min_inliers", &o->point_match.min_inliers, 2, 1000)}},
      {"lines",
       {Integer("k", &o->lines.k, 1, 100), Real("straight_deg", &o->lines.straight_deg, 0.0, 90.0),
        Real("jump_m", &o->lines.jump_m, 0.0, 10.0),
        Real("jump_per_m", &o->lines.jump_per_m, 0.0, 1.0),
        Integer("min_points", &o->lines.min_points, 2, 10000),
        Real("min_length_m", &o->lines.min_length_m, 0.0, 100.0),
        Real("max_rms_m", &o->lines.max_rms_m, 0.0, 1.0)}},
      {"corners",
       {Real("min_angle_deg", &o->corners.min_angle_deg, 0.0, 90.0),
        Real("max_gap_m", &o->corners.max_gap_m, 0.0, 10.0),
        Real("max_reach_m", &o->corners.max_reach_m, 0.0, 10.0)}},
      {"line_match",
       {Real("max_center_distance_m", &o->line_match.max_center_distance_m, 0.0, 10.0),
        Real("max_direction_deg", &o->line_match.max_direction_deg, 0.0, 90.0)}},
      {"icp", IcpKeys(&o->icp)},
      {"icp_alone", IcpKeys(&o->icp_alone)},
      {"correlative",
       {Real("resolution_m", &o->correlative.resolution_m, 0.005, 1.0),
        Real("sigma_m", &o->correlative.sigma_m, 0.001, 10.0),
        Real("max_range_m", &o->correlative.max_range_m, 0.1, 1000.0),
        Real("window_m", &o->correlative.window_m, 0.0, 50.0),
        Degrees("window_deg", &o->correlative.window_rad, 0.0, 180.0),
        Degrees("angular_step_deg", &o->correlative.angular_step_rad, 0.01, 45.0),
        Real("search_spacing_m", &o->correlative.search_spacing_m, 0.0, 10.0)}},
      {"point_to_line",
       {Real("max_distance_m", &o->point_to_line.max_distance_m, 0.001, 10.0),
        Integer("iterations", &o->point_to_line.iterations, 1, 1000),
        Real("cauchy_m", &o->point_to_line.cauchy_m, 1e-4, 10.0)}},
      {"odometry_noise",
       {Real("sigma_xy_min_m", &o->odometry_noise.sigma_xy_min_m, 0.0, 10.0),
        Real("sigma_xy_per_m", &o->odometry_noise.sigma_xy_per_m, 0.0, 10.0),
        Degrees("sigma_theta_min_deg", &o->odometry_noise.sigma_theta_min_rad, 0.0, 90.0),
        Real("sigma_theta_per_rad", &o->odometry_noise.sigma_theta_per_rad, 0.0, 10.0),
        Degrees("sigma_theta_deg_per_m", &o->odometry_noise.sigma_theta_per_m, 0.0, 90.0)}},
  };
}

// The estimator's own keys (configuration egomotion.estimator).
std::vector<Key> EstimatorKeys(EstimatorOptions* o) {
  return {Flag("corner_points", &o->corner_points),
          Real("search_skip_score", &o->search_skip_score, 0.0, 2.0),
          Flag("correlative_search", &o->correlative_search),
          Real("odometry_window_m", &o->odometry_window_m, 0.0, 50.0),
          Degrees("odometry_window_deg", &o->odometry_window_rad, 0.0, 180.0),
          Real("odometry_gate_chi2", &o->odometry_gate_chi2, 0.0, 1e9),
          Real("scan_sigma_m", &o->scan_sigma_m, 1e-4, 10.0),
          Real("disagreement_m", &o->disagreement_m, 0.0, 10.0),
          Degrees("disagreement_deg", &o->disagreement_rad, 0.0, 180.0),
          Flag("line_pair_hypotheses", &o->line_pair_hypotheses),
          Real("degenerate_ratio", &o->degenerate_ratio, 0.0, 1.0),
          Flag("degenerate_search_from_features", &o->degenerate_search_from_features)};
}

void ReadEstimator(YamlMap map, EstimatorOptions* o) {
  for (auto& [name, keys] : EstimatorSections(o)) ReadKeys(map.Child(name), keys);
  ReadKeys(map, EstimatorKeys(o));
}

void ReadEgomotion(YamlMap map, EgomotionOptions* e) {
  map.GetEnum("method", &e->estimator.method);
  map.GetEnum("odometry", &e->estimator.odometry);
  ReadEstimator(map.Child("estimator"), &e->estimator);
  ReadKeys(map.Child("local_map"), LocalMapKeys(&e->estimator.local_map));
  ReadKeys(map.Child("pose_graph"), PoseGraphKeys(&e->pose_graph));
  map.Finish();
}

void WriteEgomotion(std::ostream& out, EgomotionOptions e) {
  out << "egomotion:\n  method: " << NameOf(e.estimator.method)
      << "\n  odometry: " << NameOf(e.estimator.odometry) << "\n  estimator:\n";
  WriteKeys(out, "    ", EstimatorKeys(&e.estimator));
  for (auto& [name, keys] : EstimatorSections(&e.estimator)) {
    out << "    " << name << ":\n";
    WriteKeys(out, "      ", keys);
  }
  out << "  local_map:\n";
  WriteKeys(out, "    ", LocalMapKeys(&e.estimator.local_map));
  out << "  pose_graph:\n";
  WriteKeys(out, "    ", PoseGraphKeys(&e.pose_graph));
}

void ReadPlanning(YamlMap map, PlanningOptions* p) {
  ReadKeys(map.Child("robot"), RobotKeys(&p->robot));
  ReadKeys(map.Child("planner"), PlannerKeys(&p->planner),
           [&](YamlMap* m) { m->GetEnum("route", &p->planner.route); });
  ReadKeys(map.Child("speed"), SpeedKeys(&p->speed));
  ReadKeys(map.Child("navigation"), NavigationKeys(&p->navigation));
  map.Finish();
}

std::vector<Key> ClockKeys(ClockOptions* o) {
  return {Real("backwards_tolerance_s", &o->backwards_tolerance_s, 0.0, 60.0),
          Real("nominal_rate_hz", &o->nominal_rate_hz, 0.01, 10000.0)};
}

// The bag section's keys: name and field, for reading and writing.
std::vector<std::pair<const char*, std::string*>> RosKeys(RosOptions* b) {
  return {{"scan_topic", &b->scan_topic},           {"disparity_topic", &b->disparity_topic},
          {"odom_topic", &b->odom_topic},           {"tf_topic", &b->tf_topic},
          {"tf_static_topic", &b->tf_static_topic}, {"base_frame", &b->base_frame},
          {"odom_frame", &b->odom_frame},           {"laser_frame", &b->laser_frame},
          {"camera_frame", &b->camera_frame},       {"truth_parent_frame", &b->truth_parent_frame},
          {"truth_frame", &b->truth_frame},         {"map_frame", &b->map_frame},
          {"goal_topic", &b->goal_topic},           {"cmd_vel_topic", &b->cmd_vel_topic}};
}

std::vector<Key> RosNodeKeys(RosOptions::Node* n) {
  return {Real("scan_timeout_s", &n->scan_timeout_s, 0.01, 60.0),
          Real("stereo_max_age_s", &n->stereo_max_age_s, 0.0, 60.0),
          Real("map_publish_rate_hz", &n->map_publish_rate_hz, 0.01, 100.0)};
}

void ReadInput(YamlMap map, InputOptions* in) {
  ReadKeys(map.Child("clock"), ClockKeys(&in->clock));
  map.Finish();
}

void ReadRos(YamlMap map, RosOptions* ros) {
  for (auto& [name, value] : RosKeys(ros)) {
    map.Get(name, value);
    if (value->empty()) throw InputError(map.file(), std::string("ros.") + name + " is empty");
  }
  ReadKeys(map.Child("node"), RosNodeKeys(&ros->node));
  map.Finish();
}

void ReadFaults(YamlMap map, FaultOptions* f) {
  map.Get("lrf_outage_rate", &f->lrf_outage_rate);
  map.Get("lrf_outage_scans", &f->lrf_outage_scans);
  map.Get("stereo_blackout_rate", &f->stereo_blackout_rate);
  map.Get("stereo_blackout_frames", &f->stereo_blackout_frames);
  map.Get("stuck_wheel_start_s", &f->stuck_wheel_start_s);
  map.Get("stuck_wheel_duration_s", &f->stuck_wheel_duration_s);
  map.Get("wheel_track_m", &f->wheel_track_m);
  map.Get("timestamp_jitter_s", &f->timestamp_jitter_s);
  map.CheckRange("lrf_outage_rate", f->lrf_outage_rate, 0.0, 1.0);
  map.CheckRange("lrf_outage_scans", f->lrf_outage_scans, 1, 100000);
  map.CheckRange("stereo_blackout_rate", f->stereo_blackout_rate, 0.0, 1.0);
  map.CheckRange("stereo_blackout_frames", f->stereo_blackout_frames, 1, 100000);
  map.CheckRange("stuck_wheel_start_s", f->stuck_wheel_start_s, 0.0, 1e6);
  map.CheckRange("stuck_wheel_duration_s", f->stuck_wheel_duration_s, 0.0, 1e6);
  map.CheckRange("wheel_track_m", f->wheel_track_m, 0.05, 5.0);
  map.CheckRange("timestamp_jitter_s", f->timestamp_jitter_s, 0.0, 1.0);
  map.Finish();
}

void ReadMatcher(YamlMap map, StereoMatcherOptions* o) {
  map.GetEnum("kind", &o->kind);
  ReadKeys(map, MatcherKeys(o));
  if (o->block_size % 2 == 0) {
    throw InputError(map.file(),
                     "stereo_matcher.block_size " + std::to_string(o->block_size) + " is not odd");
  }
}

void ReadSimulator(YamlMap map, SimulatorOptions* s) {
  map.Get("noise", &s->noise);
  map.GetEnum("stereo", &s->stereo);
  map.Get("seed", &s->seed);
  map.Get("speed_mps", &s->speed_mps);
  map.Get("max_turn_rate_rps", &s->max_turn_rate_rps);
  map.Get("lookahead_m", &s->lookahead_m);
  map.Get("goal_tolerance_m", &s->goal_tolerance_m);
  map.Get("step_s", &s->step_s);
  map.Get("max_duration_s", &s->max_duration_s);
  map.Get("lrf_rate_hz", &s->lrf_rate_hz);
  map.Get("lrf_time_offset_s", &s->lrf_time_offset_s);
  map.Get("lrf_dropout", &s->lrf_dropout);
  map.Get("stereo_rate_hz", &s->stereo_rate_hz);
  map.Get("stereo_time_offset_s", &s->stereo_time_offset_s);
  map.Get("stereo_dropout", &s->stereo_dropout);
  map.Get("stereo_outlier", &s->stereo_outlier);
  map.Get("odom_rate_hz", &s->odom_rate_hz);
  map.Get("odom_scale_error", &s->odom_scale_error);
  map.Get("odom_heading_drift_rad_per_m", &s->odom_heading_drift_rad_per_m);
  map.Get("odom_trans_sigma_per_sqrt_m", &s->odom_trans_sigma_per_sqrt_m);
  map.Get("odom_rot_sigma_per_sqrt_rad", &s->odom_rot_sigma_per_sqrt_rad);
  map.Get("odom_rot_sigma_per_sqrt_m", &s->odom_rot_sigma_per_sqrt_m);
  ReadFaults(map.Child("faults"), &s->faults);
  ReadKeys(map.Child("images"), ImageKeys(&s->images));

  map.CheckRange("speed_mps", s->speed_mps, 0.01, 5.0);
  map.CheckRange("max_turn_rate_rps", s->max_turn_rate_rps, 0.01, 10.0);
  map.CheckRange("lookahead_m", s->lookahead_m, 0.05, 10.0);
  map.CheckRange("goal_tolerance_m", s->goal_tolerance_m, 0.01, 1.0);
  map.CheckRange("step_s", s->step_s, 1e-4, 0.1);
  map.CheckRange("max_duration_s", s->max_duration_s, 1.0, 1e6);
  map.CheckRange("lrf_rate_hz", s->lrf_rate_hz, 0.1, 1000.0);
  map.CheckRange("stereo_rate_hz", s->stereo_rate_hz, 0.1, 1000.0);
  map.CheckRange("odom_rate_hz", s->odom_rate_hz, 0.1, 1000.0);
  map.CheckRange("lrf_time_offset_s", s->lrf_time_offset_s, 0.0, 10.0);
  map.CheckRange("stereo_time_offset_s", s->stereo_time_offset_s, 0.0, 10.0);
  map.CheckRange("lrf_dropout", s->lrf_dropout, 0.0, 1.0);
  map.CheckRange("stereo_dropout", s->stereo_dropout, 0.0, 1.0);
  map.CheckRange("stereo_outlier", s->stereo_outlier, 0.0, 1.0);
  map.CheckRange("odom_scale_error", s->odom_scale_error, -0.5, 0.5);
  map.CheckRange("odom_heading_drift_rad_per_m", s->odom_heading_drift_rad_per_m, -1.0, 1.0);
  map.CheckRange("odom_trans_sigma_per_sqrt_m", s->odom_trans_sigma_per_sqrt_m, 0.0, 1.0);
  map.CheckRange("odom_rot_sigma_per_sqrt_rad", s->odom_rot_sigma_per_sqrt_rad, 0.0, 1.0);
  map.CheckRange("odom_rot_sigma_per_sqrt_m", s->odom_rot_sigma_per_sqrt_m, 0.0, 1.0);
  map.Finish();
}

void WriteModel(std::ostream& out, const char* name, const SensorModelOptions& m) {
  out << "  " << name << ":\n"
      << "    p_detect_given_occupied: " << m.p_detect_given_occupied << "\n"
      << "    p_detect_given_free: " << m.p_detect_given_free << "\n"
      << "    observation_threshold: " << m.observation_threshold << "\n";
}

}  // namespace

namespace {
Config ReadConfig(const YAML::Node& root, const std::string& file) {
  Config config;
  YamlMap top(root, file);
  ReadInput(top.Child("input"), &config.input);
  ReadMatcher(top.Child("stereo_matcher"), &config.matcher);
  ReadRos(top.Child("ros"), &config.ros);
  ReadEgomotion(top.Child("egomotion"), &config.egomotion);
  ReadPlanning(top.Child("planning"), &config.planning);
  ReadMapping(top.Child("mapping"), &config.mapping);
  ReadSimulator(top.Child("simulator"), &config.simulator);
  top.Finish();
  return config;
}
}  // namespace

Config ParseConfig(const std::string& yaml_text, const std::string& file_name) {
  return ReadConfig(ParseYaml(yaml_text, file_name), file_name);
}

Config LoadConfig(const std::string& path) { return ReadConfig(LoadYamlFile(path), path); }

std::string ConfigToYaml(const Config& c) {
  std::ostringstream out;
  out.precision(10);
  ClockOptions clock = c.input.clock;  // copies: the key tables point into them
  out << "input:\n  clock:\n";
  WriteKeys(out, "    ", ClockKeys(&clock));
  RosOptions ros = c.ros;
  out << "ros:\n";
  for (const auto& [name, value] : RosKeys(&ros)) {
    out << "  " << name << ": \"" << *value << "\"\n";
  }
  out << "  node:\n";
  WriteKeys(out, "    ", RosNodeKeys(&ros.node));
  WriteEgomotion(out, c.egomotion);
  PlanningOptions p = c.planning;
  out << "planning:\n  robot:\n";
  WriteKeys(out, "    ", RobotKeys(&p.robot));
  out << "  planner:\n    route: " << NameOf(p.planner.route) << "\n";
  WriteKeys(out, "    ", PlannerKeys(&p.planner));
  out << "  speed:\n";
  WriteKeys(out, "    ", SpeedKeys(&p.speed));
  out << "  navigation:\n";
  WriteKeys(out, "    ", NavigationKeys(&p.navigation));
  const MappingOptions& m = c.mapping;
  out << "mapping:\n"
      << "  grid:\n"
      << "    resolution_m: " << m.grid.resolution_m << "\n"
      << "    window_cells: " << m.grid.window_cells << "\n"
      << "  prior: " << m.prior << "\n"
      << "  obstacle_threshold: " << m.obstacle_threshold << "\n"
      << "  free_threshold: " << m.free_threshold << "\n"
      << "  clamp_min: " << m.clamp_min << "\n"
      << "  clamp_max: " << m.clamp_max << "\n";
  WriteModel(out, "stereo", m.stereo);
  WriteModel(out, "lrf", m.lrf);
  out << "  stereo_range_k: " << m.stereo_range_k << "\n"
      << "  lrf_range_halfwidth_m: " << m.lrf_range_halfwidth_m << "\n"
      << "  floor_margin_m: " << m.floor_margin_m << "\n"
      << "  stereo_max_range_m: " << m.stereo_max_range_m << "\n"
      << "  stereo_obstacle_range_m: " << m.stereo_obstacle_range_m << "\n"
      << "  floor_sigma_k: " << m.floor_sigma_k << "\n"
      << "  stereo_min_support: " << m.stereo_min_support << "\n"
      << "  stereo_interval_pixels: " << m.stereo_interval_pixels << "\n"
      << "  stereo_interval_ref_m: " << m.stereo_interval_ref_m << "\n"
      << "  stereo_snap_to_range: " << (m.stereo_snap_to_range ? "true" : "false") << "\n"
      << "  lrf_resolves_stereo_range: " << (m.lrf_resolves_stereo_range ? "true" : "false") << "\n"
      << "  fusion_height_check: " << (m.fusion_height_check ? "true" : "false") << "\n"
      << "  fusion_min_views: " << m.fusion_min_views << "\n"
      << "  fusion_surface_radius_m: " << m.fusion_surface_radius_m << "\n"
      << "  stereo_free_sight_height_m: " << m.stereo_free_sight_height_m << "\n"
      << "  stereo_free_sight_gap_rows: " << m.stereo_free_sight_gap_rows << "\n"
      << "  stereo_thin_obstacle_m: " << m.stereo_thin_obstacle_m << "\n"
      << "  stereo_count_uncovered: " << (m.stereo_count_uncovered ? "true" : "false") << "\n"
      << "  octree_prob_hit: " << m.octree_prob_hit << "\n"
      << "  octree_prob_miss: " << m.octree_prob_miss << "\n"
      << "  octree_clamp_min: " << m.octree_clamp_min << "\n"
      << "  octree_clamp_max: " << m.octree_clamp_max << "\n"
      << "  octree_free_below: " << m.octree_free_below << "\n"
      << "  octree_max_halfwidth_m: " << m.octree_max_halfwidth_m << "\n"
      << "  octree_lrf_hits: " << (m.octree_lrf_hits ? "true" : "false") << "\n"

      << "  lrf_max_range_m: " << m.lrf_max_range_m << "\n"
      << "  floor_free_evidence: " << (m.floor_free_evidence ? "true" : "false") << "\n"
      << "  no_return_range_m: " << m.no_return_range_m << "\n"
      << "  stereo_blank_share: " << m.stereo_blank_share << "\n"
      << "  visibility: " << NameOf(m.visibility) << "\n"
      << "  visibility_sigma_factor: " << m.visibility_sigma_factor << "\n"
      << "  visibility_min_heights: " << m.visibility_min_heights << "\n"
      << "  visibility_conflict_heights: " << m.visibility_conflict_heights << "\n";
  MoverOptions movers = m.movers;
  out << "  movers:\n";
  WriteKeys(out, "    ", MoverKeys(&movers));
  const SimulatorOptions& s = c.simulator;
  out << "simulator:\n"
      << "  noise: " << (s.noise ? "true" : "false") << "\n"
      << "  stereo: " << NameOf(s.stereo) << "\n"
      << "  seed: " << s.seed << "\n"
      << "  speed_mps: " << s.speed_mps << "\n"
      << "  max_turn_rate_rps: " << s.max_turn_rate_rps << "\n"
      << "  lookahead_m: " << s.lookahead_m << "\n"
      << "  goal_tolerance_m: " << s.goal_tolerance_m << "\n"
      << "  step_s: " << s.step_s << "\n"
      << "  max_duration_s: " << s.max_duration_s << "\n"
      << "  lrf_rate_hz: " << s.lrf_rate_hz << "\n"
      << "  lrf_time_offset_s: " << s.lrf_time_offset_s << "\n"
      << "  lrf_dropout: " << s.lrf_dropout << "\n"
      << "  stereo_rate_hz: " << s.stereo_rate_hz << "\n"
      << "  stereo_time_offset_s: " << s.stereo_time_offset_s << "\n"
      << "  stereo_dropout: " << s.stereo_dropout << "\n"
      << "  stereo_outlier: " << s.stereo_outlier << "\n"
      << "  odom_rate_hz: " << s.odom_rate_hz << "\n"
      << "  odom_scale_error: " << s.odom_scale_error << "\n"
      << "  odom_heading_drift_rad_per_m: " << s.odom_heading_drift_rad_per_m << "\n"
      << "  odom_trans_sigma_per_sqrt_m: " << s.odom_trans_sigma_per_sqrt_m << "\n"
      << "  odom_rot_sigma_per_sqrt_rad: " << s.odom_rot_sigma_per_sqrt_rad << "\n"
      << "  odom_rot_sigma_per_sqrt_m: " << s.odom_rot_sigma_per_sqrt_m << "\n";
  const FaultOptions& f = s.faults;
  out << "  faults:\n"
      << "    lrf_outage_rate: " << f.lrf_outage_rate << "\n"
      << "    lrf_outage_scans: " << f.lrf_outage_scans << "\n"
      << "    stereo_blackout_rate: " << f.stereo_blackout_rate << "\n"
      << "    stereo_blackout_frames: " << f.stereo_blackout_frames << "\n"
      << "    stuck_wheel_start_s: " << f.stuck_wheel_start_s << "\n"
      << "    stuck_wheel_duration_s: " << f.stuck_wheel_duration_s << "\n"
      << "    wheel_track_m: " << f.wheel_track_m << "\n"
      << "    timestamp_jitter_s: " << f.timestamp_jitter_s << "\n";
  ImageOptions images = s.images;
  out << "  images:\n";
  WriteKeys(out, "    ", ImageKeys(&images));
  StereoMatcherOptions matcher = c.matcher;
  out << "stereo_matcher:\n  kind: " << NameOf(matcher.kind) << "\n";
  WriteKeys(out, "  ", MatcherKeys(&matcher));
  return out.str();
}

}  // namespace omninav::io
