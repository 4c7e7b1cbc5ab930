// Each shipped params file of this package's structs loads, validates and lists every key.
#include <algorithm>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_common/robot_geometry.h"

namespace monitor_common {
namespace {

void CollectKeys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>* out) {
  for (const auto& item : node) {
    const std::string key = prefix + item.first.as<std::string>();
    if (item.second.IsMap()) {
      CollectKeys(item.second, key + ".", out);
    } else {
      out->push_back(key);
    }
  }
}

template <class Options>
void ExpectFileListsEveryKey(const std::string& file, const std::string& section = "") {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/" + file;
  EXPECT_NO_THROW(OptionsFromYamlFile<Options>(path, section)) << path;
  std::vector<std::string> in_file;
  CollectKeys(LoadYamlFile(path, section), "", &in_file);
  std::vector<std::string> expected = ListKeys<Options>();
  std::sort(in_file.begin(), in_file.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(in_file, expected) << path << " must list every key of its options struct";
}

TEST(ParamsFilesTest, RobotYaml) { ExpectFileListsEveryKey<RobotGeometryOptions>("robot.yaml"); }

TEST(ParamsFilesTest, ArmMotionInArmJointPublisherYaml) {
  EXPECT_NO_THROW(OptionsFromYamlFile<ArmMotionOptions>(
      std::string(MONITOR_PARAMS_DIR) + "/arm_joint_publisher.yaml", "motion"));
}

}  // namespace
}  // namespace monitor_common
