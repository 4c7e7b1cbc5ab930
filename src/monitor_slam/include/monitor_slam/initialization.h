// Initial guesses for pose-graph optimization.
#ifndef MONITOR_SLAM_INITIALIZATION_H_
#define MONITOR_SLAM_INITIALIZATION_H_

#include <vector>

#include "monitor_slam/pose_graph.h"

namespace monitor_slam {

// Linear approximation of a 2D pose graph (after Carlone et al., "A fast and accurate approximation
// for planar pose graph optimization", IJRR 2014): orientations first, by weighted linear least
// squares on theta_j - theta_i = z_theta + 2 pi k_ij (k_ij from the dead-reckoning chain of the
// links with use[k] and |to - from| == 1, else from a breadth-first tree of the used links), then
// positions by linear least squares given the orientations. Link k's information is scaled by
// weights[k] (all 1 when `weights` is empty; 0 leaves the link out). The `fixed` nodes (or the
// lowest id) keep their poses; nodes not connected to them keep theirs. Returns false (graph
// untouched) when a linear solve fails.
bool LinearInitialization(const std::vector<double>& weights, PoseGraph2* graph);

// The same made robust by iterative reweighting: links with |to - from| >= loop_min_id_gap get
// the Cauchy weight 1 / (1 + chi2 / scale_chi2) of their chi2 at the previous solution.
bool RobustLinearInitialization(int loop_min_id_gap, double scale_chi2, int iterations,
                                PoseGraph2* graph);

// SE(3) counterpart (chordal relaxation, after Carlone et al., "Initialization techniques for 3D
// SLAM", ICRA 2015): rotations by linear least squares on R_j = R_i Z_ij over the 9 entries of
// each rotation matrix (weight: mean of the rotation block's diagonal information), projected
// onto SO(3) by SVD; then positions by linear least squares given the rotations.
bool LinearInitialization(const std::vector<double>& weights, PoseGraph3* graph);
bool RobustLinearInitialization(int loop_min_id_gap, double scale_chi2, int iterations,
                                PoseGraph3* graph);

}  // namespace monitor_slam

#endif  // MONITOR_SLAM_INITIALIZATION_H_
