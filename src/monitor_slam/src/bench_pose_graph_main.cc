// bench_pose_graph GRAPH [--false-links N] [--seed S]
// Optimizes GRAPH with this package's optimizer and with MRPT's sparse Levenberg-Marquardt
// (mrpt::graphslam::optimize_graph_spa_levmarq, the optimizer of `graph-slam --levmarq`) in the
// same process, from the same initial guess, and prints for each: the chi2 of the result under one
// definition (sum of e^T Omega e, g2o's; see pose_graph.h), MRPT's own figure (sum of |e|^2), and
// the wall time. With --false-links N, N random false loop closures (information of the median
// loop closure of the file) are added first, and the chi2 is also reported over the true links
// only, with the position RMSE against the optimum of the clean graph.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>

#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/graphslam/levmarq.h>

#include "monitor_slam/graph_io.h"
#include "monitor_slam/pose_graph_optimizer.h"

namespace {

using monitor_slam::PoseGraph2;

mrpt::graphs::CNetworkOfPoses2DInf ToMrpt(const PoseGraph2& g) {
  mrpt::graphs::CNetworkOfPoses2DInf m;
  for (const auto& [id, p] : g.nodes) m.nodes[id] = mrpt::poses::CPose2D(p.x, p.y, p.theta);
  for (const auto& e : g.edges) {
    mrpt::poses::CPosePDFGaussianInf c;
    c.mean = mrpt::poses::CPose2D(e.measurement.x, e.measurement.y, e.measurement.theta);
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) c.cov_inv(r, k) = e.information(r, k);
    }
    m.insertEdge(e.from, e.to, c);
  }
  m.root = g.fixed.empty() ? g.nodes.begin()->first : *g.fixed.begin();
  return m;
}

PoseGraph2 FromMrptNodes(const mrpt::graphs::CNetworkOfPoses2DInf& m, PoseGraph2 g) {
  for (auto& [id, p] : g.nodes) {
    const auto& q = m.nodes.at(id);
    p = monitor_slam::Pose2{q.x(), q.y(), q.phi()};
  }
  return g;
}

double PositionRmse(const PoseGraph2& a, const PoseGraph2& b) {
  double s = 0.0;
  for (const auto& [id, p] : a.nodes) {
    const auto& q = b.nodes.at(id);
    s += (p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y);
  }
  return std::sqrt(s / a.nodes.size());
}

