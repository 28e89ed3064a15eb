#include "omninav/egomotion/pose_graph.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>

#include "omninav/egomotion/estimator.h"

namespace omninav::egomotion {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The error of a measured relative pose a_T_b between two nodes (x, y, theta each), in a's
// frame, whitened by the edge's sigmas.
struct RelativePoseError {
  RelativePoseError(const Pose2& measured, const Eigen::Vector3d& sigma)
      : m(measured), w(sigma.cwiseInverse()) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    const T c = cos(a[2]), s = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T dth = b[2] - a[2] - T(m.theta);
    r[0] = (c * dx + s * dy - T(m.x)) * T(w(0));
    r[1] = (-s * dx + c * dy - T(m.y)) * T(w(1));
    r[2] = atan2(sin(dth), cos(dth)) * T(w(2));
    return true;
  }

  static ceres::CostFunction* Create(const Pose2& measured, const Eigen::Vector3d& sigma) {
    return new ceres::AutoDiffCostFunction<RelativePoseError, 3, 3, 3>(
        new RelativePoseError(measured, sigma));
  }

  Pose2 m;
  Eigen::Vector3d w;
};

double Chi2(const Pose2& a, const Pose2& b, const Pose2& measured, const Eigen::Vector3d& sigma) {
  const double pa[3] = {a.x, a.y, a.theta}, pb[3] = {b.x, b.y, b.theta};
  double r[3];
  RelativePoseError(measured, sigma)(pa, pb, r);
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

}  // namespace

TurnSpan LocateTurn(const Points2& before, const std::vector<const Points2*>& scans,
                    const std::vector<Pose2>& online, const std::vector<Pose2>& corrected,
                    int split, const CorrelativeOptions& grid_options, double min_score,
                    double window_m, double window_rad) {
  assert(scans.size() == online.size() && scans.size() == corrected.size());
  Points2 points = before;
  for (size_t i = split; i < scans.size(); ++i) {
    const Eigen::Matrix2d R = corrected[i].rotation();
    for (const auto& p : *scans[i]) points.push_back(R * p + corrected[i].translation());
  }
  const LikelihoodGrid grid(points, grid_options);
  const auto located = [&](int i, const Pose2& pose) {
    const auto found = CorrelativeMatch(grid, *scans[i], pose, min_score, window_m, window_rad);
    return found ? found->score : 0.0;
  };
  TurnSpan span{-1, split};
  for (int i = split - 1; i >= 0; --i) {
    const double at_online = located(i, online[i]), at_corrected = located(i, corrected[i]);
    if (at_corrected > at_online) {
      span.first_after = i;
    } else if (at_online > 0.0) {
      span.last_before = i;
      break;
    }
  }
  return span;
}

std::vector<int> TurnLinks(const std::vector<bool>& doubtful, const TurnSpan& span) {
  std::vector<int> links;
  for (int n = span.last_before + 1; n <= span.first_after; ++n) {
    if (doubtful[n]) links.push_back(n);
  }
  if (links.empty()) {
    for (int n = span.last_before + 1; n <= span.first_after; ++n) links.push_back(n);
  }
  return links;
}

// Consecutive scans in the frame of their first (the anchor), at the online poses.
struct PoseGraph::Submap {
  int anchor = 0;
  int last = 0;
  double end_travel_m = 0.0;
  Points2 points;              // anchor LRF frame
  std::vector<int> seen_from;  // the node each point is from
  std::vector<double> ranges_m;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;                     // the points' box
  std::unique_ptr<LikelihoodGrid> grid;         // built on demand for the closure search
  std::unique_ptr<LikelihoodGrid> global_grid;  // ... for the global one (every heading)
  std::unique_ptr<LineTarget> target;

  // The nodes whose points are nearest (in `target`, built on `points`) to `scan`'s at
  // anchor_T_scan, and the share of those points each has.
  std::vector<std::pair<int, double>> SeenBy(const Points2& scan,
                                             const Pose2& anchor_T_scan) const {
    std::vector<int> votes(last - anchor + 1, 0);
    int total = 0;
    const Eigen::Matrix2d R = anchor_T_scan.rotation();
    for (const auto& p : scan) {
      const int i = target->Nearest(R * p + anchor_T_scan.translation());
      if (i < 0) continue;
      ++votes[seen_from[i] - anchor];
      ++total;
    }
    std::vector<std::pair<int, double>> seen;
    for (size_t k = 0; k < votes.size(); ++k) {
      if (votes[k] > 0) seen.emplace_back(anchor + static_cast<int>(k), double(votes[k]) / total);
    }
    return seen;
  }
};

