#include <cmath>

#include <gtest/gtest.h>

#include "monitor_nav/navigator.h"

namespace monitor_nav {
namespace {

// 8 m x 6 m room with walls and a wall across the middle with a gap at the top.
monitor_map::OccupancyGrid Room(bool with_gap = true) {
  monitor_map::OccupancyGrid g(160, 120, 0.05, 0.0, 0.0, 0);
  for (int x = 0; x < 160; ++x) g.At(x, 0) = g.At(x, 119) = 100;
  for (int y = 0; y < 120; ++y) g.At(0, y) = g.At(159, y) = 100;
  for (int y = 0; y < (with_gap ? 80 : 120); ++y) g.At(80, y) = 100;
  return g;
}

Pose2d Integrate(const Pose2d& p, const VelocityCommand& c, double dt) {
  Pose2d q = p;
  q.x_m += c.v_m_s * dt * std::cos(p.yaw_rad + 0.5 * c.w_rad_s * dt);
  q.y_m += c.v_m_s * dt * std::sin(p.yaw_rad + 0.5 * c.w_rad_s * dt);
  q.yaw_rad = WrapAngle(p.yaw_rad + c.w_rad_s * dt);
  return q;
}

TEST(NavigatorTest, RejectsGoalsWithAClearStatus) {
  Navigator nav{NavigatorOptions()};
  const Pose2d start{1.0, 1.0, 0.0};
  EXPECT_EQ(nav.SetGoal({6.0, 1.0, 0.0}, start), NavStatus::kNoMap);
  EXPECT_EQ(nav.Update(0.0, start, {}).v_m_s, 0.0);
  nav.SetMap(Room());
  EXPECT_EQ(nav.SetGoal({NAN, 1.0, 0.0}, start), NavStatus::kInvalidGoal);
  EXPECT_EQ(nav.SetGoal({20.0, 1.0, 0.0}, start), NavStatus::kGoalOffMap);
  EXPECT_EQ(nav.SetGoal({4.02, 1.0, 0.0}, start), NavStatus::kGoalInObstacle);
  EXPECT_EQ(nav.SetGoal({6.0, 1.0, 0.0}, {4.02, 1.0, 0.0}), NavStatus::kStartInObstacle);
  nav.SetMap(Room(false));
  EXPECT_EQ(nav.SetGoal({6.0, 1.0, 0.0}, start), NavStatus::kUnreachable);
  EXPECT_TRUE(IsTerminal(nav.feedback().status));
  EXPECT_EQ(nav.Update(0.1, start, {}).v_m_s, 0.0);
}

TEST(NavigatorTest, ReachesGoalThroughTheGapAndAlignsHeading) {
  Navigator nav{NavigatorOptions()};
  nav.SetMap(Room());
  Pose2d pose{1.0, 1.0, 0.0};
  ASSERT_EQ(nav.SetGoal({6.0, 1.0, M_PI / 2}, pose), NavStatus::kActive);
  double t = 0.0;
  for (; t < 200.0 && !IsTerminal(nav.feedback().status); t += 0.1) {
    const VelocityCommand c = nav.Update(t, pose, {});
    nav.SetCurrentVelocity(c);
    pose = Integrate(pose, c, 0.1);
    ASSERT_GT(nav.costmap()->DistanceAt(pose.position()), 0.25) << t;
  }
  EXPECT_EQ(nav.feedback().status, NavStatus::kSucceeded) << nav.feedback().message;
  EXPECT_NEAR(pose.x_m, 6.0, 0.1);
  EXPECT_NEAR(pose.y_m, 1.0, 0.1);
  EXPECT_NEAR(WrapAngle(pose.yaw_rad - M_PI / 2), 0.0, 0.12);
}

TEST(NavigatorTest, CancelStops) {
  Navigator nav{NavigatorOptions()};
  nav.SetMap(Room());
  Pose2d pose{1.0, 1.0, 0.0};
  ASSERT_EQ(nav.SetGoal({6.0, 1.0, 0.0}, pose), NavStatus::kActive);
  nav.Update(0.0, pose, {});
  nav.Cancel();
  EXPECT_EQ(nav.feedback().status, NavStatus::kCanceled);
  EXPECT_EQ(nav.Update(0.1, pose, {}).v_m_s, 0.0);
}

// An obstacle seen by the scan closes the gap: the navigator replans, recovers, then aborts as
// blocked, never driving into it.
TEST(NavigatorTest, BlockedGapRecoversThenAborts) {
  NavigatorOptions o;
  o.blocked_wait_s = 0.5;
  o.max_recoveries = 1;
  Navigator nav{o};
  nav.SetMap(Room());
  Pose2d pose{3.0, 5.0, 0.0};
  ASSERT_EQ(nav.SetGoal({6.0, 5.0, 0.0}, pose), NavStatus::kActive);
  // A static "scan": points filling the gap at x = 4.0, seen from the robot.
  ScanMap scan;
  for (double y = 4.0; y < 5.96; y += 0.02) {
    scan.ends_map.push_back({4.02, y});
    scan.hit.push_back(true);
  }
  bool recovered = false;
  for (double t = 0.0; t < 120.0 && !IsTerminal(nav.feedback().status); t += 0.1) {
    scan.origin_map = pose.position();
    const VelocityCommand c = nav.Update(t, pose, scan);
    recovered |= nav.feedback().status == NavStatus::kRecovering;
    nav.SetCurrentVelocity(c);
    pose = Integrate(pose, c, 0.1);
    ASSERT_LT(pose.x_m + 0.33, 4.0) << t;
  }
  EXPECT_TRUE(recovered);
  EXPECT_TRUE(nav.feedback().status == NavStatus::kBlocked ||
              nav.feedback().status == NavStatus::kUnreachable)
      << NavStatusName(nav.feedback().status);
}

}  // namespace
}  // namespace monitor_nav
