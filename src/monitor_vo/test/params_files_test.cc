// The shipped params files of this package load, validate and list every key of their struct.
#include <algorithm>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_vo/odometry_fusion.h"
#include "monitor_vo/rgbd_odometry.h"

namespace monitor_vo {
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
  EXPECT_NO_THROW(monitor_common::OptionsFromYamlFile<Options>(path, section)) << path;
  std::vector<std::string> in_file;
  CollectKeys(monitor_common::LoadYamlFile(path, section), "", &in_file);
  std::vector<std::string> expected = monitor_common::ListKeys<Options>();
  std::sort(in_file.begin(), in_file.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(in_file, expected) << path << " must list every key of its options struct";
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