PoseGraph::PoseGraph(const PoseGraphOptions& options, const CorrelativeOptions& grid,
                     const PointToLineOptions& refine)
    : options_(options),
      grid_options_(grid),
      refine_(refine),
      closure_sigma_(options.closure_sigma_m, options.closure_sigma_m, options.closure_sigma_rad) {
  grid_options_.window_m = options_.closure_window_m;
}

PoseGraph::~PoseGraph() = default;

size_t PoseGraph::memory_bytes() const {
  size_t bytes = (online_.size() + poses_.size() + search_.size()) * sizeof(Pose2) +
                 (travel_m_.size() + missed_turn_rad_.size()) * sizeof(double) +
                 closures_.size() * sizeof(LoopClosure);
  for (const auto& c : closures_) bytes += c.seen_by.size() * sizeof(c.seen_by[0]);
  for (const auto& s : submaps_) {
    bytes += s->points.size() * (sizeof(Eigen::Vector2d) + sizeof(double) + sizeof(int));
    if (s->grid) bytes += s->grid->memory_bytes();
    if (s->global_grid) bytes += s->global_grid->memory_bytes();
    if (s->target) bytes += s->points.size() * (2 * sizeof(Eigen::Vector2d) + 3 * sizeof(int));
  }
  return bytes;
}

void PoseGraph::AddScan(const ScanFeatures& scan, const Pose2& world_T_lrf, double link_score) {
  const int node = static_cast<int>(online_.size());
  travel_m_.push_back(node == 0
                          ? 0.0
                          : travel_m_.back() +
                                (world_T_lrf.translation() - online_.back().translation()).norm());
  online_.push_back(world_T_lrf);
  poses_.push_back(world_T_lrf);
  search_.push_back(correction_ * world_T_lrf);
  NoteLink(node, link_score);
  window_scans_.emplace_back();
  if (!episodes_.empty() && !episodes_.back().resolved && node <= episodes_.back().search_end) {
    window_scans_.back() = scan.sparse;
  }
  if (submaps_.empty() ||
      submaps_.back()->last - submaps_.back()->anchor + 1 >= options_.submap_scans) {
    StartSubmap(node);
  }
  Submap& s = *submaps_.back();
  s.last = node;
  s.end_travel_m = travel_m_.back();
  const Pose2 anchor_T_lrf = Between(online_[s.anchor], world_T_lrf);
  const Eigen::Matrix2d R = anchor_T_lrf.rotation();
  const Eigen::Vector2d t = anchor_T_lrf.translation();
  for (const auto& p : scan.points) {
    if (p.norm() > grid_options_.max_range_m) continue;
    s.points.push_back(R * p + t);
    s.seen_from.push_back(node);
    s.ranges_m.push_back(p.norm());
    s.lo = s.lo.cwiseMin(s.points.back());
    s.hi = s.hi.cwiseMax(s.points.back());
  }
  ++summary_.nodes;
  summary_.submaps = static_cast<long>(submaps_.size());
  const auto t0 = Clock::now();
  if (node % options_.closure_every_scans == 0) SearchClosures(scan, node);
  for (int id = 0; id < static_cast<int>(episodes_.size()); ++id) {
    const Episode& e = episodes_[id];
    if (e.resolved) continue;
    const bool far = node > e.search_end;
    if ((node - e.start) % (far ? options_.global_far_every_scans : options_.global_every_scans) ==
        0) {
      SearchGlobally(scan, node, id, far);
    }
  }
  summary_.search_ms += MsSince(t0);
}

void PoseGraph::StartSubmap(int node) {
  if (!submaps_.empty() && submaps_.back()->anchor == node) return;
  submaps_.push_back(std::make_unique<Submap>());
  submaps_.back()->anchor = node;
  submaps_.back()->last = node;
}

