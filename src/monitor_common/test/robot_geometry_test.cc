#include "monitor_common/robot_geometry.h"

#include <gtest/gtest.h>

#include "monitor_common/urdf_writer.h"

namespace monitor_common {
namespace {

TEST(RobotGeometryTest, HandComputedAntennaPose) {
  // Base at (1, 2) facing +y, arm at 90 deg (antennas swung to the robot's right, -y of the base).
  // Upper-left antenna (port 1): in base, Rx(90) (0.16, 0, 0.25) + (0, 0, 1.62) + (0, 0.03, 0)
  // = (0.16, -0.22, 1.62); in the world, yaw 90: (1 + 0.22, 2 + 0.16, 1.62).
  const RobotGeometryOptions g;
  const Eigen::Isometry3d T = T_world_antenna(g, PlanarPose(1.0, 2.0, M_PI / 2), 1, M_PI / 2);
  EXPECT_NEAR(T.translation().x(), 1.22, 1e-12);
  EXPECT_NEAR(T.translation().y(), 2.16, 1e-12);
  EXPECT_NEAR(T.translation().z(), 1.62, 1e-12);
  // Boresight = base +y = world -x; the antenna stays upright (its z is world z).
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d(-1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
}

TEST(RobotGeometryTest, PaperEquationForPlanarBase) {
  // p_n = p_r + R_theta R_phi [dx_a, 0, r_rot]^T + [0, 0, h_a] (plus the lateral offset).
  RobotGeometryOptions g;
  g.antenna_half_separation_m = 0.0;
  for (double theta : {-2.0, 0.3, 1.4}) {
    for (double phi = -M_PI; phi < M_PI; phi += 0.37) {
      const Eigen::Matrix3d R_theta =
          Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Matrix3d R_phi =
          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()).toRotationMatrix();
      const Eigen::Vector3d p_r(0.7, -1.1, 0.0);
      const Eigen::Vector3d expected =
          p_r + R_theta * R_phi * Eigen::Vector3d(0.16, 0.0, 0.25) + Eigen::Vector3d(0, 0, 1.11);
      const Eigen::Isometry3d T = T_world_antenna(g, PlanarPose(0.7, -1.1, theta), 4, phi);
      EXPECT_NEAR((T.translation() - expected).norm(), 0.0, 1e-12);
    }
  }
}

TEST(RobotGeometryTest, SweepHeightsAndFixedHeights) {
  const RobotGeometryOptions g;
  double zmin[5] = {9, 9, 9, 9, 9}, zmax[5] = {-9, -9, -9, -9, -9};
  for (int i = 0; i < 3600; ++i) {
    const double phi = i * 2 * M_PI / 3600;
    for (int port = 1; port <= 4; ++port) {
      const double z = T_base_antenna(g, port, phi).translation().z();
      zmin[port] = std::min(zmin[port], z);
      zmax[port] = std::max(zmax[port], z);
    }
  }
  for (int port : {2, 4}) {
    EXPECT_NEAR(zmin[port], 0.86, 1e-6);
    EXPECT_NEAR(zmax[port], 1.36, 1e-6);
  }
  for (int port : {1, 3}) {
    EXPECT_NEAR(zmin[port], 1.37, 1e-6);
    EXPECT_NEAR(zmax[port], 1.87, 1e-6);
  }
  ArmMotionOptions fixed;
  fixed.mode = "fixed";
  EXPECT_NEAR(T_base_antenna(g, 2, ModelArmAngle(fixed, 5.0, ArmId::kLower)).translation().z(),
              0.94, 1e-9);
  EXPECT_NEAR(T_base_antenna(g, 1, ModelArmAngle(fixed, 5.0, ArmId::kUpper)).translation().z(),
              1.45, 1e-9);
}

TEST(RobotGeometryTest, ArmMotionModel) {
  ArmMotionOptions m;
  EXPECT_NEAR(ModelArmAngle(m, 1.0, ArmId::kUpper), 0.48, 1e-12);
  EXPECT_NEAR(ModelArmAngle(m, 13.09, ArmId::kUpper), WrapAngle(0.48 * 13.09), 1e-12);
  m.lower_phase_offset_rad = M_PI / 2;
  EXPECT_NEAR(ModelArmAngle(m, 0.0, ArmId::kLower), M_PI / 2, 1e-12);
  m.mode = "encoder";
  EXPECT_THROW(ModelArmAngle(m, 0.0, ArmId::kUpper), std::logic_error);
  m.mode = "spin";
  EXPECT_NE(m.Validate().find("mode: must be one of"), std::string::npos);
  m.mode = "rotating";
  m.omega_rad_s = 0.0;
  EXPECT_NE(m.Validate().find("omega_rad_s"), std::string::npos);
}

TEST(RobotGeometryTest, ValidateRejectsImpossibleGeometry) {
  RobotGeometryOptions g;
  g.arm_radius_m = -0.1;
  EXPECT_EQ(g.Validate(), "arm_radius_m: must be > 0 (got -0.1)");
  g = RobotGeometryOptions();
  g.lower_arm_center_z_m = 0.2;
  EXPECT_NE(g.Validate().find("below the floor"), std::string::npos);
  g = RobotGeometryOptions();
  g.laser.xyz = {0, 0};
  EXPECT_EQ(g.Validate(), "laser.xyz: must have 3 values (got 2)");
  EXPECT_THROW(AntennaByPort(5), std::out_of_range);
}

TEST(RobotGeometryTest, UrdfHasTheFrameTree) {
  const std::string urdf = GenerateUrdf(RobotGeometryOptions());
  for (const char* name :
       {"base_link", "camera_link", "camera_color_optical_frame", "camera_depth_optical_frame",
        "t265_link", "laser_link", "arm_upper_link", "arm_lower_link", "antenna_1", "antenna_2",
        "antenna_3", "antenna_4"}) {
    EXPECT_NE(urdf.find("<link name=\"" + std::string(name) + "\""), std::string::npos) << name;
  }
  EXPECT_NE(urdf.find("<mimic joint=\"arm_upper_joint\" multiplier=\"-1\""), std::string::npos);
}

}  // namespace
}  // namespace monitor_common
