// The navigation nodelet's goal interface: a goal before any map is aborted ("no map"), a goal in
// an obstacle, off the map or not finite is rejected, a reachable goal gives a plan
// (nav_msgs/Path) and motion on cmd_vel_in, and a cancel stops it; on a map where the goal is
// walled off it is aborted as unreachable; route/start without a route file is rejected. Every
// failure leaves cmd_vel_in at zero.
// The test's inputs (the static tf map -> base_link, the latched map) reach the nodelet on their
// own connections, in no fixed order with the goals: a goal whose status shows that an input has
// not arrived yet ("rejected: no pose", or "aborted: no map" after the map was published) is sent
// again until it has (wall-clock bound only; any other status is checked as before).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <atomic>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "latched_string.h"

namespace {

using monitor_nav_ros_test::FirstLatchedString;

class NavigationRosTest : public ::testing::Test {
 protected:
  void SetUp() override {
    goal_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("move_base_simple/goal", 5);
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    cancel_pub_ = nh_.advertise<std_msgs::Empty>("navigation/cancel", 5);
    route_pub_ = nh_.advertise<std_msgs::Empty>("route/start", 5);
    status_sub_ = nh_.subscribe<std_msgs::String>("navigation/status", 10,
                                                  [this](const std_msgs::String::ConstPtr& m) {
                                                    std::lock_guard<std::mutex> lock(mutex_);
                                                    status_ = m->data;
                                                  });
    plan_sub_ = nh_.subscribe<nav_msgs::Path>(
        "navigation/plan", 10,
        [this](const nav_msgs::Path::ConstPtr& m) { plan_size_ = m->poses.size(); });
    cmd_sub_ = nh_.subscribe<geometry_msgs::Twist>("cmd_vel_in", 10,
                                                   [this](const geometry_msgs::Twist::ConstPtr& m) {
                                                     last_v_ = m->linear.x;
                                                     last_w_ = m->angular.z;
                                                   });
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = "map";
    t.child_frame_id = "base_link";
    t.transform.translation.x = 1.0;
    t.transform.translation.y = 1.0;
    t.transform.rotation.w = 1.0;
    tf_.sendTransform(t);
    spinner_.start();
    ASSERT_TRUE(WaitFor(
        [this] {
          return goal_pub_.getNumSubscribers() > 0 && route_pub_.getNumSubscribers() > 0 &&
                 cancel_pub_.getNumSubscribers() > 0 && map_pub_.getNumSubscribers() > 0 &&
                 !status().empty();
        },
        60.0))
        << "the navigation nodelet did not come up; status '" << status() << "'";
  }

  std::string status() {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }

  bool WaitFor(const std::function<bool()>& done, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end) {
      if (done()) return true;
      ros::WallDuration(0.02).sleep();
    }
    return done();
  }

  void Goal(double x, double y) {
    geometry_msgs::PoseStamped g;
    g.header.frame_id = "map";
    g.header.stamp = ros::Time::now();
    g.pose.position.x = x;
    g.pose.position.y = y;
    g.pose.orientation.w = 1.0;
    goal_pub_.publish(g);
  }

  bool StatusStartsWith(const std::string& prefix, double seconds = 10.0) {
    return WaitFor([&] { return status().rfind(prefix, 0) == 0; }, seconds);
  }

