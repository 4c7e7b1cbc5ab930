// Pose-graph optimization with Ceres (Levenberg-Marquardt, sparse Cholesky), robust against false
// loop closures.
//
// Robustness (options.robust):
//   "switchable": switchable constraints (Suenderhauf & Protzel, IROS 2012). Each loop-closure
//       link (|to - from| >= loop_min_id_gap) gets a switch s in [0, 1] that scales its residual,
//       with a prior (1 - s) / switch_prior_sigma pulling it towards 1. Links whose switch ends
//       below switch_accept_threshold are rejected. The switches start from the solution of the
//       "cauchy" stage below (from odometry alone they tend to turn every loop closure off).
//   "cauchy": a Cauchy kernel of scale cauchy_scale (in units of the whitened error) on loop
//       closures; links whose chi2 ends above outlier_chi2 are rejected (with "switchable" this
//       is the first stage only).
//   "none": plain least squares, nothing rejected.
// With reoptimize_inliers, a final plain least-squares run on the accepted links (odometry plus
// loop closures not rejected) starts from the robust solution, so that a graph without outliers
// reaches the same optimum as a plain solver; rejected links whose chi2 at that solution is below
// reinstate_chi2 are then taken back (borderline true loops) and the run repeated (<= 3 rounds).
// Odometry links (consecutive ids) are never switched.
//
// Initial guess: "linear" replaces the file's poses by the linear approximation of
// initialization.h (SE(2) orientation-then-position, SE(3) chordal; reweighted against outliers in
// the robust modes; far better than dead reckoning on large loops), "file" keeps them. Planar mode
// always starts from the file's poses.
// Gauge: the graph's FIX nodes are held constant; without any, the node with the lowest id is.
// planar (SE(3) graphs only): every node keeps its initial z and its initial tilt (roll/pitch) and
// is optimized over x, y and yaw only (the 3-DoF base of a ground robot); the 6-D link errors and
// information matrices are used as they are.
// Residuals use Ceres automatic differentiation. Not thread-safe on one graph; no global state.
#ifndef MONITOR_SLAM_POSE_GRAPH_OPTIMIZER_H_
#define MONITOR_SLAM_POSE_GRAPH_OPTIMIZER_H_

#include <string>
#include <vector>

#include "monitor_common/options.h"
#include "monitor_slam/pose_graph.h"

namespace monitor_slam {

struct PoseGraphOptions {
  std::string robust = "switchable";     // "switchable", "cauchy" or "none"
  std::string initial_guess = "linear";  // "linear" (initialization.h) or "file"
  int loop_min_id_gap = 2;               // links with |to - from| >= this are loop closures [ids]
  double switch_prior_sigma = 0.25;  // std of the switch prior [-], > 0; at equilibrium a switch
                                     // is below 0.5 when its link chi2 > 1 / sigma^2 (16 here)
  double switch_accept_threshold = 0.5;  // switches below this reject their link [-], (0, 1)
  double cauchy_scale = 1.0;             // Cauchy kernel scale on the whitened error [-], > 0
  double outlier_chi2 = 0.0;       // chi2 above which a loop link is rejected in "cauchy" mode [-];
                                   // 0 = the 99.9 % chi-square quantile of the link's dimension
  bool reoptimize_inliers = true;  // final plain least squares on the accepted links
  double reinstate_chi2 = 0.0;     // rejected links with chi2 below this at the final solution are
                                   // taken back [-]; 0 = 3 x the 99.9 % quantile (48.8 / 67.4)
  bool planar = false;             // SE(3) graphs: optimize x, y, yaw only
  int max_iterations = 100;        // per Ceres run [-], >= 1
  double function_tolerance = 1e-10;   // Ceres relative cost change to stop [-], > 0
  double gradient_tolerance = 1e-10;   // Ceres [-], > 0
  double parameter_tolerance = 1e-10;  // Ceres [-], > 0
  int num_threads = 1;                 // Ceres threads [-], >= 1

  template <class V>
  void Visit(V& v) {
    v("robust", robust);
    v("initial_guess", initial_guess);
    v("loop_min_id_gap", loop_min_id_gap);
    v("switch_prior_sigma", switch_prior_sigma);
    v("switch_accept_threshold", switch_accept_threshold);
    v("cauchy_scale", cauchy_scale);
    v("outlier_chi2", outlier_chi2);
    v("reoptimize_inliers", reoptimize_inliers);
    v("reinstate_chi2", reinstate_chi2);
    v("planar", planar);
    v("max_iterations", max_iterations);
    v("function_tolerance", function_tolerance);
    v("gradient_tolerance", gradient_tolerance);
    v("parameter_tolerance", parameter_tolerance);
    v("num_threads", num_threads);
  }
  std::string Validate() const;
};

struct OptimizationResult {
  double initial_chi2 = 0.0;           // all links, input poses
  double final_chi2 = 0.0;             // all links (rejected ones included), output poses
  double final_chi2_inliers = 0.0;     // links not rejected
  int iterations = 0;                  // Ceres iterations, all runs
  bool converged = false;              // last Ceres run ended on a tolerance
  std::vector<size_t> rejected_edges;  // indices into the graph's edge list
  std::vector<double> switches;        // per edge, 1 for odometry links / non-switchable modes
  double solve_time_s = 0.0;           // wall time of problem setup and solving [s]
  std::string message;                 // Ceres' termination message of the last run
};

// Optimizes graph's node poses in place. Throws std::invalid_argument on an invalid graph
// (ValidateGraph) or options.
OptimizationResult Optimize(const PoseGraphOptions& options, PoseGraph* graph);
OptimizationResult Optimize(const PoseGraphOptions& options, PoseGraph2* graph);
OptimizationResult Optimize(const PoseGraphOptions& options, PoseGraph3* graph);

}  // namespace monitor_slam

#endif  // MONITOR_SLAM_POSE_GRAPH_OPTIMIZER_H_
