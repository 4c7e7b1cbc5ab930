#include "monitor_common/trajectory.h"

#include <fstream>

#include <gtest/gtest.h>

#include "monitor_common/csv.h"

namespace monitor_common {
namespace {

TEST(TrajectoryTest, InterpolatesPositionAndRotation) {
  Trajectory traj;
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() << 2, 0, 0;
  b.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ASSERT_TRUE(traj.Add(0.0, a));
  ASSERT_TRUE(traj.Add(1.0, b));
  EXPECT_FALSE(traj.Add(1.0, b));
  Eigen::Isometry3d m;
  ASSERT_TRUE(traj.Interpolate(0.5, &m));
  EXPECT_NEAR(m.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(m.linear()).angle(), M_PI / 4, 1e-12);
  EXPECT_FALSE(traj.Interpolate(1.5, &m));
  EXPECT_TRUE(traj.Interpolate(1.05, &m, 0.1));
}

TEST(TrajectoryTest, TumRoundTripAndErrors) {
  const std::string path = ::testing::TempDir() + "traj.txt";
  Trajectory traj;
  traj.Add(10.0, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() << 1, 2, 3;
  traj.Add(10.5, b);
  traj.SaveTum(path);
  const Trajectory back = Trajectory::LoadTum(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back.poses()[1].T_world_body.translation().z(), 3.0, 1e-9);

  const std::string bad = ::testing::TempDir() + "bad_traj.txt";
  std::ofstream(bad) << "# h\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0\n";
  try {
    Trajectory::LoadTum(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), bad + ":3: expected 8 numbers 't tx ty tz qx qy qz qw'");
  }
  std::ofstream(bad) << "1 0 0 0 0 0 0 2\n";
  EXPECT_THROW(Trajectory::LoadTum(bad), InputError);
  std::ofstream(bad) << "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n";
  EXPECT_THROW(Trajectory::LoadTum(bad), InputError);
}

}  // namespace
}  // namespace monitor_common