  // Sends the goal until its status starts with `expected`; while the status is the one before the
  // first goal (not handled yet) or starts with one of `not_yet` (an input not delivered yet), the
  // goal is sent again every second (the nodelet publishes a status only when it changes). False
  // when another status came, or after wall_s.
  bool GoalUntil(double x, double y, const std::string& expected,
                 const std::vector<std::string>& not_yet, double wall_s = 60.0) {
    const std::string before = status();
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_s);
    while (ros::WallTime::now() < end) {
      Goal(x, y);
      const ros::WallTime retry = ros::WallTime::now() + ros::WallDuration(1.0);
      while (ros::WallTime::now() < retry) {
        const std::string s = status();
        if (s.rfind(expected, 0) == 0) return true;
        ros::WallDuration(0.02).sleep();
      }
      const std::string s = status();
      bool pending = s == before;
      for (const auto& p : not_yet) pending |= s.rfind(p, 0) == 0;
      if (!pending) return status().rfind(expected, 0) == 0;
    }
    return false;
  }

  // 6 m x 4 m, walls around, a block at x 3.0..3.5, y 0..2.5 (y 0..4, the whole room: closed).
  void PublishMap(bool closed = false) {
    nav_msgs::OccupancyGrid m;
    m.header.frame_id = "map";
    m.info.width = 120;
    m.info.height = 80;
    m.info.resolution = 0.05;
    m.info.origin.orientation.w = 1.0;
    m.data.assign(120 * 80, 0);
    for (int y = 0; y < 80; ++y) {
      for (int x = 0; x < 120; ++x) {
        const bool wall = x == 0 || y == 0 || x == 119 || y == 79;
        const bool block = x >= 60 && x < 70 && (closed || y < 50);
        if (wall || block) m.data[y * 120 + x] = 100;
      }
    }
    map_pub_.publish(m);
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{1};
  tf2_ros::StaticTransformBroadcaster tf_;
  ros::Publisher goal_pub_, map_pub_, cancel_pub_, route_pub_;
  ros::Subscriber status_sub_, plan_sub_, cmd_sub_;
  std::mutex mutex_;
  std::string status_;  // guarded by mutex_
  std::atomic<size_t> plan_size_{0};
  std::atomic<double> last_v_{0.0}, last_w_{0.0};
};

TEST_F(NavigationRosTest, GoalInterface) {
  // No map yet (the pose comes from the static tf, which may still be on its way).
  EXPECT_TRUE(GoalUntil(5.0, 1.0, "aborted: no map", {"rejected: no pose"})) << status();

  PublishMap();
  // Until the map has arrived, the goal in the block is still "aborted: no map".
  EXPECT_TRUE(GoalUntil(3.2, 1.0, "rejected: goal in an obstacle", {"aborted: no map"}))
      << status();
  Goal(50.0, 1.0);
  EXPECT_TRUE(StatusStartsWith("rejected: goal off the map")) << status();
  Goal(std::numeric_limits<double>::quiet_NaN(), 1.0);
  EXPECT_TRUE(StatusStartsWith("rejected: goal is not finite")) << status();
  route_pub_.publish(std_msgs::Empty());
  EXPECT_TRUE(StatusStartsWith("rejected: no route_file")) << status();
  // The nodelet's own answer stays on the latched topic: the idle navigator's status does not
  // replace it at the next tick (it did, one tick later), and a late subscriber still gets it.
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(status().rfind("rejected: no route_file", 0), 0u) << status();
  EXPECT_EQ(FirstLatchedString(nh_, "navigation/status", 10.0).rfind("rejected: no route_file", 0),
            0u);
  EXPECT_EQ(last_v_, 0.0);
  EXPECT_EQ(last_w_, 0.0);

  Goal(5.0, 1.0);
  EXPECT_TRUE(StatusStartsWith("active")) << status();
  EXPECT_TRUE(WaitFor([this] { return plan_size_ > 10; }, 10.0)) << plan_size_;
  EXPECT_TRUE(WaitFor([this] { return last_v_ != 0.0 || last_w_ != 0.0; }, 10.0));

  cancel_pub_.publish(std_msgs::Empty());
  EXPECT_TRUE(StatusStartsWith("canceled")) << status();
  EXPECT_TRUE(WaitFor([this] { return last_v_ == 0.0 && last_w_ == 0.0; }, 10.0));

  // The walled-off map. Until it has arrived the goal is planned on the open one ("active"); the
  // new map makes the nodelet re-plan, and the goal is aborted all the same.
  PublishMap(true);
  ros::WallDuration(0.5).sleep();
  Goal(5.0, 1.0);
  EXPECT_TRUE(StatusStartsWith("aborted: goal unreachable", 20.0)) << status();
  // The abort stops the robot: a zero command, and none other after it.
  EXPECT_TRUE(WaitFor([this] { return last_v_ == 0.0 && last_w_ == 0.0; }, 10.0));
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(last_v_, 0.0);
  EXPECT_EQ(last_w_, 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "navigation_rostest");
  return RUN_ALL_TESTS();
}
