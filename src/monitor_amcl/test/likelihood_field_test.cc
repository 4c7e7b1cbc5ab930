#include "monitor_amcl/likelihood_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.h"

namespace monitor_amcl {
namespace {

TEST(LikelihoodFieldTest, MatchesBruteForceNearestObstacle) {
  std::mt19937 rng(7);
  monitor_map::OccupancyGrid g(37, 23, 0.1, 0.0, 0.0, 0);
  std::uniform_int_distribution<int> ux(0, g.width - 1), uy(0, g.height - 1);
  for (int k = 0; k < 25; ++k) g.At(ux(rng), uy(rng)) = 100;
  g.At(3, 3) = 70;  // occupied (>= 65)
  g.At(4, 4) = 50;  // not occupied
  const double cap = 1.5;
  const std::vector<float> d = DistanceMap(g, 65, cap);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      double best = 1e9;
      for (int yy = 0; yy < g.height; ++yy) {
        for (int xx = 0; xx < g.width; ++xx) {
          if (g.At(xx, yy) >= 65) best = std::min(best, std::hypot(xx - x, yy - y) * 0.1);
        }
      }
      EXPECT_NEAR(d[y * g.width + x], std::min(best, cap), 1e-5) << x << "," << y;
    }
  }
}

TEST(LikelihoodFieldTest, NoObstacleGivesCutOff) {
  monitor_map::OccupancyGrid g(5, 4, 0.5, 0.0, 0.0, 0);
  for (float v : DistanceMap(g, 65, 2.0)) EXPECT_FLOAT_EQ(v, 2.0f);
}

TEST(LikelihoodFieldTest, ScanLikelihoodPeaksAtTruePose) {
  const monitor_map::OccupancyGrid g = TestMap();
  for (const std::string model : {"likelihood_field_prob", "likelihood_field", "beam"}) {
    AmclOptions o;
    o.laser_model_type = model;
    Amcl amcl(o);
    amcl.SetMap(g);
    const Eigen::Vector3d truth(2.0, 3.0, 0.4);
    const LaserScan2D scan = CastScan(g, truth);
    const double at_truth = amcl.ScanLogLikelihood(truth, scan);
    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(0, -0.2, 0), Eigen::Vector3d(0, 0, 0.1)}) {
      EXPECT_GT(at_truth, amcl.ScanLogLikelihood(truth + d, scan)) << model;
    }
    EXPECT_NEAR(amcl.DistanceAt(3.25, 1.9), 0.1, 0.051);
  }
}

}  // namespace
}  // namespace monitor_amcl
