#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/core/pose2.h"
#include "omninav/egomotion/correlative.h"
#include "omninav/egomotion/icp.h"

namespace omninav::egomotion {

struct ScanFeatures;

// The offline back end (beyond the paper; Cartographer's global SLAM, Karto's sparse pose
// adjustment): every scan is a node at its online pose (EgoMotionTracker), consecutive
// scans are tied by their online motion, consecutive scans are grouped into submaps, and
// each scan is searched for in the older submaps near it with the branch-and-bound
// correlative matcher (loop closures). The graph is optimised with Ceres Solver under a
// robust loss; closures that the optimised graph still contradicts are rejected and the
// graph optimised again.
// PoseGraphOptions: core/options.h (configuration egomotion.pose_graph).

struct LoopClosure {
  int scan = 0;         // the node searched for
  int submap = 0;       // the submap it was found in
  int anchor = 0;       // the submap's first scan
  Pose2 anchor_T_scan;  // the match (LRF frames)
  double score = 0.0;
  bool accepted = true;
  double chi2 = 0.0;  // squared whitened residual after the last optimisation (ties weighted)
  int episode = -1;   // found by the global search of this doubt episode (-1: the local one)
  bool inconsistent = false;  // a global closure its episode's agreeing ones contradict
  // The submap's scans whose points are nearest to the matched ones, each with its share of
  // them (see PoseGraph::Ties); empty: the anchor alone.
  std::vector<std::pair<int, double>> seen_by;
};

struct PoseGraphSummary {
  long nodes = 0;
  long submaps = 0;
  long closure_searches = 0;  // (scan, submap) pairs searched
  long closures_found = 0;
  long closures_accepted = 0;
  long closures_rejected = 0;  // by the optimised graph's residuals
  long closures_refused = 0;   // found, but the refinement left a direction free
  long doubt_episodes = 0;     // doubtful links (PoseGraphOptions::doubt_score) opening a search
  long episodes_resolved = 0;  // ... whose global closures agreed on a correction
  long global_searches = 0;    // (scan, submap) pairs searched at every heading
  long closures_inconsistent = 0;  // global closures disagreeing with their episode's correction
  double cost_before = 0.0;        // Ceres' cost (half the sum of squared whitened residuals)
  double cost_after = 0.0;
  int iterations = 0;
  bool converged = false;
  bool usable = true;         // false: Ceres gave no usable solution; poses() are the online ones
  std::string solver_report;  // Ceres' brief report of the last solve
  size_t memory_bytes = 0;    // nodes, edges, submaps' points and the cached fields
  double search_ms = 0.0;     // wall time of the closure searches
  double optimise_ms = 0.0;
};

// Where in a run of scans the turn that a correction undoes happened: scan i is at
// `online[i]` if it was taken before the turn, at `corrected[i]` if after (both in the frame
// of `before`, the points the chain saw before the doubt). The scans from `split` on are
// after it. A robot turning among people faces, after the turn, what `before` never saw (the
// LRF looks ahead), so the earlier scans are searched for, near both of their poses
// (`window_m`, `window_rad`), in one field of `before` and the scans from `split` on at their
// corrected poses. Going back from `split`: a scan located at its corrected pose is after the
// turn; the first located at its online pose is before it, and so is every scan before that;
// a scan matching neither as well as `min_score` decides nothing.
struct TurnSpan {
  int last_before = -1;  // the last scan before the turn (-1: none)
  int first_after = 0;   // the first scan after it
};
TurnSpan LocateTurn(const Points2& before, const std::vector<const Points2*>& scans,
                    const std::vector<Pose2>& online, const std::vector<Pose2>& corrected,
                    int split, const CorrelativeOptions& grid, double min_score, double window_m,
                    double window_rad);

// The links of `span` (from last_before + 1 to first_after; link n joins node n - 1 to n)
// among which the missed turn is shared evenly: its doubtful links, all of them when none is.
std::vector<int> TurnLinks(const std::vector<bool>& doubtful, const TurnSpan& span);

class PoseGraph {
 public:
  PoseGraph(const PoseGraphOptions& options, const CorrelativeOptions& grid,
            const PointToLineOptions& refine);
  ~PoseGraph();
  PoseGraph(const PoseGraph&) = delete;
  PoseGraph& operator=(const PoseGraph&) = delete;

