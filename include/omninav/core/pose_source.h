#pragma once

namespace omninav {

// Where the robot's poses come from - for mapping a log and for the navigation loop: the
// log's or the simulator's truth (a Carmen log's corrected poses), odometry, ego-motion from
// the LRF as the robot has it online (the paper's choice: egomotion::EgoMotionTracker), or
// that trajectory optimised over a pose graph with loop closures (offline only: the default
// of `omninav build`).
enum class PoseSource { kTruth, kOdometry, kEgomotion, kSlam };  // names: core/enum_names.h

}  // namespace omninav
