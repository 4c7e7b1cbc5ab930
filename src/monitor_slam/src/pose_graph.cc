#include "monitor_slam/pose_graph.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace monitor_slam {

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

Eigen::Vector3d EdgeError(const Pose2& xi, const Pose2& xj, const Pose2& z) {
  const double ci = std::cos(xi.theta), si = std::sin(xi.theta);
  const double dx = xj.x - xi.x, dy = xj.y - xi.y;
  const double lx = ci * dx + si * dy, ly = -si * dx + ci * dy;  // X_i^-1 X_j translation
  const double cz = std::cos(z.theta), sz = std::sin(z.theta);
  const double ex = lx - z.x, ey = ly - z.y;
  return Eigen::Vector3d(cz * ex + sz * ey, -sz * ex + cz * ey,
                         WrapAngle(xj.theta - xi.theta - z.theta));
}

Eigen::Matrix<double, 6, 1> EdgeError(const Pose3& xi, const Pose3& xj, const Pose3& z) {
  const Eigen::Quaterniond qij = xi.q.conjugate() * xj.q;
  const Eigen::Vector3d tij = xi.q.conjugate() * (xj.t - xi.t);
  Eigen::Quaterniond qe = z.q.conjugate() * qij;
  const Eigen::Vector3d te = z.q.conjugate() * (tij - z.t);
  qe.normalize();
  if (qe.w() < 0.0) qe.coeffs() = -qe.coeffs();
  Eigen::Matrix<double, 6, 1> e;
  e << te, qe.vec();
  return e;
}

namespace {

template <class Graph>
const auto& NodeOrThrow(const Graph& graph, int id) {
  const auto it = graph.nodes.find(id);
  if (it == graph.nodes.end()) {
    throw std::invalid_argument("edge to missing node " + std::to_string(id));
  }
  return it->second;
}

template <class Graph>
double SumChi2(const Graph& graph, bool weighted) {
  double sum = 0.0;
  for (const auto& edge : graph.edges) {
    const auto e =
        EdgeError(NodeOrThrow(graph, edge.from), NodeOrThrow(graph, edge.to), edge.measurement);
    sum += weighted ? e.dot(edge.information * e) : e.squaredNorm();
  }
  return sum;
}

template <class Matrix>
std::string CheckInformation(const Matrix& info) {
  if (!info.allFinite()) return "information matrix has a non-finite entry";
  if (!(info - info.transpose()).isZero(1e-9 * (1.0 + info.cwiseAbs().maxCoeff()))) {
    return "information matrix is not symmetric";
  }
  Eigen::LDLT<Matrix> ldlt(info);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      (ldlt.vectorD().array() <= 0.0).any()) {
    return "information matrix is not positive definite";
  }
  return "";
}

}  // namespace

double Chi2(const PoseGraph2& graph) { return SumChi2(graph, true); }
double Chi2(const PoseGraph3& graph) { return SumChi2(graph, true); }
double Chi2(const PoseGraph& graph) { return graph.is_3d ? Chi2(graph.g3) : Chi2(graph.g2); }
double UnweightedSquaredError(const PoseGraph2& graph) { return SumChi2(graph, false); }
double UnweightedSquaredError(const PoseGraph3& graph) { return SumChi2(graph, false); }

namespace {

std::string EdgeName(size_t index, int from, int to) {
  std::ostringstream s;
  s << "edge " << index << " (" << from << " -> " << to << "): ";
  return s.str();
}

template <class Graph, class NodeCheck>
std::string ValidateCommon(const Graph& graph, NodeCheck node_check) {
  if (graph.nodes.empty()) return "empty graph (no nodes)";
  for (const auto& [id, pose] : graph.nodes) {
    const std::string problem = node_check(pose);
    if (!problem.empty()) return "node " + std::to_string(id) + ": " + problem;
  }
  for (int id : graph.fixed) {
    if (!graph.nodes.count(id)) return "FIX of missing node " + std::to_string(id);
  }
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& edge = graph.edges[k];
    const std::string name = EdgeName(k, edge.from, edge.to);
    if (!graph.nodes.count(edge.from)) return name + "missing node " + std::to_string(edge.from);
    if (!graph.nodes.count(edge.to)) return name + "missing node " + std::to_string(edge.to);
    if (edge.from == edge.to) return name + "links a node to itself";
    std::string problem = CheckInformation(edge.information);
    if (!problem.empty()) return name + problem;
  }
  return "";
}

}  // namespace

std::string ValidateGraph(const PoseGraph& graph) {
  if (graph.is_3d) {
    for (size_t k = 0; k < graph.g3.edges.size(); ++k) {
      const auto& m = graph.g3.edges[k].measurement;
      if (!m.t.allFinite() || !m.q.coeffs().allFinite() || std::abs(m.q.norm() - 1.0) > 1e-3) {
        return EdgeName(k, graph.g3.edges[k].from, graph.g3.edges[k].to) +
               "non-finite measurement or non-unit quaternion";
      }
    }
    return ValidateCommon(graph.g3, [](const Pose3& p) -> std::string {
      if (!p.t.allFinite() || !p.q.coeffs().allFinite()) return "non-finite pose";
      if (std::abs(p.q.norm() - 1.0) > 1e-3) return "quaternion is not unit";
      return "";
    });
  }
  for (size_t k = 0; k < graph.g2.edges.size(); ++k) {
    const auto& m = graph.g2.edges[k].measurement;
    if (!std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.theta)) {
      return EdgeName(k, graph.g2.edges[k].from, graph.g2.edges[k].to) + "non-finite measurement";
    }
  }
  return ValidateCommon(graph.g2, [](const Pose2& p) -> std::string {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
      return "non-finite pose";
    }
    return "";
  });
}

}  // namespace monitor_slam
