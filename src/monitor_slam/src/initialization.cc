#include "monitor_slam/initialization.h"

#include <cmath>
#include <deque>
#include <map>
#include <unordered_map>

#include <Eigen/SVD>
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

namespace {

// Solves the normal equations A x = b (A symmetric positive definite), false on failure.
bool SolveSparse(int n, const std::vector<Eigen::Triplet<double>>& triplets,
                 const Eigen::VectorXd& b, Eigen::VectorXd* x) {
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return false;
  *x = solver.solve(b);
  return solver.info() == Eigen::Success && x->allFinite();
}

// Adds w * |x_j - M x_i - c|^2 (blocks of size D; index -1 = known value k_i / k_j) to the normal
// equations.
template <int D>
void AddRelative(int i, int j, const Eigen::Matrix<double, D, D>& M,
                 const Eigen::Matrix<double, D, 1>& c, const Eigen::Matrix<double, D, D>& W,
                 const Eigen::Matrix<double, D, 1>& known_i,
                 const Eigen::Matrix<double, D, 1>& known_j, std::vector<Eigen::Triplet<double>>* t,
                 Eigen::VectorXd* b) {
  // Residual r = x_j - M x_i - c; with a known side moved into c.
  Eigen::Matrix<double, D, 1> rhs = c;
  if (i < 0) rhs += M * known_i;
  if (j < 0) rhs -= known_j;
  auto add = [&](int r, int col, const Eigen::Matrix<double, D, D>& m) {
    for (int a = 0; a < D; ++a) {
      for (int d = 0; d < D; ++d) {
        if (m(a, d) != 0.0) t->emplace_back(D * r + a, D * col + d, m(a, d));
      }
    }
  };
  if (j >= 0) {
    add(j, j, W);
    b->segment<D>(D * j) += W * rhs;
  }
  if (i >= 0) {
    add(i, i, M.transpose() * W * M);
    b->segment<D>(D * i) -= M.transpose() * W * rhs;
  }
  if (i >= 0 && j >= 0) {
    add(j, i, -W * M);
    add(i, j, -M.transpose() * W);
  }
}

Eigen::Matrix<double, 9, 1> Vec(const Eigen::Matrix3d& R) {
  return Eigen::Map<const Eigen::Matrix<double, 9, 1>>(R.data());
}

}  // namespace

