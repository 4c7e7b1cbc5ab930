// The shipped params files load, validate and list every key; the shipped routes parse.
#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_nav/navigator.h"
#include "monitor_nav/route.h"
#include "monitor_nav/route_follower.h"
#include "monitor_nav/safety_layer.h"

namespace monitor_nav {
namespace {

const std::string kParams = MONITOR_PARAMS_DIR;

// params/safety_layer.yaml (the nodelet's file) is checked in monitor_nav_ros.

TEST(ParamsFilesTest, NavigationYaml) {
  EXPECT_EQ(
      monitor_common::CheckParamsFile<NavigatorOptions>(kParams + "/navigation.yaml", "navigator"),
      "");
  EXPECT_EQ(monitor_common::CheckParamsFile<RouteFollowerOptions>(kParams + "/navigation.yaml",
                                                                  "route_follower"),
            "");
}

TEST(ParamsFilesTest, ShippedRoutesParse) {
  for (const char* name : {"shop_A", "shop_B", "shop_C", "tiny"}) {
    const InventoryRoute r = LoadRoute(kParams + "/routes/" + name + ".yaml");
    EXPECT_DOUBLE_EQ(r.speed_m_s, 0.10) << name;
    EXPECT_GE(r.segment_count(), 2) << name;
  }
}

}  // namespace
}  // namespace monitor_nav