void PoseGraph::NoteLink(int node, double link_score) {
  const bool doubtful = node > 0 && link_score < options_.doubt_score;
  doubtful_.push_back(doubtful);
  loosened_.push_back(false);
  missed_turn_rad_.push_back(0.0);
  if (!doubtful || options_.global_search_scans <= 0) return;
  if (!episodes_.empty() && !episodes_.back().resolved && node <= episodes_.back().search_end) {
    episodes_.back().search_end = node + options_.global_search_scans;
    return;
  }
  episodes_.push_back(Episode{node, node + options_.global_search_scans, false});
  ++summary_.doubt_episodes;
  StartSubmap(node);  // the chain before the doubt is what the episode's scans are searched in
}

const LikelihoodGrid& PoseGraph::SubmapGrid(int k, bool global) {
  Submap& s = *submaps_[k];
  grid_lru_.erase(std::remove(grid_lru_.begin(), grid_lru_.end(), k), grid_lru_.end());
  grid_lru_.push_back(k);
  std::unique_ptr<LikelihoodGrid>& grid = global ? s.global_grid : s.grid;
  if (!grid) {
    CorrelativeOptions o = grid_options_;
    o.max_range_m = std::numeric_limits<double>::max() / 4;  // already within range
    if (global) {
      o.window_m = std::max(options_.global_window_m, options_.global_far_window_m);
      o.window_rad = M_PI;
    }
    grid = std::make_unique<LikelihoodGrid>(s.points, o);
  }
  if (!s.target) {
    s.target = std::make_unique<LineTarget>(s.points, refine_.max_distance_m, s.ranges_m);
  }
  while (static_cast<int>(grid_lru_.size()) > options_.closure_grids_cached) {
    Submap& old = *submaps_[grid_lru_.front()];
    old.grid.reset();
    old.global_grid.reset();
    old.target.reset();
    grid_lru_.erase(grid_lru_.begin());
  }
  return *grid;
}

void PoseGraph::SearchClosures(const ScanFeatures& scan, int node) {
  // The candidates, nearest first: finished submaps left long enough ago, within the radius.
  std::vector<std::pair<double, int>> candidates;
  for (int k = 0; k + 1 < static_cast<int>(submaps_.size()); ++k) {
    const Submap& s = *submaps_[k];
    if (travel_m_[node] - s.end_travel_m < options_.closure_min_travel_m) continue;
    const double d = NearestScan(s, node);
    if (d <= options_.closure_radius_m) candidates.emplace_back(d, k);
  }
  std::sort(candidates.begin(), candidates.end());
  if (static_cast<int>(candidates.size()) > options_.closure_submaps) {
    candidates.resize(options_.closure_submaps);
  }
  for (const auto& [distance, k] : candidates) {
    const Pose2 guess = Between(search_[submaps_[k]->anchor], search_[node]);
    const LikelihoodGrid& grid = SubmapGrid(k);
    ++summary_.closure_searches;
    const auto found = CorrelativeMatch(grid, scan.sparse, guess, options_.closure_min_score,
                                        options_.closure_window_m, options_.closure_window_rad);
    LoopClosure c;
    if (found && MakeClosure(scan, node, k, found->prev_T_cur, &c)) closures_.push_back(c);
  }
}

void PoseGraph::SearchGlobally(const ScanFeatures& scan, int node, int id, bool far) {
  const Episode& e = episodes_[id];
  // Near: a heading wrong by a after the doubt puts a scan d of travel later up to
  // 2 d sin(a / 2) off, so the window grows with the travel.
  const double since_m = travel_m_[node] - travel_m_[e.start];
  const double near_window_m =
      std::min(options_.global_window_m, options_.closure_window_m + 2.0 * since_m);
  for (int k = 0; k < static_cast<int>(submaps_.size()) && submaps_[k]->last < e.start; ++k) {
    const Submap& s = *submaps_[k];
    Pose2 centre = Between(search_[s.anchor], search_[node]);
    double window_m = near_window_m;
    if (far) {
      if (s.points.empty()) continue;
      centre = Pose2(0.5 * (s.lo.x() + s.hi.x()), 0.5 * (s.lo.y() + s.hi.y()), 0.0);
      window_m = std::min(options_.global_far_window_m, 0.5 * (s.hi - s.lo).maxCoeff());
    } else if (NearestScan(s, node) > options_.closure_radius_m) {
      continue;
    }
    const LikelihoodGrid& grid = SubmapGrid(k, true);
    ++summary_.global_searches;
    const auto found =
        CorrelativeMatch(grid, scan.sparse, centre, options_.closure_min_score, window_m, M_PI);
    LoopClosure c;
    if (!found || !MakeClosure(scan, node, k, found->prev_T_cur, &c)) continue;
    c.episode = id;
    closures_.push_back(c);
  }
  ResolveEpisode(id, node);
}

