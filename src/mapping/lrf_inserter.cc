#include <algorithm>
#include <cmath>
#include <vector>

#include "column_update.h"
#include "omninav/mapping/height_tree.h"
#include "omninav/mapping/inserters.h"
#include "omninav/mapping/occupancy_map.h"
#include "ray_casting.h"

namespace omninav::mapping {

struct LrfInserter::State {
  MappingOptions options;
  LrfConfig lrf;
  EventScratch scratch;
  std::vector<Span> spans;
  ColumnUpdate update;
  int scratch_radius = 0;
  int update_radius = 0;  // of the column update's dense index: the LRF's range

  void BuildSpans(const LaserRecord& scan);
  void ClearMovers(const std::vector<uint8_t>& mover_beams);
  void ShortenGrazing(const LaserRecord& scan);
  void Cast(const Pose2& world_T_lrf);
  void ComputeColumnHits(const LaserRecord& scan, const Pose2& world_T_lrf,
                         const OccupancyMap& map);
  // Where beam i hit, in the frame of `frame_T_lrf`.
  Eigen::Vector2d BeamPoint(const LaserRecord& scan, int i, const Pose2& frame_T_lrf) const {
    const double bearing = frame_T_lrf.theta + lrf.BeamBearing(i);
    return frame_T_lrf.translation() +
           scan.ranges_m[i] * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  }
};

LrfInserter::LrfInserter(const MappingOptions& options, const SensorConfig& sensors)
    : s_(std::make_unique<State>()) {
  s_->options = options;
  s_->lrf = sensors.lrf;
  s_->scratch_radius = ScratchRadius(options);
  s_->update_radius = DenseRadius(options.lrf_max_range_m, options.grid.resolution_m);
}

LrfInserter::~LrfInserter() = default;

void LrfInserter::Insert(const LaserRecord& scan, const Pose2& world_T_robot, OccupancyMap* map,
                         MapCounters* counters, const std::vector<uint8_t>& mover_beams) {
  ++counters->lrf_scans;
  const Pose2 world_T_lrf = world_T_robot * s_->lrf.mount.planar();
  s_->scratch.Reset(WorldToCell(world_T_lrf.translation(), s_->options.grid.resolution_m),
                    s_->scratch_radius);
  s_->BuildSpans(scan);
  s_->ShortenGrazing(scan);
  s_->ClearMovers(mover_beams);
  counters->lrf_mover_returns += std::count(mover_beams.begin(), mover_beams.end(), 1);
  s_->Cast(world_T_lrf);
  map->ApplyLrf(s_->scratch);
  if (s_->options.octree_lrf_hits) {
    s_->ComputeColumnHits(scan, world_T_lrf, *map);
    map->ApplyColumns(s_->update);
    counters->lrf_voxels_inserted += s_->update.HitCount();
  }
}

// Each beam: free before R - halfwidth, occupied to R + halfwidth (footnote 1); beyond the
// mapping range it only clears; no return: no measurement.
void LrfInserter::State::BuildSpans(const LaserRecord& scan) {
  const double hw = options.lrf_range_halfwidth_m;
  const int n = static_cast<int>(std::min(scan.ranges_m.size(), static_cast<size_t>(lrf.beams)));
  spans.assign(n, Span{});
  for (int i = 0; i < n; ++i) {
    const double r = scan.ranges_m[i];
    Span& span = spans[i];
    if (!lrf.IsReturn(r)) continue;
    span.measured = true;
    span.range = r;
    span.same_surface = 0.1 + 0.1 * r;
    if (r > options.lrf_max_range_m) {
      span.free_end = span.occ_start = span.occ_end = options.lrf_max_range_m;  // clears only
    } else {
      span.occupied = true;
      span.free_end = span.occ_start = r - hw;
      span.occ_end = r + hw;
    }
  }
}

// Grazing incidence (beyond the paper): a beam that runs almost along the surface it hits
// passes within a cell of that surface long before the hit, through cells the surface
// partly fills. Where both neighbouring hits say the surface runs at a small angle alpha
// to the beam, the free part stops res / sin(alpha) short of the hit.
void LrfInserter::State::ShortenGrazing(const LaserRecord& scan) {
  const double res = options.grid.resolution_m;
  const int n = static_cast<int>(spans.size());
  auto hit_point = [&](int i) { return BeamPoint(scan, i, Pose2()); };  // the LRF's frame
  for (int i = 0; i < n; ++i) {
    Span& span = spans[i];
    if (!span.occupied) continue;
    const Eigen::Vector2d p = hit_point(i);
    const Eigen::Vector2d beam = p.normalized();
    double sin_alpha = 1.0;  // the larger of the two neighbours' (the less grazing)
    bool both = true;
    double best = 0.0;
    for (int j : {i - 1, i + 1}) {
      if (j < 0 || j >= n || !spans[j].occupied) {
        both = false;
        break;
      }
      const Eigen::Vector2d along = (hit_point(j) - p).normalized();
      best = std::max(best, std::fabs(beam.x() * along.y() - beam.y() * along.x()));
    }
    if (both) sin_alpha = std::max(best, 1e-3);
    span.free_end = std::max(0.0, span.free_end - res / sin_alpha + res);
  }
}

// Issue 17: a beam that hit a tracked mover says the space before it is free (as far as
// ShortenGrazing left it), and nothing of where it hit.
void LrfInserter::State::ClearMovers(const std::vector<uint8_t>& mover_beams) {
  for (size_t i = 0; i < spans.size() && i < mover_beams.size(); ++i) {
    if (mover_beams[i] == 0 || !spans[i].occupied) continue;
    spans[i].occupied = false;
    spans[i].occ_start = spans[i].occ_end = spans[i].free_end;
  }
}

// Each beam's wedge into the scratch: not-O before free_end, O in the occupied interval;
// no return: no measurement out to no_return_range_m.
void LrfInserter::State::Cast(const Pose2& world_T_lrf) {
  const double res = options.grid.resolution_m;
  const double width = std::fabs(lrf.angle_increment_rad);
  const Eigen::Vector2d origin = world_T_lrf.translation();
  auto free_reach = [](const Span& s) { return s.occupied ? s.occ_end : s.free_end; };
  auto count_reach = [&](const Span&) { return options.no_return_range_m; };
  const Span none;
  const int n = static_cast<int>(spans.size());
  for (int i = 0; i < n; ++i) {
    const double bearing = world_T_lrf.theta + lrf.BeamBearing(i);
    const Eigen::Vector2d dir(std::cos(bearing), std::sin(bearing));
    const Span& before = i > 0 ? spans[i - 1] : none;
    const Span& after = i + 1 < n ? spans[i + 1] : none;
    if (!spans[i].measured) {
      ForEachWedgeCell(
          origin, bearing, dir, width, before, spans[i], after, res, count_reach,
          [&](const CellIndex& c, double, const Span&) { scratch.Mark(c, kNoMeasurement); });
      continue;
    }
    ForEachWedgeCell(origin, bearing, dir, width, before, spans[i], after, res, free_reach,
                     [&](const CellIndex& c, double t, const Span& s) {
                       if (t < s.free_end) {
                         scratch.Mark(c, kFreeEvent);
                       } else if (s.occupied && t >= s.occ_start) {
                         scratch.Mark(c, kOccupiedEvent);
                       }
                     });
  }
}

// Option octree_lrf_hits: each return the layer marks occupied is a hit at its point's voxel
// at the scan plane's height (no view: the height statistics are the stereo's).
void LrfInserter::State::ComputeColumnHits(const LaserRecord& scan, const Pose2& world_T_lrf,
                                           const OccupancyMap& map) {
  const HeightOcTree& tree = map.octree();
  const ColumnLayout& layout = map.columns();
  update.Clear(WorldToCell(world_T_lrf.translation(), options.grid.resolution_m), update_radius);
  for (size_t i = 0; i < spans.size(); ++i) {
    if (!spans[i].occupied) continue;
    const Eigen::Vector2d p = BeamPoint(scan, static_cast<int>(i), world_T_lrf);
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(p.x(), p.y(), lrf.mount.z, key)) continue;
    const int level = layout.LevelFromKey(key[2]);
    if (level < 0 || level >= layout.levels()) continue;
    update.At(KeyCell(key)).hits |= uint64_t{1} << level;
  }
}

}  // namespace omninav::mapping
