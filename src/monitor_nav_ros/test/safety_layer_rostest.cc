// Feeds the safety layer nodelet synthetic scans (in base_link) and a constant forward command:
// clear -> passed through; an obstacle ahead -> stopped with an "obstacle" status; no more scans
// -> stopped with a "scan stale" status; a NaN command -> stopped.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>

#include <cmath>
#include <limits>
#include <string>

namespace {

class SafetyLayerRosTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 5);
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel_in", 5);
    out_sub_ = nh_.subscribe<geometry_msgs::Twist>("cmd_vel", 10,
                                                   [this](const geometry_msgs::Twist::ConstPtr& m) {
                                                     last_v_ = m->linear.x;
                                                     ++outputs_;
                                                   });
    status_sub_ = nh_.subscribe<std_msgs::String>(
        "safety_status", 10, [this](const std_msgs::String::ConstPtr& m) { status_ = m->data; });
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
    while ((scan_pub_.getNumSubscribers() == 0 || cmd_pub_.getNumSubscribers() == 0 ||
            out_sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
  }

  // A 360-beam scan with every range `far`, except the beams within +-10 deg of straight ahead.
  void PublishScan(double ahead_m, double far_m = 5.0) {
    sensor_msgs::LaserScan s;
    s.header.stamp = ros::Time::now();
    s.header.frame_id = "base_link";
    s.angle_min = -M_PI;
    s.angle_increment = 2 * M_PI / 360;
    s.angle_max = s.angle_min + 359 * s.angle_increment;
    s.range_min = 0.05;
    s.range_max = 12.0;
    for (int i = 0; i < 360; ++i) {
      const double a = s.angle_min + i * s.angle_increment;
      s.ranges.push_back(std::fabs(a) < 10 * M_PI / 180 ? ahead_m : far_m);
    }
    s.ranges[3] = std::numeric_limits<float>::quiet_NaN();  // bad beams are ignored
    s.ranges[4] = std::numeric_limits<float>::infinity();
    scan_pub_.publish(s);
  }

  void PublishCommand(double v) {
    geometry_msgs::Twist t;
    t.linear.x = v;
    cmd_pub_.publish(t);
  }

  // Runs for `seconds`, publishing a scan (unless ahead_m < 0) and the command at 20 Hz.
  void Run(double seconds, double ahead_m, double v) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end) {
      if (ahead_m >= 0.0) PublishScan(ahead_m);
      PublishCommand(v);
      ros::WallDuration(0.05).sleep();
    }
  }

  ros::NodeHandle nh_;
  ros::Publisher scan_pub_, cmd_pub_;
  ros::Subscriber out_sub_, status_sub_;
  double last_v_ = -1.0;
  int outputs_ = 0;
  std::string status_;
};

TEST_F(SafetyLayerRosTest, ClearThenObstacleThenStaleScan) {
  ros::AsyncSpinner spinner(1);
  spinner.start();
  Run(1.5, 5.0, 0.2);
  EXPECT_GT(outputs_, 5);
  EXPECT_NEAR(last_v_, 0.2, 1e-9);
  EXPECT_EQ(status_, "clear");

  // Front edge at 0.33 m (0.31 + 0.02 padding): an obstacle at 0.40 m is inside the stop zone.
  Run(1.0, 0.40, 0.2);
  EXPECT_EQ(last_v_, 0.0);
  EXPECT_EQ(status_.rfind("stopped: obstacle", 0), 0u) << status_;

  Run(1.0, 5.0, 0.2);
  EXPECT_NEAR(last_v_, 0.2, 1e-9);

  // Scans stop (the command goes on): stopped within the 0.5 s timeout.
  Run(1.5, -1.0, 0.2);
  EXPECT_EQ(last_v_, 0.0);
  EXPECT_EQ(status_.rfind("stopped: scan stale", 0), 0u) << status_;

  Run(1.0, 5.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(last_v_, 0.0);
  EXPECT_EQ(status_.rfind("stopped: invalid command", 0), 0u) << status_;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "safety_layer_rostest");
  return RUN_ALL_TESTS();
}