bool PoseGraph::MakeClosure(const ScanFeatures& scan, int node, int k, const Pose2& found,
                            LoopClosure* closure) {
  ++summary_.closures_found;
  const Submap& s = *submaps_[k];
  Eigen::Matrix3d jtj;
  int used = 0;
  const Pose2 refined = RefinePointToLine(*s.target, scan.points, found, refine_, &jtj, &used);
  if (used == 0 || TranslationFix(jtj).Degenerate(options_.degenerate_ratio)) {
    ++summary_.closures_refused;  // a corridor: the match slides along it
    return false;
  }
  // The refinement is continuous, the lattice and the field's cells are not (5 cm, 1 deg):
  // it stands unless it left the lattice pose's cell for another basin.
  const Pose2 moved = Between(found, refined);
  const bool stays = moved.translation().norm() <= 2.0 * grid_options_.resolution_m &&
                     std::fabs(moved.theta) <= 2.0 * grid_options_.angular_step_rad;
  closure->scan = node;
  closure->submap = k;
  closure->anchor = s.anchor;
  closure->anchor_T_scan = stays ? refined : found;
  closure->score = (s.grid ? *s.grid : *s.global_grid).Score(scan.sparse, closure->anchor_T_scan);
  closure->seen_by = s.SeenBy(scan.points, closure->anchor_T_scan);
  return true;
}

double PoseGraph::NearestScan(const Submap& s, int node) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = s.anchor; i <= s.last; ++i) {
    nearest = std::min(nearest, (search_[i].translation() - search_[node].translation()).norm());
  }
  return nearest;
}

Pose2 PoseGraph::Correction(const LoopClosure& c) const {
  return search_[c.anchor] * c.anchor_T_scan * search_[c.scan].inverse();
}

void PoseGraph::ResolveEpisode(int id, int node) {
  Episode& e = episodes_[id];
  std::vector<int> mine;
  for (int i = 0; i < static_cast<int>(closures_.size()); ++i) {
    if (closures_[i].episode == id) mine.push_back(i);
  }
  // The closure most others agree with: their corrections move each other's scans alike.
  std::vector<int> best;
  Pose2 g;
  for (int i : mine) {
    const Pose2 gi = Correction(closures_[i]);
    std::vector<int> agreeing;
    for (int j : mine) {
      const Pose2 d = Between(gi * search_[closures_[j].scan],
                              Correction(closures_[j]) * search_[closures_[j].scan]);
      if (d.translation().norm() <= options_.global_agree_m &&
          std::fabs(d.theta) <= options_.global_agree_rad) {
        agreeing.push_back(j);
      }
    }
    if (agreeing.size() > best.size()) {
      best = agreeing;
      g = gi;
    }
  }
  if (static_cast<int>(best.size()) < options_.global_min_agreeing) return;
  e.resolved = true;
  ++summary_.episodes_resolved;
  for (int i : mine) {
    closures_[i].inconsistent = std::find(best.begin(), best.end(), i) == best.end();
    closures_[i].accepted = !closures_[i].inconsistent;
  }
  // A correction within the agreement's tolerance says the chain was right: its links stay.
  const Pose2 moved = Between(search_[node], g * search_[node]);
  const bool wrong = moved.translation().norm() > options_.global_agree_m ||
                     std::fabs(moved.theta) > options_.global_agree_rad;
  // A right chain is corrected from the episode's start, and no link of it turned.
  const TurnSpan span = wrong ? PlaceTurn(e, g, WrongLink(e, g)) : TurnSpan{e.start - 1, e.start};
  for (int n = span.first_after; n <= node; ++n) search_[n] = g * search_[n];
  if (wrong) {
    // The scans do not say which of the span's links turned: each takes an even share.
    const std::vector<int> links = TurnLinks(doubtful_, span);
    for (int n : links) {
      loosened_[n] = true;
      missed_turn_rad_[n] = NormalizeAngle(g.theta) / static_cast<double>(links.size());
    }
  }
  for (int n = e.start; n <= std::min(e.search_end, node); ++n) Points2().swap(window_scans_[n]);
  correction_ = g * correction_;
}

