#include "monitor_slam/pose_graph_optimizer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include "monitor_slam/initialization.h"

namespace monitor_slam {

std::string PoseGraphOptions::Validate() const {
  return monitor_common::Check()
      .OneOf("robust", robust, {"switchable", "cauchy", "none"})
      .OneOf("initial_guess", initial_guess, {"linear", "file"})
      .That(loop_min_id_gap >= 1, "loop_min_id_gap", "must be >= 1")
      .Positive("switch_prior_sigma", switch_prior_sigma)
      .That(switch_accept_threshold > 0.0 && switch_accept_threshold < 1.0,
            "switch_accept_threshold", "must be in (0, 1)")
      .Positive("cauchy_scale", cauchy_scale)
      .NonNegative("outlier_chi2", outlier_chi2)
      .NonNegative("reinstate_chi2", reinstate_chi2)
      .That(max_iterations >= 1, "max_iterations", "must be >= 1")
      .Positive("function_tolerance", function_tolerance)
      .Positive("gradient_tolerance", gradient_tolerance)
      .Positive("parameter_tolerance", parameter_tolerance)
      .That(num_threads >= 1, "num_threads", "must be >= 1")
      .error();
}

namespace {

// Upper-triangular square root U of the information (U^T U = Omega): residual = U * e.
template <int N>
Eigen::Matrix<double, N, N> SqrtInformation(const Eigen::Matrix<double, N, N>& info) {
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(info);
  return llt.matrixU();
}

template <typename T>
T WrapAngleT(const T& a) {
  const T two_pi(2.0 * M_PI);
  return a - two_pi * ceres::floor((a + T(M_PI)) / two_pi);
}

// SE(2) link error, whitened; an optional switch scales it.
struct Se2Residual {
  Se2Residual(const Pose2& z, const Eigen::Matrix3d& sqrt_info) : z_(z), sqrt_info_(sqrt_info) {}

  template <typename T>
  bool Error(const T* xi, const T* xj, T* e) const {
    const T ci = ceres::cos(xi[2]), si = ceres::sin(xi[2]);
    const T dx = xj[0] - xi[0], dy = xj[1] - xi[1];
    const T lx = ci * dx + si * dy - T(z_.x);
    const T ly = -si * dx + ci * dy - T(z_.y);
    const T cz(std::cos(z_.theta)), sz(std::sin(z_.theta));
    e[0] = cz * lx + sz * ly;
    e[1] = -sz * lx + cz * ly;
    e[2] = WrapAngleT(xj[2] - xi[2] - T(z_.theta));
    return true;
  }
  template <typename T>
  void Whiten(const T* e, T scale, T* r) const {
    for (int a = 0; a < 3; ++a) {
      r[a] = T(0);
      for (int b = a; b < 3; ++b) r[a] += T(sqrt_info_(a, b)) * e[b];
      r[a] *= scale;
    }
  }

