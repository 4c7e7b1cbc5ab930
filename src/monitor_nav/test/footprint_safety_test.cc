#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "monitor_nav/footprint.h"
#include "monitor_nav/safety_layer.h"

namespace monitor_nav {
namespace {

FootprintOptions Box(double length, double width, double offset = 0.0) {
  FootprintOptions o;
  o.length_m = length;
  o.width_m = width;
  o.center_offset_x_m = offset;
  o.padding_m = 0.0;
  return o;
}

TEST(FootprintTest, SignedDistances) {
  const Footprint f(Box(0.6, 0.4));
  EXPECT_NEAR(f.SignedDistance({0.0, 0.0}), -0.2, 1e-12);
  EXPECT_NEAR(f.SignedDistance({0.25, 0.0}), -0.05, 1e-12);
  EXPECT_NEAR(f.SignedDistance({0.5, 0.0}), 0.2, 1e-12);
  EXPECT_NEAR(f.SignedDistance({0.0, -0.5}), 0.3, 1e-12);
  EXPECT_NEAR(f.SignedDistance({0.6, 0.6}), std::hypot(0.3, 0.4), 1e-12);
  EXPECT_NEAR(f.SignedDistance({0.3, 0.2}), 0.0, 1e-12);
  EXPECT_NEAR(f.inscribed_radius_m(), 0.2, 1e-12);
  EXPECT_NEAR(f.circumscribed_radius_m(), std::hypot(0.3, 0.2), 1e-12);
}

TEST(FootprintTest, OffsetAndPadding) {
  FootprintOptions o = Box(0.6, 0.4, 0.1);
  o.padding_m = 0.05;
  const Footprint f(o);
  EXPECT_NEAR(f.SignedDistance({0.5, 0.0}), 0.05, 1e-12);   // front edge at 0.1 + 0.35 = 0.45
  EXPECT_NEAR(f.SignedDistance({-0.5, 0.0}), 0.25, 1e-12);  // rear edge at -0.25
  EXPECT_NEAR(f.inscribed_radius_m(), 0.25, 1e-12);
  EXPECT_NEAR(f.circumscribed_radius_m(), std::hypot(0.45, 0.25), 1e-12);
  for (const auto& p : f.Perimeter(0.05)) EXPECT_NEAR(f.SignedDistance(p), 0.0, 1e-12);
  EXPECT_GE(f.Perimeter(0.05).size(), 2u * (0.7 + 0.5) / 0.05);
}

TEST(FootprintTest, ValidateRejectsBadValues) {
  EXPECT_EQ(FootprintOptions().Validate(), "");
  FootprintOptions o;
  o.width_m = 0.0;
  EXPECT_NE(o.Validate().find("width_m"), std::string::npos);
  o = FootprintOptions();
  o.center_offset_x_m = 1.0;
  EXPECT_NE(o.Validate().find("center_offset_x_m"), std::string::npos);
}

SafetyOptions TestSafety() {
  SafetyOptions o;
  o.footprint = Box(0.6, 0.4);
  o.stop_distance_m = 0.10;
  o.slowdown_distance_m = 0.40;
  o.braking_decel_m_s2 = 0.5;
  return o;
}

// A wall of points across the path at x = x0.
std::vector<Eigen::Vector2d> WallAt(double x0) {
  std::vector<Eigen::Vector2d> pts;
  for (double y = -1.0; y <= 1.0; y += 0.02) pts.push_back({x0, y});
  return pts;
}

TEST(SafetyLayerTest, ClearWhenNothingNear) {
  const SafetyLayer layer(TestSafety());
  const SafetyResult r = layer.Filter({0.3, 0.1}, WallAt(3.0), 0.05, true);
  EXPECT_EQ(r.state, SafetyState::kClear);
  EXPECT_DOUBLE_EQ(r.command.v_m_s, 0.3);
  EXPECT_DOUBLE_EQ(r.command.w_rad_s, 0.1);
  EXPECT_EQ(r.reason, "");
}

TEST(SafetyLayerTest, StopsBeforeObstacleAhead) {
  const SafetyLayer layer(TestSafety());
  // Front edge at 0.3; wall at 0.45: 0.15 m clearance, braking 0.09 m at 0.3 m/s -> inside stop.
  const SafetyResult r = layer.Filter({0.3, 0.0}, WallAt(0.45), 0.05, true);
  EXPECT_EQ(r.state, SafetyState::kStoppedObstacle);
  EXPECT_EQ(r.command.v_m_s, 0.0);
  EXPECT_EQ(r.command.w_rad_s, 0.0);
  EXPECT_NE(r.reason.find("obstacle"), std::string::npos);
}

TEST(SafetyLayerTest, SlowsInsideSlowdownZone) {
  const SafetyLayer layer(TestSafety());
  const SafetyResult r = layer.Filter({0.1, 0.0}, WallAt(0.85), 0.05, true);
  EXPECT_EQ(r.state, SafetyState::kSlowed);
  EXPECT_GT(r.command.v_m_s, 0.0);
  EXPECT_LT(r.command.v_m_s, 0.1);
  EXPECT_NE(r.reason.find("speed x"), std::string::npos);
}

TEST(SafetyLayerTest, BackingAwayAndTurningAwayAllowed) {
  const SafetyLayer layer(TestSafety());
  const auto wall = WallAt(0.33);  // 3 cm in front of the footprint
  EXPECT_EQ(layer.Filter({0.1, 0.0}, wall, 0.05, true).state, SafetyState::kStoppedObstacle);
  const SafetyResult back = layer.Filter({-0.1, 0.0}, wall, 0.05, true);
  EXPECT_FALSE(IsStopped(back.state));
  EXPECT_DOUBLE_EQ(back.command.v_m_s, -0.1);
  // A point beside the robot: driving forward keeps the clearance, so it is allowed.
  const std::vector<Eigen::Vector2d> side = {{0.0, 0.25}};
  EXPECT_FALSE(IsStopped(layer.Filter({0.1, 0.0}, side, 0.05, true).state));
  // Turning towards it (left) brings the front-left corner closer: stopped.
  EXPECT_EQ(layer.Filter({0.0, 0.5}, {{0.2, 0.23}}, 0.05, true).state,
            SafetyState::kStoppedObstacle);
}

TEST(SafetyLayerTest, StaleScanLostLocalizationAndNaNStop) {
  const SafetyLayer layer(TestSafety());
  const auto far = WallAt(5.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(layer.Filter({0.2, 0.0}, far, 0.6, true).state, SafetyState::kStoppedScanStale);
  EXPECT_EQ(layer.Filter({0.2, 0.0}, far, nan, true).state, SafetyState::kStoppedScanStale);
  EXPECT_EQ(layer.Filter({0.2, 0.0}, far, 0.05, false).state, SafetyState::kStoppedLocalization);
  for (const VelocityCommand c : {VelocityCommand{nan, 0.0}, VelocityCommand{0.1, nan},
                                  VelocityCommand{std::numeric_limits<double>::infinity(), 0}}) {
    const SafetyResult r = layer.Filter(c, far, 0.05, true);
    EXPECT_EQ(r.state, SafetyState::kStoppedInvalid);
    EXPECT_EQ(r.command.v_m_s, 0.0);
    EXPECT_EQ(r.command.w_rad_s, 0.0);
  }
}

TEST(SafetyLayerTest, NonFinitePointsIgnoredAndClamped) {
  const SafetyLayer layer(TestSafety());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector2d> pts = {{nan, 0.0}, {0.0, std::numeric_limits<double>::infinity()}};
  const SafetyResult r = layer.Filter({2.0, -5.0}, pts, 0.0, true);
  EXPECT_EQ(r.state, SafetyState::kClear);
  EXPECT_DOUBLE_EQ(r.command.v_m_s, TestSafety().max_linear_m_s);
  EXPECT_DOUBLE_EQ(r.command.w_rad_s, -TestSafety().max_angular_rad_s);
}

// Never commands motion into an obstacle: from random poses near random obstacles, integrating the
// filtered command for a control period never brings the footprint below zero clearance.
TEST(SafetyLayerTest, NeverDrivesIntoObstacles) {
  const SafetyLayer layer(TestSafety());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int stopped = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Eigen::Vector2d> pts;
    for (int k = 0; k < 20; ++k) {
      Eigen::Vector2d p(u(rng) * 1.0, u(rng) * 1.0);
      if (layer.footprint().SignedDistance(p) > 0.01) pts.push_back(p);
    }
    const VelocityCommand cmd{0.5 * u(rng), 1.0 * u(rng)};
    const SafetyResult r = layer.Filter(cmd, pts, 0.0, true);
    if (IsStopped(r.state)) ++stopped;
    const double before = layer.ClearanceAt(Eigen::Vector3d::Zero(), pts);
    const double after = layer.MinClearanceAlongArc(
        r.command.v_m_s, r.command.w_rad_s,
        0.1 * (std::fabs(r.command.v_m_s) + 0.4 * std::fabs(r.command.w_rad_s)), pts);
    EXPECT_GE(after, std::min(before, layer.options().stop_distance_m) - 1e-3) << trial;
  }
  EXPECT_GT(stopped, 10);
}

TEST(SafetyLayerTest, ValidateNamesKey) {
  SafetyOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.slowdown_distance_m = 0.05;
  EXPECT_NE(o.Validate().find("slowdown_distance_m"), std::string::npos);
  o = SafetyOptions();
  o.footprint.width_m = -1;
  EXPECT_NE(o.Validate().find("footprint.width_m"), std::string::npos);
}

}  // namespace
}  // namespace monitor_nav
