#include "monitor_map/grid_builder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace monitor_map {
namespace {

TEST(TraceCellsTest, ConnectedAndEndsAtTarget) {
  std::vector<Eigen::Vector2i> cells;
  TraceCells({0.5, 0.5}, {5.5, 2.5}, &cells);
  ASSERT_FALSE(cells.empty());
  EXPECT_EQ(cells.front(), Eigen::Vector2i(0, 0));
  EXPECT_EQ(cells.back(), Eigen::Vector2i(5, 2));
  for (size_t i = 1; i < cells.size(); ++i) {
    EXPECT_EQ((cells[i] - cells[i - 1]).cwiseAbs().sum(), 1) << i;
  }
  TraceCells({3.2, 3.7}, {3.9, 3.1}, &cells);
  ASSERT_EQ(cells.size(), 1u);
  TraceCells({2.5, 7.5}, {2.5, 1.5}, &cells);
  EXPECT_EQ(cells.size(), 7u);
}

// A robot at the centre of a 4 m x 4 m square room sees its walls.
std::vector<CarmenScan> RoomScans() {
  std::vector<CarmenScan> scans;
  for (int k = 0; k < 4; ++k) {
    CarmenScan s;
    s.pose = {0.1 * k, 0.0, k * M_PI / 2};
    s.angle_min_rad = -M_PI / 2;
    s.angle_increment_rad = M_PI / 180;
    for (int i = 0; i < 180; ++i) {
      const double a = s.pose.z() + s.angle_min_rad + i * s.angle_increment_rad;
      const double c = std::cos(a), sn = std::sin(a);
      const double tx = c > 1e-9 ? (2 - s.pose.x()) / c : (c < -1e-9 ? (-2 - s.pose.x()) / c : 1e9);
      const double ty = sn > 1e-9 ? 2 / sn : (sn < -1e-9 ? -2 / sn : 1e9);
      s.ranges_m.push_back(static_cast<float>(std::min(tx, ty)));
    }
    s.ranges_m[10] = 81.83f;  // no-return
    s.ranges_m[11] = std::nanf("");
    scans.push_back(s);
  }
  return scans;
}

TEST(GridBuilderTest, RoomWallsOccupiedInsideFree) {
  GridBuilderOptions o;
  o.resolution_m = 0.05;
  const OccupancyGrid g = BuildGridFromScans(RoomScans(), o);
  EXPECT_NEAR(g.origin_x_m, -3.0, 0.051);
  int cx, cy;
  ASSERT_TRUE(g.WorldToCell({2.0 + 0.01, 0.3}, &cx, &cy));
  EXPECT_EQ(g.At(cx, cy), 100);
  ASSERT_TRUE(g.WorldToCell({-1.0, 1.0}, &cx, &cy));
  EXPECT_EQ(g.At(cx, cy), 0);
  ASSERT_TRUE(g.WorldToCell({0.0, -2.0 + 0.01}, &cx, &cy));
  EXPECT_EQ(g.At(cx, cy), 100);
  ASSERT_TRUE(g.WorldToCell({-2.8, -2.8}, &cx, &cy));
  EXPECT_EQ(g.At(cx, cy), -1);  // outside the room: never observed
}

TEST(GridBuilderTest, NoValidBeamThrows) {
  std::vector<CarmenScan> scans(1);
  scans[0].ranges_m = {81.83f, 0.0f};
  EXPECT_THROW(BuildGridFromScans(scans, GridBuilderOptions()), std::invalid_argument);
}

}  // namespace
}  // namespace monitor_map