PoseGraph2 TrueLinksOnly(PoseGraph2 g, size_t n_true) {
  g.edges.resize(n_true);
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_pose_graph GRAPH [--false-links N] [--seed S]\n";
    return 2;
  }
  const std::string path = argv[1];
  int false_links = 0;
  unsigned seed = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--false-links") {
      false_links = std::stoi(argv[i + 1]);
    } else if (arg == "--seed") {
      seed = static_cast<unsigned>(std::stoul(argv[i + 1]));
    } else {
      std::cerr << "bench_pose_graph: unknown argument " << arg << "\n";
      return 2;
    }
  }
  try {
    monitor_slam::PoseGraph file = monitor_slam::ReadPoseGraph(path);
    if (file.is_3d) throw std::runtime_error("the MRPT comparison is implemented for SE(2) graphs");
    PoseGraph2 input = file.g2;
    const size_t n_true = input.edges.size();
    monitor_slam::PoseGraphOptions options;

    // Reference: the clean graph's optimum by plain least squares.
    PoseGraph2 clean = input;
    monitor_slam::PoseGraphOptions plain = options;
    plain.robust = "none";
    monitor_slam::Optimize(plain, &clean);

    if (false_links > 0) {
      std::vector<Eigen::Matrix3d> loop_infos;
      for (const auto& e : input.edges) {
        if (std::abs(e.to - e.from) >= options.loop_min_id_gap) loop_infos.push_back(e.information);
      }
      if (loop_infos.empty()) loop_infos.push_back(input.edges.front().information);
      std::sort(loop_infos.begin(), loop_infos.end(),
                [](const auto& a, const auto& b) { return a.trace() < b.trace(); });
      const Eigen::Matrix3d info = loop_infos[loop_infos.size() / 2];
      std::mt19937 rng(seed);
      std::vector<int> ids;
      for (const auto& kv : input.nodes) ids.push_back(kv.first);
      std::uniform_int_distribution<size_t> pick(0, ids.size() - 1);
      std::uniform_real_distribution<double> small(-0.5, 0.5);
      for (int k = 0; k < false_links;) {
        const int a = ids[pick(rng)], b = ids[pick(rng)];
        if (std::abs(a - b) < 10) continue;
        monitor_slam::Edge2 e;
        e.from = std::min(a, b);
        e.to = std::max(a, b);
        e.measurement = monitor_slam::Pose2{small(rng), small(rng), small(rng)};  // "same place"
        e.information = info;
        input.edges.push_back(e);
        ++k;
      }
    }

    auto report = [&](const char* name, const PoseGraph2& result, double seconds) {
      std::printf("%-34s chi2 %14.6f  sum|e|^2 %12.6f  time %8.1f ms", name,
                  monitor_slam::Chi2(result), monitor_slam::UnweightedSquaredError(result),
                  1e3 * seconds);
      if (false_links > 0) {
        std::printf("  chi2(true links) %12.6f  pos RMSE vs clean %.4f m",
                    monitor_slam::Chi2(TrueLinksOnly(result, n_true)), PositionRmse(result, clean));
      }
      std::printf("\n");
    };

    std::printf("graph %s: %zu nodes, %zu edges (%d injected false loop closures)\n", path.c_str(),
                input.nodes.size(), input.edges.size(), false_links);
    report("initial", input, 0.0);

    double ours_s = 0.0;
    for (const std::string robust : {"switchable", "cauchy", "none"}) {
      PoseGraph2 g = input;
      monitor_slam::PoseGraphOptions o = options;
      o.robust = robust;
      const auto t0 = std::chrono::steady_clock::now();
      const auto result = monitor_slam::Optimize(o, &g);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (robust == "switchable") ours_s = s;
      size_t rejected_false = 0;
      for (size_t k : result.rejected_edges) rejected_false += k >= n_true;
      const std::string name = "ceres " + robust + " (rej " +
                               std::to_string(result.rejected_edges.size() - rejected_false) +
                               " true/" + std::to_string(rejected_false) + " false)";
      report(name.c_str(), g, s);
    }

    double mrpt_s = 0.0, mrpt_dijkstra_s = 0.0;
    for (const bool dijkstra : {false, true}) {
      mrpt::graphs::CNetworkOfPoses2DInf m = ToMrpt(input);
      mrpt::graphslam::TResultInfoSpaLevMarq info;
      mrpt::containers::yaml params = mrpt::containers::yaml::Map();
      params["max_iterations"] = 100;
      const auto t0 = std::chrono::steady_clock::now();
      if (dijkstra) m.dijkstra_nodes_estimate();
      mrpt::graphslam::optimize_graph_spa_levmarq(m, info, nullptr, params);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      (dijkstra ? mrpt_dijkstra_s : mrpt_s) = s;
      report(dijkstra ? "mrpt levmarq (dijkstra init)" : "mrpt levmarq", FromMrptNodes(m, input),
             s);
      std::printf("%-34s MRPT's own final_total_sq_error %.6f after %zu iterations\n", "",
                  info.final_total_sq_error, info.num_iters);
    }
    std::printf(
        "time ratio ceres (switchable, the default) / mrpt levmarq: %.2f (file start), %.2f "
        "(dijkstra start)\n",
        ours_s / mrpt_s, ours_s / mrpt_dijkstra_s);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_pose_graph: " << e.what() << "\n";
    return 1;
  }
}