int PoseGraph::SubmapBefore(const Episode& e) const {
  int k = 0;
  while (k + 1 < static_cast<int>(submaps_.size()) && submaps_[k + 1]->last < e.start) ++k;
  return k;
}

int PoseGraph::WrongLink(const Episode& e, const Pose2& g) {
  // The scans of the episode's window before the wrong link align with the chain before the
  // doubt at their online poses, those after it at the corrected ones: the link is where the
  // sum of the better alignments is highest (scored in the last submap before the doubt).
  const int k = SubmapBefore(e);
  const LikelihoodGrid& grid = SubmapGrid(k);
  const Pose2& anchor = search_[submaps_[k]->anchor];
  const int last = std::min(e.search_end, static_cast<int>(search_.size()) - 1);
  std::vector<double> online(last + 2, 0.0), corrected(last + 2, 0.0);  // prefix sums
  for (int n = e.start; n <= last; ++n) {
    const Points2& points = window_scans_[n];
    online[n + 1] = online[n] + grid.Score(points, Between(anchor, search_[n]));
    corrected[n + 1] = corrected[n] + grid.Score(points, Between(anchor, g * search_[n]));
  }
  int best = e.start;
  double best_sum = -1.0;
  for (int j = e.start; j <= last; ++j) {
    if (!doubtful_[j]) continue;
    const double sum = (online[j] - online[e.start]) + (corrected[last + 1] - corrected[j]);
    if (sum > best_sum) {
      best_sum = sum;
      best = j;
    }
  }
  return best;
}

TurnSpan PoseGraph::PlaceTurn(const Episode& e, const Pose2& g, int split) {
  const Submap& before = *submaps_[SubmapBefore(e)];
  const Pose2& anchor = search_[before.anchor];
  const int last = std::min(e.search_end, static_cast<int>(search_.size()) - 1);
  std::vector<const Points2*> scans;
  std::vector<Pose2> online, corrected;
  for (int n = e.start; n <= last; ++n) {
    scans.push_back(&window_scans_[n]);
    online.push_back(Between(anchor, search_[n]));
    corrected.push_back(Between(anchor, g * search_[n]));
  }
  CorrelativeOptions o = grid_options_;
  o.max_range_m = std::numeric_limits<double>::max() / 4;  // already within range
  const TurnSpan span = LocateTurn(before.points, scans, online, corrected, split - e.start, o,
                                   options_.closure_min_score, options_.closure_window_m,
                                   options_.closure_window_rad);
  return {span.last_before + e.start, span.first_after + e.start};
}

// A submap is its scans at their online poses, and those drift: on fhw (scans 0.83 m apart)
// 40 scans span 33 m. Tied to the anchor alone, a match in the submap's far end carries the
// drift in between into the graph. The match is a fit to the points of the scans that saw
// what it matched, so it ties the scan to each of those, weighted by its share of the matched
// points: the shares' costs add up to the closure's one, and where the submap holds together
// (its scans' relative online poses are right) the ties agree and act as the one closure.
std::vector<PoseGraph::Tie> PoseGraph::Ties(const LoopClosure& c) const {
  if (c.seen_by.empty()) return {Tie{c.anchor, c.anchor_T_scan, 1.0}};
  std::vector<Tie> ties;
  for (const auto& [node, share] : c.seen_by) {
    ties.push_back({node, Between(online_[node], online_[c.anchor]) * c.anchor_T_scan, share});
  }
  return ties;
}

double PoseGraph::ClosureChi2(const LoopClosure& c) const {
  double chi2 = 0.0;
  for (const Tie& t : Ties(c)) {
    chi2 += t.share * Chi2(poses_[t.node], poses_[c.scan], t.node_T_scan, closure_sigma_);
  }
  return chi2;
}

