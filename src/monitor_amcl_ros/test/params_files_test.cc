// params/amcl.yaml loads, validates and lists every key of the nodelet's options.
#include <gtest/gtest.h>

#include "monitor_amcl_ros/laser_geometry_2d.h"
#include "monitor_common/options.h"

namespace monitor_amcl_ros {
namespace {

TEST(ParamsFilesTest, AmclYamlListsEveryKey) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/amcl.yaml";
  EXPECT_EQ(monitor_common::CheckParamsFile<AmclNodeOptions>(path), "");
}

}  // namespace
}  // namespace monitor_amcl_ros
