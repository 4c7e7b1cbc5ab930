#include "monitor_vo/trajectory_metrics.h"

#include <cstdlib>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

namespace monitor_vo {
namespace {

std::string DataDir() {
  const char* env = std::getenv("MONITOR_DATA");
  return env ? env : std::string(MONITOR_REPO_DIR) + "/../shared/data";
}

monitor_common::Trajectory Circle(double dt, double t0, double noise_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_m);
  monitor_common::Trajectory traj;
  for (int i = 0; i < 200; ++i) {
    const double t = t0 + i * dt;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() << std::cos(0.3 * t) + n(rng), std::sin(0.3 * t) + n(rng), 0.1 * t;
    traj.Add(t, T);
  }
  return traj;
}

TEST(TrajectoryMetricsTest, RigidlyMovedCopyHasZeroAte) {
  const monitor_common::Trajectory gt = Circle(0.05, 0.0, 0.0, 1);
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  offset.translation() << 3, -2, 1;
  monitor_common::Trajectory est;
  for (const auto& p : gt.poses()) est.Add(p.t_s + 0.005, offset * p.T_world_body);
  const AteResult ate = ComputeAte(est, gt);
  EXPECT_EQ(ate.pairs, 200);
  EXPECT_LT(ate.rmse_m, 1e-9);
  const RpeResult rpe = ComputeRpe(est, gt);
  EXPECT_LT(rpe.trans_rmse_m, 1e-9);
  EXPECT_LT(rpe.rot_rmse_deg, 1e-5);
}

TEST(TrajectoryMetricsTest, NoiseShowsUpInAte) {
  const monitor_common::Trajectory gt = Circle(0.05, 0.0, 0.0, 1);
  const monitor_common::Trajectory est = Circle(0.05, 0.0, 0.01, 2);
  const AteResult ate = ComputeAte(est, gt);
  EXPECT_GT(ate.rmse_m, 0.008);
  EXPECT_LT(ate.rmse_m, 0.016);
}

TEST(TrajectoryMetricsTest, AssociationIsOneToOneWithinTheWindow) {
  const auto pairs = AssociateStamps({1.0, 1.01, 2.0}, {1.005, 1.5, 2.05}, 0.02);
  ASSERT_EQ(pairs.size(), 1u);  // 1.0 and 1.01 tie for 1.005: one wins; 2.0 is too far
  EXPECT_EQ(pairs[0].second, 0);
}

TEST(TrajectoryMetricsTest, MatchesTumToolsOnFr1Xyz) {
  const std::string dir = DataDir() + "/tum_trajectories";
  if (!std::ifstream(dir + "/freiburg1_xyz-groundtruth.txt")) {
    GTEST_SKIP() << "no " << dir << " (set MONITOR_DATA to the shared data folder)";
  }
  const auto gt = monitor_common::Trajectory::LoadTum(dir + "/freiburg1_xyz-groundtruth.txt");
  const auto est = monitor_common::Trajectory::LoadTum(dir + "/freiburg1_xyz-rgbdslam.txt");
  const AteResult ate = ComputeAte(est, gt);
  EXPECT_EQ(ate.pairs, 786);
  EXPECT_NEAR(ate.rmse_m, 0.013473, 2e-6);
  EXPECT_NEAR(ate.mean_m, 0.012029, 2e-6);
  EXPECT_NEAR(ate.median_m, 0.011176, 2e-6);
  EXPECT_NEAR(ate.max_m, 0.034727, 2e-6);
  const RpeResult rpe = ComputeRpe(est, gt, 1.0);
  EXPECT_EQ(rpe.pairs, 753);
  EXPECT_NEAR(rpe.trans_rmse_m, 0.021217, 2e-6);
  EXPECT_NEAR(rpe.rot_rmse_deg, 0.934480, 2e-5);
}

}  // namespace
}  // namespace monitor_vo
