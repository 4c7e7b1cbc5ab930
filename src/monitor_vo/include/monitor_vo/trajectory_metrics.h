// Trajectory errors as the TUM RGB-D benchmark defines them (Sturm et al., IROS 2012):
// ATE: estimated and ground-truth stamps associated one-to-one (closest pairs first, within
// max_difference_s), the estimate aligned to the ground truth by Horn's closed form (rotation and
// translation, no scale), RMSE of the position differences.
// RPE: for each estimated pose i, the pose j closest to t_i + delta_s (pairs whose j is the last
// pose are dropped), ground-truth poses nearest in time (dropped when farther than twice the median
// ground-truth period); error = (est_i^-1 est_j) (gt_i^-1 gt_j)^-1 (the TUM tool's
// ominus order), RMSE of its translation and of
// its rotation angle.
#ifndef MONITOR_VO_TRAJECTORY_METRICS_H_
#define MONITOR_VO_TRAJECTORY_METRICS_H_

#include <vector>

#include <Eigen/Geometry>

#include "monitor_common/trajectory.h"

namespace monitor_vo {

struct AteResult {
  int pairs = 0;
  double rmse_m = 0.0, mean_m = 0.0, median_m = 0.0, max_m = 0.0;
  Eigen::Isometry3d T_gt_est = Eigen::Isometry3d::Identity();  // the alignment
};

struct RpeResult {
  int pairs = 0;
  double trans_rmse_m = 0.0;
  double rot_rmse_deg = 0.0;
};

// Index pairs (estimate, ground truth), sorted by estimate time.
std::vector<std::pair<int, int>> AssociateStamps(const std::vector<double>& est,
                                                 const std::vector<double>& gt,
                                                 double max_difference_s);

// Rotation R and translation t minimising sum |gt_k - (R est_k + t)|^2 (Horn / Umeyama, no scale).
Eigen::Isometry3d AlignHorn(const std::vector<Eigen::Vector3d>& est,
                            const std::vector<Eigen::Vector3d>& gt);

// Both throw std::invalid_argument when fewer than 3 (ATE) or 1 (RPE) pairs are found.
AteResult ComputeAte(const monitor_common::Trajectory& estimate,
                     const monitor_common::Trajectory& ground_truth,
                     double max_difference_s = 0.02);
RpeResult ComputeRpe(const monitor_common::Trajectory& estimate,
                     const monitor_common::Trajectory& ground_truth, double delta_s = 1.0);

}  // namespace monitor_vo

#endif  // MONITOR_VO_TRAJECTORY_METRICS_H_
