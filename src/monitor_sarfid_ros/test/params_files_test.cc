// params/sarfid_nodelet.yaml loads, validates and lists every key of the nodelet's options.
#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_sarfid_ros/sarfid_node_options.h"

namespace monitor_sarfid_ros {
namespace {

TEST(ParamsFilesTest, SarfidNodeletYamlListsEveryKey) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/sarfid_nodelet.yaml";
  EXPECT_EQ(monitor_common::CheckParamsFile<SarfidNodeOptions>(path), "");
}

TEST(ParamsFilesTest, BadVolumeIsRejected) {
  SarfidNodeOptions options;
  options.volume = "0,1,2";
  EXPECT_NE(options.Validate(), "");
  options.volume = "0,1,0,1,0,1";
  EXPECT_EQ(options.Validate(), "");
}

}  // namespace
}  // namespace monitor_sarfid_ros
