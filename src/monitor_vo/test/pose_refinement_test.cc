#include "monitor_vo/pose_refinement.h"

#include <random>

#include <gtest/gtest.h>

namespace monitor_vo {
namespace {

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  T.translation() << 0.2, -0.1, 0.3;
  return T;
}

TEST(PoseRefinementTest, JacobianMatchesNumericalDerivative) {
  const CameraOptions camera;
  const Eigen::Isometry3d T = SomePose();
  const Eigen::Vector3d p_world(0.4, -0.3, 2.5);
  const Eigen::Vector2d uv(300, 200);
  Eigen::Vector2d r0;
  Eigen::Matrix<double, 2, 6> J;
  ASSERT_TRUE(ReprojectionResidual(camera, T, p_world, uv, &r0, &J));
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
    d(k) = h;
    Eigen::Vector2d rp, rm;
    ASSERT_TRUE(ReprojectionResidual(camera, ExpSe3(d) * T, p_world, uv, &rp, nullptr));
    ASSERT_TRUE(ReprojectionResidual(camera, ExpSe3(-d) * T, p_world, uv, &rm, nullptr));
    const Eigen::Vector2d numeric = (rp - rm) / (2 * h);
    EXPECT_LT((numeric - J.col(k)).norm(), 1e-4 * (1.0 + J.col(k).norm())) << "column " << k;
  }
}

TEST(PoseRefinementTest, DepthJacobianMatchesNumericalDerivative) {
  const Eigen::Isometry3d T = SomePose();
  const Eigen::Vector3d p_world(0.4, -0.3, 2.5);
  const double noise = 0.003, depth = 2.7;
  double r0;
  Eigen::Matrix<double, 1, 6> J;
  ASSERT_TRUE(DepthResidual(noise, T, p_world, depth, &r0, &J));
  EXPECT_NEAR(r0, ((T * p_world).z() - depth) / (noise * depth * depth), 1e-12);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
    d(k) = h;
    double rp, rm;
    ASSERT_TRUE(DepthResidual(noise, ExpSe3(d) * T, p_world, depth, &rp, nullptr));
    ASSERT_TRUE(DepthResidual(noise, ExpSe3(-d) * T, p_world, depth, &rm, nullptr));
    EXPECT_NEAR((rp - rm) / (2 * h), J(k), 1e-4 * (1.0 + std::fabs(J(k)))) << "column " << k;
  }
  EXPECT_FALSE(DepthResidual(noise, T, p_world, 0.0, &r0, nullptr));  // no depth measured
}

TEST(PoseRefinementTest, ExpOfSmallRotationIsOrthonormal) {
  Eigen::Matrix<double, 6, 1> d;
  d << 0.1, 0.2, -0.1, 0.5, -0.2, 0.1;
  const Eigen::Isometry3d T = ExpSe3(d);
  EXPECT_LT((T.linear() * T.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), d.tail<3>().norm(), 1e-12);
}

TEST(PoseRefinementTest, PointBehindCameraIsRejected) {
  const CameraOptions camera;
  Eigen::Vector2d r(7, 7);
  EXPECT_FALSE(ReprojectionResidual(camera, Eigen::Isometry3d::Identity(),
                                    Eigen::Vector3d(0, 0, -1), Eigen::Vector2d(0, 0), &r, nullptr));
  EXPECT_EQ(r, Eigen::Vector2d(7, 7));
}

TEST(PoseRefinementTest, RecoversPoseDespiteOutliers) {
  const CameraOptions camera;
  const Eigen::Isometry3d T_true = SomePose();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uz(1.0, 4.0);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> outlier(-40, 40);
  std::vector<Eigen::Vector3d> pw;
  std::vector<Eigen::Vector2d> uv;
  while (pw.size() < 200) {
    const Eigen::Vector3d p_cam(ux(rng), ux(rng), uz(rng));
    Eigen::Vector2d obs = camera.Project(p_cam) + Eigen::Vector2d(noise(rng), noise(rng));
    if (pw.size() % 10 == 0) obs += Eigen::Vector2d(outlier(rng), outlier(rng));  // 10 % outliers
    pw.push_back(T_true.inverse() * p_cam);
    uv.push_back(obs);
  }
  Eigen::Matrix<double, 6, 1> d;
  d << 0.05, -0.03, 0.04, 0.03, 0.02, -0.04;
  const PoseRefinementOptions options;
  const RefinementResult r = RefinePose(camera, options, pw, uv, ExpSe3(d) * T_true);
  EXPECT_LT(r.final_cost, r.initial_cost);
  const Eigen::Isometry3d err = r.T_cam_world.inverse() * T_true;
  EXPECT_LT(err.translation().norm(), 0.005);
  EXPECT_LT(Eigen::AngleAxisd(err.linear()).angle(), 0.1 * M_PI / 180);
  // With measured depths (1 % noise) the translation gets tighter still.
  std::vector<double> depth;
  for (const auto& p : pw) depth.push_back((T_true * p).z() * (1.0 + 0.01 * noise(rng) / 0.3));
  const RefinementResult rd = RefinePose(camera, options, pw, uv, ExpSe3(d) * T_true, depth);
  const Eigen::Isometry3d err_d = rd.T_cam_world.inverse() * T_true;
  EXPECT_LT(err_d.translation().norm(), 0.005);
  EXPECT_LT(Eigen::AngleAxisd(err_d.linear()).angle(), 0.1 * M_PI / 180);
}

}  // namespace
}  // namespace monitor_vo