  Pose2 z_;
  Eigen::Matrix3d sqrt_info_;
};

struct Se2Cost : Se2Residual {
  using Se2Residual::Se2Residual;
  template <typename T>
  bool operator()(const T* xi, const T* xj, T* r) const {
    T e[3];
    Error(xi, xj, e);
    Whiten(e, T(1), r);
    return true;
  }
};

struct Se2SwitchedCost : Se2Residual {
  using Se2Residual::Se2Residual;
  template <typename T>
  bool operator()(const T* xi, const T* xj, const T* s, T* r) const {
    T e[3];
    Error(xi, xj, e);
    Whiten(e, s[0], r);
    return true;
  }
};

// SE(3) link error (t, q.vec of Z^-1 Xi^-1 Xj), from poses given as (t, q) arrays.
template <typename T>
void Se3Error(const Pose3& z, const T* ti, const T* qi_xyzw, const T* tj, const T* qj_xyzw, T* e) {
  const Eigen::Map<const Eigen::Quaternion<T>> qi(qi_xyzw), qj(qj_xyzw);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pi(ti), pj(tj);
  const Eigen::Quaternion<T> qi_inv = qi.conjugate();
  const Eigen::Matrix<T, 3, 1> tij = qi_inv * (pj - pi);
  const Eigen::Quaternion<T> zq_inv = z.q.conjugate().cast<T>();
  Eigen::Quaternion<T> qe = zq_inv * (qi_inv * qj);
  const Eigen::Matrix<T, 3, 1> te = zq_inv * (tij - z.t.cast<T>());
  T sign = qe.w() < T(0) ? T(-1) : T(1);
  const T n = qe.norm();
  e[0] = te[0];
  e[1] = te[1];
  e[2] = te[2];
  e[3] = sign * qe.x() / n;
  e[4] = sign * qe.y() / n;
  e[5] = sign * qe.z() / n;
}

template <typename T>
void Whiten6(const Eigen::Matrix<double, 6, 6>& sqrt_info, const T* e, T scale, T* r) {
  for (int a = 0; a < 6; ++a) {
    r[a] = T(0);
    for (int b = a; b < 6; ++b) r[a] += T(sqrt_info(a, b)) * e[b];
    r[a] *= scale;
  }
}

struct Se3Cost {
  Pose3 z;
  Eigen::Matrix<double, 6, 6> sqrt_info;
  template <typename T>
  bool operator()(const T* ti, const T* qi, const T* tj, const T* qj, T* r) const {
    T e[6];
    Se3Error(z, ti, qi, tj, qj, e);
    Whiten6(sqrt_info, e, T(1), r);
    return true;
  }
};

struct Se3SwitchedCost {
  Pose3 z;
  Eigen::Matrix<double, 6, 6> sqrt_info;
  template <typename T>
  bool operator()(const T* ti, const T* qi, const T* tj, const T* qj, const T* s, T* r) const {
    T e[6];
    Se3Error(z, ti, qi, tj, qj, e);
    Whiten6(sqrt_info, e, s[0], r);
    return true;
  }
};

// Planar node: (x, y, yaw) with constant z and tilt, pose = (x, y, z0), Rz(yaw) * tilt0.
struct PlanarNode {
  double z0 = 0.0;
  Eigen::Quaterniond tilt0 = Eigen::Quaterniond::Identity();
};

template <typename T>
void PlanarToPose(const PlanarNode& node, const T* p, T* t, T* q_xyzw) {
  t[0] = p[0];
  t[1] = p[1];
  t[2] = T(node.z0);
  const Eigen::Quaternion<T> rz(ceres::cos(p[2] / T(2)), T(0), T(0), ceres::sin(p[2] / T(2)));
  const Eigen::Quaternion<T> q = rz * node.tilt0.cast<T>();
  q_xyzw[0] = q.x();
  q_xyzw[1] = q.y();
  q_xyzw[2] = q.z();
  q_xyzw[3] = q.w();
}

struct PlanarCost {
  Pose3 z;
  Eigen::Matrix<double, 6, 6> sqrt_info;
  PlanarNode ni, nj;
  template <typename T>
  bool Residual(const T* pi, const T* pj, T scale, T* r) const {
    T ti[3], qi[4], tj[3], qj[4], e[6];
    PlanarToPose(ni, pi, ti, qi);
    PlanarToPose(nj, pj, tj, qj);
    Se3Error(z, ti, qi, tj, qj, e);
    Whiten6(sqrt_info, e, scale, r);
    return true;
  }
  template <typename T>
  bool operator()(const T* pi, const T* pj, T* r) const {
    return Residual(pi, pj, T(1), r);
  }
};

struct PlanarSwitchedCost : PlanarCost {
  template <typename T>
  bool operator()(const T* pi, const T* pj, const T* s, T* r) const {
    return Residual(pi, pj, s[0], r);
  }
};

struct SwitchPrior {
  double inv_sigma;
  template <typename T>
  bool operator()(const T* s, T* r) const {
    r[0] = (T(1) - s[0]) * T(inv_sigma);
    return true;
  }
};

double DefaultOutlierChi2(int dim) { return dim == 3 ? 16.266 : 22.458; }  // 99.9 % quantiles

ceres::Solver::Options SolverOptions(const PoseGraphOptions& o) {
  ceres::Solver::Options s;
  s.minimizer_type = ceres::TRUST_REGION;
  s.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  s.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  s.max_num_iterations = o.max_iterations;
  s.function_tolerance = o.function_tolerance;
  s.gradient_tolerance = o.gradient_tolerance;
  s.parameter_tolerance = o.parameter_tolerance;
  s.num_threads = o.num_threads;
  s.logging_type = ceres::SILENT;
  return s;
}

enum class Stage { kRobust, kPlain };

bool IsLoop(const PoseGraphOptions& o, int from, int to) {
  return std::abs(static_cast<long>(to) - static_cast<long>(from)) >= o.loop_min_id_gap;
}

void Accumulate(const ceres::Solver::Summary& summary, OptimizationResult* result) {
  result->iterations += static_cast<int>(summary.iterations.size());
  result->converged = summary.termination_type == ceres::CONVERGENCE;
  result->message = summary.message;
}

// Shared driver: `add_edge(problem, k, stage, switch_ptr)` adds the residual of edge k (with the
// switch when switch_ptr is set, else with the loss given), `edge_chi2(k)` evaluates it.
template <class AddEdge, class EdgeChi2>
void RunStages(const PoseGraphOptions& o, const std::vector<std::pair<int, int>>& links, int dim,
               const std::function<void(ceres::Problem*)>& add_nodes, AddEdge add_edge,
               EdgeChi2 edge_chi2, OptimizationResult* result) {
  const size_t n = links.size();
  result->switches.assign(n, 1.0);
  std::vector<bool> rejected(n, false);
  const ceres::Solver::Options solver_options = SolverOptions(o);
  const bool robust = o.robust != "none";
  auto solve_robust = [&](bool switched) {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    add_nodes(&problem);
    for (size_t k = 0; k < n; ++k) {
      const bool loop = IsLoop(o, links[k].first, links[k].second);
      if (loop && switched) {
        double* s = &result->switches[k];
        add_edge(&problem, k, nullptr, s);
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SwitchPrior, 1, 1>(
                                     new SwitchPrior{1.0 / o.switch_prior_sigma}),
                                 nullptr, s);
        problem.SetParameterLowerBound(s, 0, 0.0);
        problem.SetParameterUpperBound(s, 0, 1.0);
      } else if (loop) {
        add_edge(&problem, k, new ceres::CauchyLoss(o.cauchy_scale), nullptr);
      } else {
        add_edge(&problem, k, nullptr, nullptr);
      }
    }
    // The robust stages only have to decide inliers: looser tolerances than the final stage.
    ceres::Solver::Options stage_options = solver_options;
    stage_options.function_tolerance = std::max(1e-6, o.function_tolerance);
    stage_options.gradient_tolerance = std::max(1e-6, o.gradient_tolerance);
    stage_options.parameter_tolerance = std::max(1e-6, o.parameter_tolerance);
    ceres::Solver::Summary summary;
    ceres::Solve(stage_options, &problem, &summary);
    Accumulate(summary, result);
  };
  if (robust) {
    // The Cauchy stage brings a poor initial guess (odometry) near the solution, where switches
    // decide well; started from odometry alone, switches tend to turn every loop closure off.
    solve_robust(false);
    const double gate = o.outlier_chi2 > 0.0 ? o.outlier_chi2 : DefaultOutlierChi2(dim);
    if (o.robust == "switchable") solve_robust(true);
    for (size_t k = 0; k < n; ++k) {
      if (!IsLoop(o, links[k].first, links[k].second)) continue;
      rejected[k] = o.robust == "switchable" ? result->switches[k] < o.switch_accept_threshold
                                             : edge_chi2(k) > gate;
      if (rejected[k]) result->rejected_edges.push_back(k);
    }
  }
  auto solve_plain = [&]() {
    ceres::Problem problem;
    add_nodes(&problem);
    for (size_t k = 0; k < n; ++k) {
      if (!rejected[k]) add_edge(&problem, k, nullptr, nullptr);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    Accumulate(summary, result);
  };
  if (!robust || o.reoptimize_inliers) solve_plain();
  if (robust && o.reoptimize_inliers) {
    // A rejected link that agrees with the solution of the accepted ones (chi2 below
    // reinstate_chi2) was a borderline true loop closure: take it back. False links disagree by
    // orders of magnitude.
    const double reinstate =
        o.reinstate_chi2 > 0.0 ? o.reinstate_chi2 : 3.0 * DefaultOutlierChi2(dim);
    for (int round = 0; round < 3; ++round) {
      bool changed = false;
      for (size_t k = 0; k < n; ++k) {
        if (rejected[k] && edge_chi2(k) < reinstate) {
          rejected[k] = false;
          changed = true;
        }
      }
      if (!changed) break;
      solve_plain();
    }
    result->rejected_edges.clear();
    for (size_t k = 0; k < n; ++k) {
      if (rejected[k]) result->rejected_edges.push_back(k);
    }
  }
  result->final_chi2 = 0.0;
  result->final_chi2_inliers = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double c = edge_chi2(k);
    result->final_chi2 += c;
    if (!rejected[k]) result->final_chi2_inliers += c;
  }
}

template <class Graph>
int GaugeNode(const Graph& graph) {
  return graph.nodes.begin()->first;
}

template <class Graph>
std::set<int> ConnectedNodes(const Graph& graph) {
  std::set<int> ids;
  for (const auto& e : graph.edges) {
    ids.insert(e.from);
    ids.insert(e.to);
  }
  return ids;
}

void CheckInputs(const PoseGraphOptions& options, const PoseGraph& wrapped) {
  const std::string options_error = options.Validate();
  if (!options_error.empty()) throw std::invalid_argument("options: " + options_error);
  const std::string graph_error = ValidateGraph(wrapped);
  if (!graph_error.empty()) throw std::invalid_argument(graph_error);
}

}  // namespace

