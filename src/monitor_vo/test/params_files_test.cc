// The shipped params files of this package load, validate and list every key of their struct.
#include <algorithm>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_vo/odometry_fusion.h"
#include "monitor_vo/rgbd_odometry.h"

namespace monitor_vo {
namespace {

template <class Options>
void ExpectFileListsEveryKey(const std::string& file, const std::string& section = "") {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/" + file;
  EXPECT_EQ(monitor_common::CheckParamsFile<Options>(path, section), "");
}

TEST(ParamsFilesTest, RgbdOdometryYaml) {
  ExpectFileListsEveryKey<RgbdOdometryOptions>("rgbd_odometry.yaml");
}

TEST(ParamsFilesTest, OdometryFusionYaml) {
  ExpectFileListsEveryKey<OdometryFusionOptions>("odometry_fusion.yaml", "fusion");
}

TEST(ParamsFilesTest, ShippedValuesAreTheDefaults) {
  const std::string dir = MONITOR_PARAMS_DIR;
  EXPECT_EQ(monitor_common::OptionsToYaml(monitor_common::OptionsFromYamlFile<RgbdOdometryOptions>(
                dir + "/rgbd_odometry.yaml")),
            monitor_common::OptionsToYaml(RgbdOdometryOptions()));
  EXPECT_EQ(
      monitor_common::OptionsToYaml(monitor_common::OptionsFromYamlFile<OdometryFusionOptions>(
          dir + "/odometry_fusion.yaml", "fusion")),
      monitor_common::OptionsToYaml(OdometryFusionOptions()));
}

}  // namespace
}  // namespace monitor_vo