bool LinearInitialization(const std::vector<double>& weights, PoseGraph3* graph) {
  auto weight = [&](size_t k) { return weights.empty() ? 1.0 : weights[k]; };
  std::set<int> fixed = graph->fixed;
  if (fixed.empty()) fixed.insert(graph->nodes.begin()->first);
  std::map<int, int> index;
  for (const auto& kv : graph->nodes) {
    if (!fixed.count(kv.first)) {
      const int next = static_cast<int>(index.size());
      index[kv.first] = next;
    }
  }
  const int n = static_cast<int>(index.size());
  if (n == 0) return true;
  auto idx = [&](int id) {
    const auto it = index.find(id);
    return it == index.end() ? -1 : it->second;
  };
  // Rotations: vec(R_j) = (Z^T kron I3) vec(R_i).
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(9 * n);
  std::vector<bool> touched(n, false);
  for (size_t k = 0; k < graph->edges.size(); ++k) {
    const double wk = weight(k);
    if (wk <= 0.0) continue;
    const Edge3& e = graph->edges[k];
    const Eigen::Matrix3d Z = e.measurement.q.toRotationMatrix();
    Eigen::Matrix<double, 9, 9> M = Eigen::Matrix<double, 9, 9>::Zero();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        M.block<3, 3>(3 * c, 3 * r) = Z(r, c) * Eigen::Matrix3d::Identity();
    }
    const double w = wk * e.information.bottomRightCorner<3, 3>().diagonal().mean();
    const Eigen::Matrix<double, 9, 9> W = w * Eigen::Matrix<double, 9, 9>::Identity();
    const int i = idx(e.from), j = idx(e.to);
    if (i >= 0) touched[i] = true;
    if (j >= 0) touched[j] = true;
    AddRelative<9>(i, j, M, Eigen::Matrix<double, 9, 1>::Zero(), W,
                   Vec(graph->nodes.at(e.from).q.toRotationMatrix()),
                   Vec(graph->nodes.at(e.to).q.toRotationMatrix()), &triplets, &b);
  }
  // Nodes without links keep their rotation (a weak prior keeps the system regular).
  for (const auto& [id, i] : index) {
    const double prior = touched[i] ? 1e-9 : 1.0;
    for (int a = 0; a < 9; ++a) triplets.emplace_back(9 * i + a, 9 * i + a, prior);
    b.segment<9>(9 * i) += prior * Vec(graph->nodes.at(id).q.toRotationMatrix());
  }
  Eigen::VectorXd r;
  if (!SolveSparse(9 * n, triplets, b, &r)) return false;
  std::map<int, Eigen::Matrix3d> R;
  for (const auto& [id, i] : index) {
    const Eigen::Matrix3d A = Eigen::Map<const Eigen::Matrix3d>(r.data() + 9 * i);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    R[id] = svd.matrixU() * D * svd.matrixV().transpose();
  }
  auto rotation_of = [&](int id) {
    const auto it = R.find(id);
    return it == R.end() ? graph->nodes.at(id).q.toRotationMatrix() : it->second;
  };
  // Translations: t_j - t_i = R_i z_t, weight R_i Omega_tt R_i^T.
  triplets.clear();
  b = Eigen::VectorXd::Zero(3 * n);
  for (size_t k = 0; k < graph->edges.size(); ++k) {
    const double wk = weight(k);
    if (wk <= 0.0) continue;
    const Edge3& e = graph->edges[k];
    const Eigen::Matrix3d Ri = rotation_of(e.from);
    const Eigen::Matrix3d W = wk * Ri * e.information.topLeftCorner<3, 3>() * Ri.transpose();
    AddRelative<3>(idx(e.from), idx(e.to), Eigen::Matrix3d::Identity(), Ri * e.measurement.t, W,
                   graph->nodes.at(e.from).t, graph->nodes.at(e.to).t, &triplets, &b);
  }
  for (const auto& [id, i] : index) {
    const double prior = touched[i] ? 1e-9 : 1.0;
    for (int a = 0; a < 3; ++a) triplets.emplace_back(3 * i + a, 3 * i + a, prior);
    b.segment<3>(3 * i) += prior * graph->nodes.at(id).t;
  }
  Eigen::VectorXd t;
  if (!SolveSparse(3 * n, triplets, b, &t)) return false;
  for (const auto& [id, i] : index) {
    graph->nodes[id].t = t.segment<3>(3 * i);
    graph->nodes[id].q = Eigen::Quaterniond(R[id]).normalized();
  }
  return true;
}

bool RobustLinearInitialization(int loop_min_id_gap, double scale_chi2, int iterations,
                                PoseGraph3* graph) {
  std::vector<double> weights(graph->edges.size(), 1.0);
  PoseGraph3 work = *graph;
  for (int it = 0; it < iterations; ++it) {
    work.nodes = graph->nodes;
    if (!LinearInitialization(weights, &work)) return false;
    for (size_t k = 0; k < work.edges.size(); ++k) {
      const Edge3& e = work.edges[k];
      if (std::abs(e.to - e.from) < loop_min_id_gap) continue;
      const auto err = EdgeError(work.nodes.at(e.from), work.nodes.at(e.to), e.measurement);
      weights[k] = 1.0 / (1.0 + err.dot(e.information * err) / scale_chi2);
    }
  }
  work.nodes = graph->nodes;
  if (!LinearInitialization(weights, &work)) return false;
  graph->nodes = work.nodes;
  return true;
}

}  // namespace monitor_slam