OptimizationResult Optimize(const PoseGraphOptions& options, PoseGraph2* graph) {
  PoseGraph wrapped;
  wrapped.g2 = *graph;
  CheckInputs(options, wrapped);
  const auto start = std::chrono::steady_clock::now();
  OptimizationResult result;
  result.initial_chi2 = Chi2(*graph);
  std::map<int, std::array<double, 3>> x;
  {
    PoseGraph2 start_graph = *graph;
    if (options.initial_guess == "linear") {
      if (options.robust == "none") {
        LinearInitialization({}, &start_graph);
      } else {
        RobustLinearInitialization(options.loop_min_id_gap, DefaultOutlierChi2(3), 10,
                                   &start_graph);
      }
    }
    for (const auto& [id, p] : start_graph.nodes) x[id] = {p.x, p.y, p.theta};
  }
  std::set<int> fixed = graph->fixed;
  if (fixed.empty()) fixed.insert(GaugeNode(*graph));
  const std::set<int> connected = ConnectedNodes(*graph);
  std::vector<std::pair<int, int>> links;
  std::vector<Eigen::Matrix3d> sqrt_info;
  for (const auto& e : graph->edges) {
    links.emplace_back(e.from, e.to);
    sqrt_info.push_back(SqrtInformation<3>(e.information));
  }
  auto add_nodes = [&](ceres::Problem* problem) {
    for (int id : connected) {
      problem->AddParameterBlock(x[id].data(), 3);
      if (fixed.count(id)) problem->SetParameterBlockConstant(x[id].data());
    }
  };
  auto add_edge = [&](ceres::Problem* problem, size_t k, ceres::LossFunction* loss, double* s) {
    const Edge2& e = graph->edges[k];
    double* xi = x[e.from].data();
    double* xj = x[e.to].data();
    if (s) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<Se2SwitchedCost, 3, 3, 3, 1>(
                                    new Se2SwitchedCost(e.measurement, sqrt_info[k])),
                                nullptr, xi, xj, s);
    } else {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<Se2Cost, 3, 3, 3>(
                                    new Se2Cost(e.measurement, sqrt_info[k])),
                                loss, xi, xj);
    }
  };
  auto edge_chi2 = [&](size_t k) {
    const Edge2& e = graph->edges[k];
    const auto& a = x[e.from];
    const auto& b = x[e.to];
    const Eigen::Vector3d err =
        EdgeError(Pose2{a[0], a[1], a[2]}, Pose2{b[0], b[1], b[2]}, e.measurement);
    return err.dot(e.information * err);
  };
  RunStages(options, links, 3, add_nodes, add_edge, edge_chi2, &result);
  for (auto& [id, p] : graph->nodes) {
    p = Pose2{x[id][0], x[id][1], WrapAngle(x[id][2])};
  }
  // Once the outliers are known, a fresh linear start on the accepted links can reach a better
  // optimum than the robust solution (slow, ill-conditioned graphs): keep the better of the two.
  if (options.robust != "none" && options.reoptimize_inliers && options.initial_guess == "linear" &&
      !result.rejected_edges.empty()) {
    PoseGraph2 inliers = *graph;
    inliers.edges.clear();
    std::set<size_t> rejected(result.rejected_edges.begin(), result.rejected_edges.end());
    for (size_t k = 0; k < graph->edges.size(); ++k) {
      if (!rejected.count(k)) inliers.edges.push_back(graph->edges[k]);
    }
    PoseGraphOptions plain = options;
    plain.robust = "none";
    const OptimizationResult again = Optimize(plain, &inliers);
    result.iterations += again.iterations;
    if (again.final_chi2 < result.final_chi2_inliers) {
      graph->nodes = inliers.nodes;
      result.final_chi2_inliers = again.final_chi2;
      result.final_chi2 = Chi2(*graph);
      result.converged = again.converged;
      result.message = again.message;
    }
  }
  result.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

