// Pose graphs in the plane (SE(2)) and in space (SE(3)), with the error and chi2 definitions of
// g2o.
//
// A link from node i to node j carries the measured pose of j in the frame of i (Z_ij) and an
// information matrix (inverse covariance) over the error vector. The error of a link is
//   SE(2): e = t2v(Z^-1 * X_i^-1 * X_j) = (dx, dy, dtheta) with dtheta wrapped to (-pi, pi]
//   SE(3): e = (t, q.vec()) of Z^-1 * X_i^-1 * X_j with q normalized to w >= 0 ("MQT" of g2o)
// and its chi2 is e^T * Omega * e. The chi2 of a graph is the sum over all links (the figure g2o
// prints). Node ids are the file's ids (any non-negative integers, not necessarily contiguous).
#ifndef MONITOR_SLAM_POSE_GRAPH_H_
#define MONITOR_SLAM_POSE_GRAPH_H_

#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace monitor_slam {

struct Pose2 {
  double x = 0.0;      // [m]
  double y = 0.0;      // [m]
  double theta = 0.0;  // [rad]
};

struct Pose3 {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();            // [m]
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // unit
};

struct Edge2 {
  int from = 0;
  int to = 0;
  Pose2 measurement;                                          // pose of `to` in the frame of `from`
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();  // over (dx, dy, dtheta)
};

struct Edge3 {
  int from = 0;
  int to = 0;
  Pose3 measurement;
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();  // (t, q.vec)
};

struct PoseGraph2 {
  std::map<int, Pose2> nodes;
  std::vector<Edge2> edges;
  std::set<int> fixed;  // node ids held constant (gauge); empty: the optimizer fixes the first node
};

struct PoseGraph3 {
  std::map<int, Pose3> nodes;
  std::vector<Edge3> edges;
  std::set<int> fixed;
};

// A graph as read from a file: exactly one of the two is in use.
struct PoseGraph {
  bool is_3d = false;
  PoseGraph2 g2;
  PoseGraph3 g3;
  size_t num_nodes() const { return is_3d ? g3.nodes.size() : g2.nodes.size(); }
  size_t num_edges() const { return is_3d ? g3.edges.size() : g2.edges.size(); }
};

double WrapAngle(double a);  // to (-pi, pi]

Eigen::Vector3d EdgeError(const Pose2& xi, const Pose2& xj, const Pose2& z);
Eigen::Matrix<double, 6, 1> EdgeError(const Pose3& xi, const Pose3& xj, const Pose3& z);

// Sum of e^T Omega e over all edges (edges to absent nodes throw std::invalid_argument).
double Chi2(const PoseGraph2& graph);
double Chi2(const PoseGraph3& graph);
double Chi2(const PoseGraph& graph);
// Sum of |e|^2 over all edges, ignoring the information matrices: what MRPT's
// optimize_graph_spa_levmarq reports as "total sqr. err".
double UnweightedSquaredError(const PoseGraph2& graph);
double UnweightedSquaredError(const PoseGraph3& graph);

// Checks ids, finiteness, unit quaternions and symmetric positive-definite information; returns ""
// or a one-line description of the first problem ("edge 12 (3 -> 7): ...").
std::string ValidateGraph(const PoseGraph& graph);

}  // namespace monitor_slam

#endif  // MONITOR_SLAM_POSE_GRAPH_H_
