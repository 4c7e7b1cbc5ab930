#include "monitor_map/odometry_noise.h"

#include <gtest/gtest.h>

#include <cmath>

#include "monitor_map/carmen_log.h"

namespace monitor_map {
namespace {

std::vector<Eigen::Vector3d> Straight(int n, double step) {
  std::vector<Eigen::Vector3d> t;
  for (int i = 0; i < n; ++i) t.emplace_back(i * step, 0.0, 0.0);
  return t;
}

TEST(OdometryNoiseTest, ZeroNoiseReproducesTruth) {
  OdometryNoiseOptions o;
  o.k_trans_per_m = o.k_trans_per_rad = o.k_rot_per_rad = o.k_rot_per_m = 0.0;
  o.drift_rate_std = o.drift_walk_std = 0.0;
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i < 50; ++i)
    truth.emplace_back(std::cos(0.1 * i), std::sin(0.1 * i), 0.1 * i + 1.6);
  const auto out = CorruptOdometry(truth, o, 1);
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(out[i].x(), truth[i].x(), 1e-9);
    EXPECT_NEAR(out[i].y(), truth[i].y(), 1e-9);
    EXPECT_NEAR(std::remainder(out[i].z() - truth[i].z(), 2 * M_PI), 0.0, 1e-9);
  }
}

TEST(OdometryNoiseTest, DeterministicAndProportional) {
  const OdometryNoiseOptions o = OdometryNoiseOptions::Level("default");
  const auto truth = Straight(101, 0.1);  // 10 m
  EXPECT_EQ(CorruptOdometry(truth, o, 5), CorruptOdometry(truth, o, 5));
  EXPECT_NE(CorruptOdometry(truth, o, 5), CorruptOdometry(truth, o, 6));
  // Step-length error std over many seeds ~ k_trans_per_m * step.
  double sum2 = 0.0;
  int n = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const auto out = CorruptOdometry(truth, o, seed);
    for (size_t i = 1; i < out.size(); ++i) {
      const double d = (out[i] - out[i - 1]).head<2>().norm() - 0.1;
      sum2 += d * d;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), o.k_trans_per_m * 0.1, 0.1 * o.k_trans_per_m * 0.1);
  // The harsh level drifts more on average.
  const OdometryNoiseOptions h = OdometryNoiseOptions::Level("harsh");
  double e_default = 0.0, e_harsh = 0.0;
  for (uint64_t seed = 0; seed < 50; ++seed) {
    e_default += (CorruptOdometry(truth, o, seed).back() - truth.back()).head<2>().norm();
    e_harsh += (CorruptOdometry(truth, h, seed).back() - truth.back()).head<2>().norm();
  }
  EXPECT_GT(e_harsh, 2.0 * e_default);
  EXPECT_THROW(OdometryNoiseOptions::Level("mild"), std::invalid_argument);
}

TEST(OdometryNoiseTest, StationaryRobotStaysPut) {
  const auto out = CorruptOdometry(std::vector<Eigen::Vector3d>(20, Eigen::Vector3d(1, 2, 3)),
                                   OdometryNoiseOptions::Level("harsh"), 3);
  for (const auto& p : out) EXPECT_TRUE(p.head<2>().isApprox(Eigen::Vector2d(1, 2)));
}

}  // namespace
}  // namespace monitor_map
