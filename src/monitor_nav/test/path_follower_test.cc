#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "monitor_nav/path_follower.h"

namespace monitor_nav {
namespace {

// Exact unicycle step.
Pose2d Integrate(const Pose2d& p, const VelocityCommand& c, double dt) {
  Pose2d q = p;
  if (std::fabs(c.w_rad_s) < 1e-9) {
    q.x_m += c.v_m_s * dt * std::cos(p.yaw_rad);
    q.y_m += c.v_m_s * dt * std::sin(p.yaw_rad);
  } else {
    const double r = c.v_m_s / c.w_rad_s;
    q.x_m += r * (std::sin(p.yaw_rad + c.w_rad_s * dt) - std::sin(p.yaw_rad));
    q.y_m -= r * (std::cos(p.yaw_rad + c.w_rad_s * dt) - std::cos(p.yaw_rad));
  }
  q.yaw_rad = WrapAngle(p.yaw_rad + c.w_rad_s * dt);
  return q;
}

TEST(PathFollowerTest, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(M_PI), M_PI, 1e-12);
}

TEST(PathFollowerTest, ConvergesToStraightPathWithinLimits) {
  ControllerOptions o;
  PathFollower f(o, Footprint());
  f.SetPath({{0.0, 0.0}, {4.0, 0.0}}, 0.2);
  Pose2d pose{0.0, 0.3, 0.4};  // 30 cm off, heading away
  VelocityCommand prev;
  const double dt = 0.05;
  double max_late_error = 0.0;
  bool reached = false;
  for (int i = 0; i < 1200 && !reached; ++i) {
    const FollowOutput out = f.Step(pose, dt, nullptr);
    ASSERT_NE(out.status, FollowStatus::kBlocked);
    reached = out.status == FollowStatus::kGoalReached;
    EXPECT_LE(std::fabs(out.command.v_m_s), o.max_linear_m_s + 1e-9);
    EXPECT_LE(std::fabs(out.command.w_rad_s), o.max_angular_rad_s + 1e-9);
    EXPECT_LE(std::fabs(out.command.v_m_s - prev.v_m_s), o.max_linear_accel_m_s2 * dt + 1e-9);
    EXPECT_LE(std::fabs(out.command.w_rad_s - prev.w_rad_s),
              o.max_angular_accel_rad_s2 * dt + 1e-9);
    prev = out.command;
    pose = Integrate(pose, out.command, dt);
    if (pose.x_m > 2.0) max_late_error = std::max(max_late_error, std::fabs(pose.y_m));
  }
  EXPECT_TRUE(reached);
  EXPECT_LT(max_late_error, 0.01);
  EXPECT_NEAR(pose.x_m, 4.0, 2 * o.goal_tolerance_m);
}

TEST(PathFollowerTest, TurnsInPlaceThenFollowsAnLPath) {
  PathFollower f{ControllerOptions(), Footprint()};
  f.SetPath({{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}}, 0.15);
  Pose2d pose{0.0, 0.0, M_PI};  // facing backwards
  const FollowOutput first = f.Step(pose, 0.05, nullptr);
  EXPECT_EQ(first.command.v_m_s, 0.0);
  EXPECT_NE(first.command.w_rad_s, 0.0);
  bool reached = false;
  double max_dev = 0.0;
  for (int i = 0; i < 2000 && !reached; ++i) {
    const FollowOutput out = f.Step(pose, 0.05, nullptr);
    reached = out.status == FollowStatus::kGoalReached;
    pose = Integrate(pose, out.command, 0.05);
    max_dev = std::max(max_dev, std::fabs(out.cross_track_m));
  }
  EXPECT_TRUE(reached);
  EXPECT_NEAR(pose.x_m, 1.0, 0.06);
  EXPECT_NEAR(pose.y_m, 1.0, 0.06);
  EXPECT_LT(max_dev, 0.2);
}

TEST(PathFollowerTest, LateralOffsetIsHeld) {
  PathFollower f{ControllerOptions(), Footprint()};
  f.SetPath({{0.0, 0.0}, {5.0, 0.0}}, 0.1);
  f.SetLateralOffset(-0.08);
  Pose2d pose;
  for (int i = 0; i < 600; ++i) pose = Integrate(pose, f.Step(pose, 0.05, nullptr).command, 0.05);
  EXPECT_NEAR(pose.y_m, -0.08, 0.005);
}

TEST(PathFollowerTest, BlockedByObstacleOnThePath) {
  monitor_map::OccupancyGrid grid(80, 40, 0.05, 0.0, 0.0, 0);
  for (int y = 15; y < 25; ++y) grid.At(50, y) = 100;  // at x = 2.5 m, across the path
  CostmapOptions co;
  co.inflation_radius_m = 0.4;
  const Footprint fp;
  const Costmap cm(grid, co, fp.inscribed_radius_m());
  ControllerOptions o;
  o.obstacle_check_m = 0.6;
  PathFollower f(o, fp);
  f.SetPath({{0.5, 1.0}, {3.8, 1.0}}, 0.2);
  Pose2d pose{0.5, 1.0, 0.0};
  FollowOutput out;
  for (int i = 0; i < 600; ++i) {
    out = f.Step(pose, 0.05, &cm);
    if (out.status == FollowStatus::kBlocked) break;
    pose = Integrate(pose, out.command, 0.05);
  }
  ASSERT_EQ(out.status, FollowStatus::kBlocked);
  EXPECT_GT(out.blocked_at_m, 0.0);
  EXPECT_FALSE(f.PoseInCollision(cm, pose));
  // Stopped before touching: front edge (0.33 m ahead) short of the wall.
  EXPECT_LT(pose.x_m + fp.half_length_m(), 2.5);
  EXPECT_TRUE(f.PoseInCollision(cm, {2.3, 1.0, 0.0}));
}

TEST(PathFollowerTest, NoPathAndNaNPoseStop) {
  PathFollower f{ControllerOptions(), Footprint()};
  f.SetCurrentVelocity({0.2, 0.0});
  FollowOutput out = f.Step({0, 0, 0}, 0.1, nullptr);
  EXPECT_EQ(out.status, FollowStatus::kNoPath);
  EXPECT_LT(out.command.v_m_s, 0.2);  // braking within the limit
  f.SetPath({{0.0, 0.0}, {1.0, 0.0}}, 0.1);
  out = f.Step({NAN, 0, 0}, 0.1, nullptr);
  EXPECT_EQ(out.status, FollowStatus::kNoPath);
}

TEST(PathFollowerTest, ValidateNamesKey) {
  ControllerOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.lookahead_m = 0;
  EXPECT_NE(o.Validate().find("lookahead_m"), std::string::npos);
}

}  // namespace
}  // namespace monitor_nav
