#include "monitor_map_ros/map_conversions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace monitor_map_ros {
namespace {

TEST(MapConversionsTest, RoundTrip) {
  monitor_map::OccupancyGrid g(4, 3, 0.05, 1.5, -2.0, -1);
  g.origin_yaw_rad = 0.3;
  g.At(1, 2) = 100;
  g.At(3, 0) = 0;
  const nav_msgs::OccupancyGrid msg = ToMsg(g, "map");
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.info.width, 4u);
  EXPECT_EQ(msg.data[2 * 4 + 1], 100);
  const monitor_map::OccupancyGrid back = FromMsg(msg);
  EXPECT_EQ(back.data, g.data);
  EXPECT_NEAR(back.origin_yaw_rad, 0.3, 1e-9);
  EXPECT_NEAR(back.resolution_m, 0.05, 1e-7);
  nav_msgs::OccupancyGrid bad = msg;
  bad.data.pop_back();
  EXPECT_THROW(FromMsg(bad), std::invalid_argument);
}

}  // namespace
}  // namespace monitor_map_ros
