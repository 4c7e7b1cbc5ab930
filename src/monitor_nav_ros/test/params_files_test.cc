// params/safety_layer.yaml loads, validates and lists every key of the nodelet's options.
#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_nav_ros/navigation_nodelet_options.h"
#include "monitor_nav_ros/safety_nodelet_options.h"

namespace monitor_nav_ros {
namespace {

TEST(ParamsFilesTest, SafetyLayerYaml) {
  EXPECT_EQ(monitor_common::CheckParamsFile<SafetyNodeletOptions>(std::string(MONITOR_PARAMS_DIR) +
                                                                  "/safety_layer.yaml"),
            "");
}

TEST(ParamsFilesTest, NavigationYamlNodeSection) {
  EXPECT_EQ(monitor_common::CheckParamsFile<NavigationNodeOptions>(
                std::string(MONITOR_PARAMS_DIR) + "/navigation.yaml", "node"),
            "");
}

TEST(ParamsFilesTest, InvalidNestedValueNamed) {
  SafetyNodeletOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.safety.stop_distance_m = -1.0;
  EXPECT_NE(o.Validate().find("stop_distance_m"), std::string::npos);
}

}  // namespace
}  // namespace monitor_nav_ros