  // The next scan at its online pose (world_T_lrf); searches it in the older submaps.
  // `link_score`: how well its online motion from the scan before aligns with that scan
  // (mean likelihood); below PoseGraphOptions::doubt_score the link is doubtful.
  void AddScan(const ScanFeatures& scan, const Pose2& world_T_lrf, double link_score = 1.0);
  // A closure found elsewhere (another matcher, a user's constraint): between the first scan
  // of `closure.submap` and node `closure.scan`. It is checked like the ones found here.
  void AddClosure(const LoopClosure& closure);
  // Optimises the graph; throws nothing. A solve that ends without converging (iterations
  // exhausted) keeps its result and says converged false; one whose solution is unusable
  // keeps the online poses (summary: converged false, solver_report why).
  void Optimise();

  // world_T_lrf of every scan: optimised after Optimise(), the online ones before.
  const std::vector<Pose2>& poses() const { return poses_; }
  const std::vector<LoopClosure>& closures() const { return closures_; }
  const PoseGraphSummary& summary() const { return summary_; }
  size_t memory_bytes() const;

 private:
  struct Submap;
  // A doubt episode: from its first doubtful link, the scans searched for globally.
  struct Episode {
    int start = 0;       // the node after the first doubtful link
    int search_end = 0;  // the last node searched for
    bool resolved = false;
  };
  void StartSubmap(int node);
  void NoteLink(int node, double link_score);
  void SearchClosures(const ScanFeatures& scan, int node);
  // Searches `node` at every heading in the submaps finished before episode `id`: near its
  // online pose, or (far) anywhere in them.
  void SearchGlobally(const ScanFeatures& scan, int node, int id, bool far);
  // A closure of `node` in submap k from the match `found`, refined; false when refused.
  bool MakeClosure(const ScanFeatures& scan, int node, int k, const Pose2& found,
                   LoopClosure* closure);
  // When enough of the episode's closures agree: keeps them, rejects the rest, corrects the
  // search poses from the episode's start on.
  void ResolveEpisode(int id, int node);
  // The doubtful link of episode e at which correction g happened (see the .cc).
  int WrongLink(const Episode& e, const Pose2& g);
  // The nodes between which the turn g undoes happened (LocateTurn, from WrongLink's split).
  TurnSpan PlaceTurn(const Episode& e, const Pose2& g, int split);
  // The last submap finished before episode e.
  int SubmapBefore(const Episode& e) const;
  // The distance from node to the submap's nearest scan (search poses).
  double NearestScan(const Submap& s, int node) const;
  // The correction of the chain after the episode that closure c implies (search frame).
  Pose2 Correction(const LoopClosure& c) const;
  const LikelihoodGrid& SubmapGrid(int submap, bool global = false);
  // Closure c as relative poses from the scans that saw what it matched (see the .cc).
  struct Tie {
    int node = 0;
    Pose2 node_T_scan;
    double share = 1.0;
  };
  std::vector<Tie> Ties(const LoopClosure& c) const;
  double ClosureChi2(const LoopClosure& c) const;  // its ties' chi2, weighted, at poses_
  // Solves once over the accepted closures; returns false when Ceres failed.
  bool Solve(bool first);

  PoseGraphOptions options_;
  CorrelativeOptions grid_options_;
  PointToLineOptions refine_;
  Eigen::Vector3d closure_sigma_;  // x, y, theta of every closure's tie
  std::vector<Pose2> online_;      // world_T_lrf at the online estimate
  std::vector<Pose2> poses_;
  std::vector<Pose2> search_;            // the online poses corrected by the resolved episodes
  Pose2 correction_;                     // ... the newest node's correction
  std::vector<bool> doubtful_;           // node's link from the one before
  std::vector<bool> loosened_;           // ... and in a resolved episode's turn span
  std::vector<double> missed_turn_rad_;  // ... the share of the turn its scans missed
  std::vector<Episode> episodes_;
  std::vector<Points2> window_scans_;  // sparse points of the nodes in an open episode's window
  std::vector<double> travel_m_;       // distance travelled up to each node (online)
  std::vector<std::unique_ptr<Submap>> submaps_;
  std::vector<int> grid_lru_;  // submaps whose fields are built, least recently used first
  std::vector<LoopClosure> closures_;
  PoseGraphSummary summary_;
};

}  // namespace omninav::egomotion
