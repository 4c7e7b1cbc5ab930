#include "monitor_slam/initialization.h"

#include <cmath>
#include <deque>
#include <map>
#include <unordered_map>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace monitor_slam {

namespace {

struct Adjacent {
  int other;
  size_t edge;
  bool forward;  // the edge goes from this node to `other`
};

}  // namespace

bool LinearInitialization(const std::vector<double>& weights, PoseGraph2* graph) {
  auto weight = [&](size_t k) { return weights.empty() ? 1.0 : weights[k]; };
  auto used = [&](size_t k) { return weight(k) > 0.0; };
  std::set<int> fixed = graph->fixed;
  if (fixed.empty()) fixed.insert(graph->nodes.begin()->first);

  std::unordered_map<int, std::vector<Adjacent>> adjacency;
  for (size_t k = 0; k < graph->edges.size(); ++k) {
    if (!used(k)) continue;
    const Edge2& e = graph->edges[k];
    adjacency[e.from].push_back({e.to, k, true});
    adjacency[e.to].push_back({e.from, k, false});
  }
  // Tree orientations: odometry-like links (consecutive ids) first, so that loop closures never
  // decide the 2 pi offsets through the tree.
  std::map<int, double> theta_tree;
  std::deque<int> queue;
  for (int id : fixed) {
    theta_tree[id] = graph->nodes.at(id).theta;
    queue.push_back(id);
  }
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      for (const auto& kv : theta_tree) queue.push_back(kv.first);
    }
    while (!queue.empty()) {
      const int id = queue.front();
      queue.pop_front();
      for (const Adjacent& a : adjacency[id]) {
        if (theta_tree.count(a.other)) continue;
        if (pass == 0 && std::abs(a.other - id) != 1) continue;
        const double z = graph->edges[a.edge].measurement.theta;
        theta_tree[a.other] = theta_tree[id] + (a.forward ? z : -z);
        queue.push_back(a.other);
      }
    }
  }
  // Unknown indices: reached, non-fixed nodes.
  std::map<int, int> index;
  for (const auto& kv : theta_tree) {
    if (!fixed.count(kv.first)) {
      const int next = static_cast<int>(index.size());
      index[kv.first] = next;
    }
  }
  const int n = static_cast<int>(index.size());
  if (n == 0) return true;

  // Orientations.
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  auto idx = [&](int id) {
    const auto it = index.find(id);
    return it == index.end() ? -1 : it->second;
  };
  for (size_t k = 0; k < graph->edges.size(); ++k) {
    if (!used(k)) continue;
    const Edge2& e = graph->edges[k];
    if (!theta_tree.count(e.from) || !theta_tree.count(e.to)) continue;
    const double w = weight(k) * e.information(2, 2);
    const double z =
        e.measurement.theta +
        2 * M_PI *
            std::round((theta_tree[e.to] - theta_tree[e.from] - e.measurement.theta) / (2 * M_PI));
    // Residual theta_to - theta_from - z.
    const int i = idx(e.from), j = idx(e.to);
    double rhs = z;
    if (i < 0) rhs += theta_tree[e.from];
    if (j < 0) rhs -= theta_tree[e.to];
    if (i >= 0) {
      triplets.emplace_back(i, i, w);
      b[i] -= w * rhs;
    }
    if (j >= 0) {
      triplets.emplace_back(j, j, w);
      b[j] += w * rhs;
    }
    if (i >= 0 && j >= 0) {
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::VectorXd theta = solver.solve(b);
  if (solver.info() != Eigen::Success || !theta.allFinite()) return false;
  auto theta_of = [&](int id) {
    const int i = idx(id);
    return i < 0 ? theta_tree[id] : theta[i];
  };

  // Positions: t_to - t_from = R(theta_from) z_t, weighted by the rotated translation information.
  triplets.clear();
  Eigen::VectorXd bt = Eigen::VectorXd::Zero(2 * n);
  for (size_t k = 0; k < graph->edges.size(); ++k) {
    if (!used(k)) continue;
    const Edge2& e = graph->edges[k];
    if (!theta_tree.count(e.from) || !theta_tree.count(e.to)) continue;
    const Eigen::Rotation2Dd R(theta_of(e.from));
    const Eigen::Matrix2d W = R.toRotationMatrix() * e.information.topLeftCorner<2, 2>() *
                              R.toRotationMatrix().transpose();
    Eigen::Vector2d rhs = R * Eigen::Vector2d(e.measurement.x, e.measurement.y);
    const int i = idx(e.from), j = idx(e.to);
    if (i < 0) rhs += Eigen::Vector2d(graph->nodes.at(e.from).x, graph->nodes.at(e.from).y);
    if (j < 0) rhs -= Eigen::Vector2d(graph->nodes.at(e.to).x, graph->nodes.at(e.to).y);
    auto add_block = [&](int r, int c, const Eigen::Matrix2d& m) {
      for (int a = 0; a < 2; ++a) {
        for (int d = 0; d < 2; ++d) triplets.emplace_back(2 * r + a, 2 * c + d, m(a, d));
      }
    };
    if (i >= 0) {
      add_block(i, i, W);
      bt.segment<2>(2 * i) -= W * rhs;
    }
    if (j >= 0) {
      add_block(j, j, W);
      bt.segment<2>(2 * j) += W * rhs;
    }
    if (i >= 0 && j >= 0) {
      add_block(i, j, -W);
      add_block(j, i, -W);
    }
  }
  Eigen::SparseMatrix<double> At(2 * n, 2 * n);
  At.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_t(At);
  if (solver_t.info() != Eigen::Success) return false;
  const Eigen::VectorXd t = solver_t.solve(bt);
  if (solver_t.info() != Eigen::Success || !t.allFinite()) return false;
  for (const auto& [id, i] : index) {
    graph->nodes[id] = Pose2{t[2 * i], t[2 * i + 1], WrapAngle(theta[i])};
  }
  return true;
}

bool RobustLinearInitialization(int loop_min_id_gap, double scale_chi2, int iterations,
                                PoseGraph2* graph) {
  std::vector<double> weights(graph->edges.size(), 1.0);
  PoseGraph2 work = *graph;
  for (int it = 0; it < iterations; ++it) {
    work.nodes = graph->nodes;
    if (!LinearInitialization(weights, &work)) return false;
    for (size_t k = 0; k < work.edges.size(); ++k) {
      const Edge2& e = work.edges[k];
      if (std::abs(e.to - e.from) < loop_min_id_gap) continue;
      const Eigen::Vector3d err =
          EdgeError(work.nodes.at(e.from), work.nodes.at(e.to), e.measurement);
      weights[k] = 1.0 / (1.0 + err.dot(e.information * err) / scale_chi2);
    }
  }
  work.nodes = graph->nodes;
  if (!LinearInitialization(weights, &work)) return false;
  graph->nodes = work.nodes;
  return true;
}

}  // namespace monitor_slam