OptimizationResult Optimize(const PoseGraphOptions& options, PoseGraph3* graph) {
  PoseGraph wrapped;
  wrapped.is_3d = true;
  wrapped.g3 = *graph;
  CheckInputs(options, wrapped);
  const auto start = std::chrono::steady_clock::now();
  OptimizationResult result;
  result.initial_chi2 = Chi2(*graph);
  std::set<int> fixed = graph->fixed;
  if (fixed.empty()) fixed.insert(GaugeNode(*graph));
  const std::set<int> connected = ConnectedNodes(*graph);
  std::vector<std::pair<int, int>> links;
  std::vector<Eigen::Matrix<double, 6, 6>> sqrt_info;
  for (const auto& e : graph->edges) {
    links.emplace_back(e.from, e.to);
    sqrt_info.push_back(SqrtInformation<6>(e.information));
  }
  // Full 6-DoF state (t, q as x y z w) and, in planar mode, (x, y, yaw) with the constant parts.
  std::map<int, std::array<double, 7>> x;
  std::map<int, std::array<double, 3>> planar;
  std::map<int, PlanarNode> planar_const;
  PoseGraph3 start_graph = *graph;
  if (options.initial_guess == "linear" && !options.planar) {
    if (options.robust == "none") {
      LinearInitialization({}, &start_graph);
    } else {
      RobustLinearInitialization(options.loop_min_id_gap, DefaultOutlierChi2(6), 10, &start_graph);
    }
  }
  for (const auto& [id, p] : start_graph.nodes) {
    x[id] = {p.t.x(), p.t.y(), p.t.z(), p.q.x(), p.q.y(), p.q.z(), p.q.w()};
    const Eigen::Matrix3d R = p.q.toRotationMatrix();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    planar[id] = {p.t.x(), p.t.y(), yaw};
    PlanarNode node;
    node.z0 = p.t.z();
    node.tilt0 = (Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) * p.q).normalized();
    planar_const[id] = node;
  }
  auto sync_planar = [&]() {
    for (auto& [id, p] : planar) {
      double t[3], q[4];
      PlanarToPose(planar_const[id], p.data(), t, q);
      x[id] = {t[0], t[1], t[2], q[0], q[1], q[2], q[3]};
    }
  };
  auto add_nodes = [&](ceres::Problem* problem) {
    for (int id : connected) {
      if (options.planar) {
        problem->AddParameterBlock(planar[id].data(), 3);
        if (fixed.count(id)) problem->SetParameterBlockConstant(planar[id].data());
      } else {
        problem->AddParameterBlock(x[id].data(), 3);
        problem->AddParameterBlock(x[id].data() + 3, 4, new ceres::EigenQuaternionManifold);
        if (fixed.count(id)) {
          problem->SetParameterBlockConstant(x[id].data());
          problem->SetParameterBlockConstant(x[id].data() + 3);
        }
      }
    }
  };
  auto add_edge = [&](ceres::Problem* problem, size_t k, ceres::LossFunction* loss, double* s) {
    const Edge3& e = graph->edges[k];
    if (options.planar) {
      PlanarCost c{e.measurement, sqrt_info[k], planar_const[e.from], planar_const[e.to]};
      double* pi = planar[e.from].data();
      double* pj = planar[e.to].data();
      if (s) {
        PlanarSwitchedCost sc;
        static_cast<PlanarCost&>(sc) = c;
        problem->AddResidualBlock(new ceres::AutoDiffCostFunction<PlanarSwitchedCost, 6, 3, 3, 1>(
                                      new PlanarSwitchedCost(sc)),
                                  nullptr, pi, pj, s);
      } else {
        problem->AddResidualBlock(
            new ceres::AutoDiffCostFunction<PlanarCost, 6, 3, 3>(new PlanarCost(c)), loss, pi, pj);
      }
      return;
    }
    double* ti = x[e.from].data();
    double* tj = x[e.to].data();
    if (s) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<Se3SwitchedCost, 6, 3, 4, 3, 4, 1>(
                                    new Se3SwitchedCost{e.measurement, sqrt_info[k]}),
                                nullptr, ti, ti + 3, tj, tj + 3, s);
    } else {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<Se3Cost, 6, 3, 4, 3, 4>(
                                    new Se3Cost{e.measurement, sqrt_info[k]}),
                                loss, ti, ti + 3, tj, tj + 3);
    }
  };
  auto to_pose = [&](int id) {
    std::array<double, 7> a = x[id];
    if (options.planar) PlanarToPose(planar_const[id], planar[id].data(), a.data(), a.data() + 3);
    Pose3 p;
    p.t = Eigen::Vector3d(a[0], a[1], a[2]);
    p.q = Eigen::Quaterniond(a[6], a[3], a[4], a[5]).normalized();
    return p;
  };
  auto edge_chi2 = [&](size_t k) {
    const Edge3& e = graph->edges[k];
    const Eigen::Matrix<double, 6, 1> err =
        EdgeError(to_pose(e.from), to_pose(e.to), e.measurement);
    return err.dot(e.information * err);
  };
  RunStages(options, links, 6, add_nodes, add_edge, edge_chi2, &result);
  if (options.planar) sync_planar();
  for (auto& [id, p] : graph->nodes) {
    const auto& a = x[id];
    p.t = Eigen::Vector3d(a[0], a[1], a[2]);
    p.q = Eigen::Quaterniond(a[6], a[3], a[4], a[5]).normalized();
  }
  result.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

OptimizationResult Optimize(const PoseGraphOptions& options, PoseGraph* graph) {
  return graph->is_3d ? Optimize(options, &graph->g3) : Optimize(options, &graph->g2);
}

}  // namespace monitor_slam
