// params/amcl.yaml loads, validates and lists every key of the nodelet's options.
#include <gtest/gtest.h>

#include <algorithm>

#include "monitor_amcl_ros/laser_geometry_2d.h"
#include "monitor_common/options.h"

namespace monitor_amcl_ros {
namespace {

TEST(ParamsFilesTest, AmclYamlListsEveryKey) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/amcl.yaml";
  EXPECT_NO_THROW(monitor_common::OptionsFromYamlFile<AmclNodeOptions>(path));
  std::vector<std::string> in_file;
  for (const auto& item : monitor_common::LoadYamlFile(path)) {
    in_file.push_back(item.first.as<std::string>());
  }
  std::vector<std::string> expected = monitor_common::ListKeys<AmclNodeOptions>();
  std::sort(in_file.begin(), in_file.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(in_file, expected);
}

}  // namespace
}  // namespace monitor_amcl_ros
