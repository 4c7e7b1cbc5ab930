#include "monitor_sim/world.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "monitor_common/robot_geometry.h"
#include "monitor_sim/sensors.h"

namespace monitor_sim {
namespace {

// 4 x 3 m room, a 2 x 0.4 m shelf against the north wall (y 2.55..2.95, x 1..3), a rack in the
// south (y 0.35..0.85, x 1.4..2.6).
Scenario Tiny() { return LoadScenario(std::string(MONITOR_PARAMS_DIR) + "/scenarios/tiny.yaml"); }

TEST(WorldTest, RaySegment) {
  const Segment2d s{{2.0, -1.0}, {2.0, 1.0}};
  EXPECT_NEAR(RaySegmentDistance({0, 0}, {1, 0}, s), 2.0, 1e-12);
  EXPECT_TRUE(std::isinf(RaySegmentDistance({0, 0}, {-1, 0}, s)));
  EXPECT_TRUE(std::isinf(RaySegmentDistance({0, 0}, {0, 1}, s)));
  EXPECT_NEAR(RaySegmentDistance({0, 0}, Eigen::Vector2d(1, 0.5).normalized(), s), std::sqrt(5.0),
              1e-12);
  EXPECT_TRUE(std::isinf(RaySegmentDistance({0, 0}, Eigen::Vector2d(1, 1).normalized(), s)));
}

TEST(WorldTest, RayCasterAgainstHandComputedRanges) {
  const World w(Tiny());
  // East from (1, 1.7): nothing until the east wall at x = 4.
  EXPECT_NEAR(w.CastRay({1.0, 1.7}, 0.0, 16.0), 3.0, 1e-9);
  // North from (1.5, 1.7): the shelf face at y = 2.55.
  EXPECT_NEAR(w.CastRay({1.5, 1.7}, M_PI / 2, 16.0), 0.85, 1e-9);
  // South from (2, 1.7): the rack face at y = 0.85.
  EXPECT_NEAR(w.CastRay({2.0, 1.7}, -M_PI / 2, 16.0), 0.85, 1e-9);
  // 45 deg north-east from (3.2, 1.7): east of the shelf (x <= 3), the ray meets the east wall
  // at (4, 2.5) after 0.8 sqrt(2) m.
  EXPECT_NEAR(w.CastRay({3.2, 1.7}, M_PI / 4, 16.0), 0.8 * std::sqrt(2.0), 1e-9);
  // West from (0.5, 2.8) (beside the shelf): the west wall.
  EXPECT_NEAR(w.CastRay({0.5, 2.8}, M_PI, 16.0), 0.5, 1e-9);
  // Beyond the maximum range: no return.
  EXPECT_TRUE(std::isinf(w.CastRay({1.0, 1.7}, 0.0, 2.0)));
}

TEST(WorldTest, OccupancyAndLengthInside) {
  const World w(Tiny());
  EXPECT_TRUE(w.Occupied({2.0, 2.7}));
  EXPECT_TRUE(w.Occupied({2.0, 0.6}));
  EXPECT_TRUE(w.Occupied({-0.1, 1.0}));
  EXPECT_FALSE(w.Occupied({2.0, 1.7}));
  // Straight through the rack across its depth (0.5 m), and half way in.
  EXPECT_NEAR(w.LengthInside({2.0, 1.5, 1.0}, {2.0, 0.0, 1.0}, ObjectKind::kRack), 0.5, 1e-9);
  EXPECT_NEAR(w.LengthInside({2.0, 1.5, 1.0}, {2.0, 0.6, 1.0}, ObjectKind::kRack), 0.25, 1e-9);
  EXPECT_NEAR(w.LengthInside({2.0, 1.5, 1.0}, {2.0, 0.6, 1.0}, ObjectKind::kShelf), 0.0, 1e-9);
  // Above the rack.
  EXPECT_NEAR(w.LengthInside({2.0, 1.5, 2.0}, {2.0, 0.0, 2.0}, ObjectKind::kRack), 0.0, 1e-9);
}

TEST(WorldTest, OccupancyMapFile) {
  const World w(Tiny());
  const std::string yaml = testing::TempDir() + "sim_map_test.yaml";
  w.WriteOccupancyMap(yaml, 0.05);
  std::ifstream y(yaml);
  std::stringstream ys;
  ys << y.rdbuf();
  EXPECT_NE(ys.str().find("image: sim_map_test.pgm"), std::string::npos);
  EXPECT_NE(ys.str().find("resolution: 0.05"), std::string::npos);
  EXPECT_NE(ys.str().find("origin: [-0.05, -0.05, 0.0]"), std::string::npos) << ys.str();
  std::ifstream p(testing::TempDir() + "sim_map_test.pgm", std::ios::binary);
  std::string magic;
  int width = 0, height = 0, maxval = 0;
  p >> magic >> width >> height >> maxval;
  p.get();
  ASSERT_EQ(magic, "P5");
  ASSERT_EQ(width, 82);
  ASSERT_EQ(height, 62);
  std::string data((std::istreambuf_iterator<char>(p)), std::istreambuf_iterator<char>());
  ASSERT_EQ(data.size(), static_cast<size_t>(width * height));
  auto cell = [&](double x, double yy) {
    const int col = static_cast<int>((x + 0.05) / 0.05);
    const int row = height - 1 - static_cast<int>((yy + 0.05) / 0.05);
    return static_cast<unsigned char>(data[row * width + col]);
  };
  EXPECT_EQ(cell(2.0, 2.7), 0);    // shelf
  EXPECT_EQ(cell(2.0, 1.7), 254);  // aisle
  EXPECT_EQ(cell(-0.02, 1.0), 0);  // wall border
}

TEST(LidarTest, NoiseFreeScanMatchesTheCaster) {
  const World w(Tiny());
  LidarOptions o;
  o.beams = 360;
  LidarModel lidar(o, w, 1);
  const Eigen::Isometry3d T = monitor_common::PlanarPose(1.5, 1.7, M_PI / 2);
  const LaserScan scan = lidar.Scan(0.0, T, false);
  ASSERT_EQ(scan.ranges_m.size(), 360u);
  // Beam 180 is at angle 0 in the laser frame: along world +y, the shelf at 0.85 m.
  EXPECT_NEAR(scan.ranges_m[180], 0.85, 1e-6);
  // Beam 0 at -pi: world -y, the rack face at 0.85 m? x = 1.5 is inside the rack span 1.4..2.6.
  EXPECT_NEAR(scan.ranges_m[0], 0.85, 1e-6);
  // Beam 90 at -pi/2: world +x, the east wall at 2.5 m.
  EXPECT_NEAR(scan.ranges_m[90], 2.5, 1e-6);
  // With noise: close to the truth, some dropouts allowed.
  LaserScan noisy = lidar.Scan(0.0, T, true);
  int close = 0, unchanged = 0;
  for (size_t i = 0; i < noisy.ranges_m.size(); ++i) {
    if (std::isfinite(noisy.ranges_m[i]) && std::abs(noisy.ranges_m[i] - scan.ranges_m[i]) < 0.1)
      ++close;
    unchanged += noisy.ranges_m[i] == scan.ranges_m[i];
  }
  EXPECT_GT(close, 340);
  EXPECT_LT(unchanged, 10);
}

}  // namespace
}  // namespace monitor_sim
