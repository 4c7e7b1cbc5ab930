#include "monitor_amcl/motion_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "monitor_common/robot_geometry.h"

namespace monitor_amcl {
namespace {

TEST(MotionModelTest, DecomposeForwardBackwardAndInPlace) {
  OdometryStep s = DecomposeOdometry({0, 0, 0}, {1, 1, M_PI / 2});
  EXPECT_NEAR(s.rot1, M_PI / 4, 1e-12);
  EXPECT_NEAR(s.trans, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.rot2, M_PI / 4, 1e-12);
  s = DecomposeOdometry({0, 0, 0}, {-1, 0, 0});  // backwards
  EXPECT_NEAR(std::abs(s.rot1), M_PI, 1e-12);
  EXPECT_NEAR(s.rot1_noise, 0.0, 1e-12);
  s = DecomposeOdometry({1, 1, 0}, {1.001, 1, 0.5});  // in place
  EXPECT_EQ(s.rot1, 0.0);
  EXPECT_NEAR(s.rot2, 0.5, 1e-12);
}

TEST(MotionModelTest, NoiseFreeSampleIsTheOdometry) {
  NormalSampler rng(1);
  const Eigen::Vector3d a(1, 2, 0.3), b(2.5, 1.0, -0.7);
  const OdometryStep s = DecomposeOdometry(a, b);
  const Eigen::Vector3d p = SampleMotion(a, s, Eigen::Vector3d::Zero(), &rng);
  EXPECT_NEAR(p.x(), b.x(), 1e-12);
  EXPECT_NEAR(p.y(), b.y(), 1e-12);
  EXPECT_NEAR(monitor_common::WrapAngle(p.z() - b.z()), 0.0, 1e-12);
}

TEST(MotionModelTest, NormalSamplerMoments) {
  NormalSampler normal(3);
  const int n = 200000;
  double s1 = 0, s2 = 0, s4 = 0, mx = 0;
  for (int i = 0; i < n; ++i) {
    const double z = normal();
    s1 += z;
    s2 += z * z;
    s4 += z * z * z * z;
    mx = std::max(mx, std::abs(z));
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(s4 / n, 3.0, 0.1);  // kurtosis of a normal
  EXPECT_LT(mx, 3.7);
  EXPECT_GT(mx, 3.0);
}

TEST(MotionModelTest, SampleStatisticsMatchTheModel) {
  MotionNoise noise;
  noise.alpha1 = 0.05;
  noise.alpha2 = 0.01;
  noise.alpha3 = 0.04;
  noise.alpha4 = 0.02;
  const OdometryStep s = DecomposeOdometry({0, 0, 0}, {1.0, 0.0, 0.4});
  const Eigen::Vector3d std = MotionStd(s, noise);
  EXPECT_NEAR(std.y(), std::sqrt(0.04 * 1.0 + 0.02 * (0.0 + 0.16)), 1e-12);
  EXPECT_NEAR(std.z(), std::sqrt(0.05 * 0.16 + 0.01 * 1.0), 1e-12);
  NormalSampler rng(42);
  const int n = 20000;
  double sx = 0, sxx = 0, sa = 0, saa = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = SampleMotion({0, 0, 0}, s, std, &rng);
    sx += p.x();
    sxx += p.x() * p.x();
    sa += p.z();
    saa += p.z() * p.z();
  }
  const double mx = sx / n, ma = sa / n;
  EXPECT_NEAR(mx, 1.0, 0.01);
  EXPECT_NEAR(ma, 0.4, 0.01);
  // x ~ trans cos(rot1 noise): its spread is the translation std (rot1 std is small).
  EXPECT_NEAR(std::sqrt(sxx / n - mx * mx), std.y(), 0.05 * std.y());
  // final heading = rot1 + rot2 noises: variance adds.
  EXPECT_NEAR(std::sqrt(saa / n - ma * ma), std::hypot(std.x(), std.z()), 0.05 * std.z());
  noise.corrected = false;
  const Eigen::Vector3d d = MotionStd(s, noise);
  EXPECT_NEAR(d.y(), 0.04 * 1.0 + 0.02 * 0.4, 1e-12);
}

}  // namespace
}  // namespace monitor_amcl
