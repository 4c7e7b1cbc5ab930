// The shipped params files of this package's structs load, validate and list every key.
#include <fstream>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_common/robot_geometry.h"

namespace monitor_common {
namespace {

const std::string kParams = MONITOR_PARAMS_DIR;

TEST(ParamsFilesTest, RobotYaml) {
  EXPECT_EQ(CheckParamsFile<RobotGeometryOptions>(kParams + "/robot.yaml"), "");
}

TEST(ParamsFilesTest, ArmMotionInArmJointPublisherYaml) {
  EXPECT_EQ(CheckParamsFile<ArmMotionOptions>(kParams + "/arm_joint_publisher.yaml", "motion"), "");
}

TEST(ParamsFilesTest, CheckParamsFileReportsMissingKeys) {
  const std::string path = ::testing::TempDir() + "partial_robot.yaml";
  std::ofstream(path) << "base_width_m: 0.58\n";
  const std::string missing = CheckParamsFile<RobotGeometryOptions>(path);
  EXPECT_NE(missing.find("missing: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("base_length_m"), std::string::npos) << missing;
  EXPECT_EQ(missing.find("base_width_m"), std::string::npos) << missing;
  std::ofstream(path) << "base_width_m: 0.58\nbase_widht_m: 1\n";
  EXPECT_NE(CheckParamsFile<RobotGeometryOptions>(path).find("unknown key 'base_widht_m'"),
            std::string::npos);
}

}  // namespace
}  // namespace monitor_common