void PoseGraph::AddClosure(const LoopClosure& closure) {
  LoopClosure c = closure;
  c.anchor = submaps_.at(c.submap)->anchor;
  c.accepted = true;
  closures_.push_back(c);
  ++summary_.closures_found;
}

bool PoseGraph::Solve(bool first) {
  const size_t n = poses_.size();
  std::vector<std::array<double, 3>> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = {poses_[i].x, poses_[i].y, poses_[i].theta};
  ceres::Problem problem;
  const PoseGraphOptions& o = options_;
  for (size_t i = 1; i < n; ++i) {
    Pose2 step = Between(online_[i - 1], online_[i]);
    double sm = o.odometry_sigma_m + o.odometry_sigma_per_m * step.translation().norm();
    double sr = o.odometry_sigma_rad + o.odometry_sigma_rad_per_rad * std::fabs(step.theta);
    if (loosened_[i]) {
      // Its share of the turn the scans missed, as uncertain as itself, and with the turn
      // the step's direction: the length stands (a robot turning on the spot hides a turn,
      // not a journey), its direction is as unknown.
      step.theta = NormalizeAngle(step.theta + missed_turn_rad_[i]);
      sr = std::max(sr, std::fabs(missed_turn_rad_[i]));
      sm = o.odometry_sigma_m + step.translation().norm();
    }
    problem.AddResidualBlock(RelativePoseError::Create(step, Eigen::Vector3d(sm, sm, sr)), nullptr,
                             x[i - 1].data(), x[i].data());
  }
  for (const LoopClosure& c : closures_) {
    if (!c.accepted) continue;
    for (const Tie& t : Ties(c)) {
      problem.AddResidualBlock(RelativePoseError::Create(t.node_T_scan, closure_sigma_),
                               new ceres::ScaledLoss(new ceres::HuberLoss(o.closure_huber), t.share,
                                                     ceres::TAKE_OWNERSHIP),
                               x[t.node].data(), x[c.scan].data());
    }
  }
  if (n < 2) return true;  // nothing to optimise (the caller says so)
  problem.AddParameterBlock(x[0].data(), 3);
  problem.SetParameterBlockConstant(x[0].data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (first) summary_.cost_before = summary.initial_cost;
  summary_.cost_after = summary.final_cost;
  summary_.iterations += static_cast<int>(summary.iterations.size());
  summary_.converged = summary.termination_type == ceres::CONVERGENCE;
  summary_.solver_report = summary.BriefReport();
  if (!summary.IsSolutionUsable()) return false;
  for (size_t i = 0; i < n; ++i) poses_[i] = Pose2(x[i][0], x[i][1], NormalizeAngle(x[i][2]));
  return true;
}

void PoseGraph::Optimise() {
  const auto t0 = Clock::now();
  // An episode whose global closures never agreed changes nothing.
  for (LoopClosure& c : closures_) {
    if (c.episode >= 0 && !episodes_[c.episode].resolved) {
      c.inconsistent = true;
      c.accepted = false;
    }
  }
  poses_ = search_;  // the online poses, corrected by the resolved episodes
  for (int round = 0;; ++round) {
    if (!Solve(round == 0)) {
      summary_.converged = false;
      summary_.usable = false;
      poses_ = online_;
      break;
    }
    if (round == 3) break;
    bool rejected = false;
    for (LoopClosure& c : closures_) {
      c.chi2 = ClosureChi2(c);
      if (c.inconsistent) continue;
      if (c.accepted && c.chi2 > options_.closure_reject_chi2) {
        c.accepted = false;
        rejected = true;
      }
    }
    if (!rejected) break;
  }
  summary_.closures_accepted = 0;
  summary_.closures_rejected = 0;
  summary_.closures_inconsistent = 0;
  for (const LoopClosure& c : closures_) {
    if (c.inconsistent) {
      ++summary_.closures_inconsistent;
    } else {
      ++(c.accepted ? summary_.closures_accepted : summary_.closures_rejected);
    }
  }
  summary_.memory_bytes = memory_bytes();
  summary_.optimise_ms = MsSince(t0);
}

}  // namespace omninav::egomotion
