// Rostests of the navigation stack in the simulator (launch/sim_navigation_round.launch: drive
// mode, odometry fusion, map server, AMCL, safety layer, navigation nodelet). The obstacles are the
// simulator's own (the scenario's `obstacles`: seen by its LIDAR, camera and RF model), and so is
// the contact count (/ground_truth/contacts: the robot footprint, base plus antenna panels,
// against walls, furniture and present obstacles at every simulator step). The test follows the
// obstacles on /ground_truth/obstacles_markers and computes the true clearance of the unpadded
// base rectangle (2 cm spacing, from /ground_truth/odom) as a second figure. The stale-scan case
// sits between the simulator's scan (`scan_sim`) and the stack's `scan` and stops relaying it.
// Every assertion is on sim time; wall-clock limits only end a test that would never finish.
// The navigation status is a latched topic published on change; the checks look for a route's or
// goal's end in the history of every status received (polled every 50 ms of wall time, the latest
// once missed a "route finished" that lasted one 0.1 s tick before the nodelet held it), and the
// obstacle case checks that a late subscriber still gets "route finished".
//
// Private parameters: case (obstacle | stale | goal), scenario (file: the simulator's), relay_scan
// (relay scan_sim -> scan; the stale case), sim_limit_s (sim time the case may take),
// expect_held (obstacle case: the safety layer must have held the robot, and the route follower
// backed off: "route recovering"),
// stop_distance_m (stale case), goal_x/goal_y/goal_yaw and goal_tolerance_m (goal case).
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt32.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "latched_string.h"
#include "monitor_nav/footprint.h"
#include "monitor_sim/scenario.h"
#include "monitor_sim/world.h"

namespace {

using monitor_nav_ros_test::FirstLatchedString;

// An obstacle as the simulator's markers show it (present while its last marker was ADD).
struct SeenObstacle {
  visualization_msgs::Marker marker;
  bool present = false, ever = false;
  double min_clearance_m = std::numeric_limits<double>::infinity();  // of the base while present
  // Distance from a world point to the obstacle's footprint (0 inside).
  double Distance(const Eigen::Vector2d& p) const {
    const auto& m = marker;
    const Eigen::Vector2d c(m.pose.position.x, m.pose.position.y);
    if (m.type == visualization_msgs::Marker::CYLINDER) {
      return std::max(0.0, (p - c).norm() - 0.5 * m.scale.x);
    }
    const double yaw = 2.0 * std::atan2(m.pose.orientation.z, m.pose.orientation.w);
    const Eigen::Vector2d q = Eigen::Rotation2Dd(-yaw) * (p - c);
    return std::hypot(std::max(0.0, std::abs(q.x()) - 0.5 * m.scale.x),
                      std::max(0.0, std::abs(q.y()) - 0.5 * m.scale.y));
  }
};

double Yaw(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

class SimNavigationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pnh_.param<std::string>("case", case_, "");
    std::string scenario_file;
    pnh_.param<std::string>("scenario", scenario_file, "");
    pnh_.param("relay_scan", relay_scan_param_, false);
    pnh_.param("sim_limit_s", sim_limit_s_, 300.0);
    ASSERT_FALSE(scenario_file.empty()) << "~scenario not set";
    world_ = std::make_unique<monitor_sim::World>(monitor_sim::LoadScenario(scenario_file));
    perimeter_ = monitor_nav::Footprint(BaseRectangle()).Perimeter(0.02);

    goal_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("move_base_simple/goal", 5);
    if (relay_scan_param_) {
      scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 20);
      scan_sub_ = nh_.subscribe("scan_sim", 20, &SimNavigationTest::OnScan, this);
    }
    contacts_sub_ = nh_.subscribe<std_msgs::UInt32>(
        "ground_truth/contacts", 10, [this](const std_msgs::UInt32::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          have_sim_contacts_ = true;
          sim_contacts_ = m->data;
          if (m->data > 0) ROS_ERROR("[%.1f s] simulator: %u contact(s)", SimNow(), m->data);
        });
    markers_sub_ = nh_.subscribe<visualization_msgs::MarkerArray>(
        "ground_truth/obstacles_markers", 10,
        [this](const visualization_msgs::MarkerArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& marker : m->markers) {
            SeenObstacle& o = obstacles_[marker.id];
            const bool present = marker.action == visualization_msgs::Marker::ADD;
            if (present && !o.present) {
              ROS_INFO("[%.1f s] obstacle %d present at (%.2f, %.2f)", SimNow(), marker.id,
                       marker.pose.position.x, marker.pose.position.y);
            }
            o.marker = marker;
            o.present = present;
            o.ever = o.ever || present;
          }
        });
    truth_sub_ = nh_.subscribe("ground_truth/odom", 200, &SimNavigationTest::OnTruth, this);
    nav_sub_ = nh_.subscribe<std_msgs::String>(
        "navigation/status", 50, [this](const std_msgs::String::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          nav_status_ = m->data;
          nav_history_.push_back(m->data);
          nav_seen_.insert(m->data.substr(0, m->data.find(':')));
          ROS_INFO("[%.1f s] navigation/status: %s", SimNow(), m->data.c_str());
        });
    safety_sub_ = nh_.subscribe<std_msgs::String>(
        "safety_status", 50, [this](const std_msgs::String::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          safety_status_ = m->data;
          safety_seen_.insert(m->data);
          ROS_INFO("[%.1f s] safety_status: %s", SimNow(), m->data.c_str());
        });
    spinner_.start();
  }

  // The callbacks touch the members: stop the spinner threads and the subscriptions before the
  // fixture's members are destroyed (a callback running into a destroyed map crashed the test).
  void TearDown() override {
    spinner_.stop();
    for (ros::Subscriber* s :
         {&scan_sub_, &truth_sub_, &nav_sub_, &safety_sub_, &contacts_sub_, &markers_sub_}) {
      s->shutdown();
    }
  }

  static monitor_nav::FootprintOptions BaseRectangle() {
    monitor_nav::FootprintOptions f;  // 0.62 x 0.58 m, params/robot.yaml
    f.padding_m = 0.0;
    return f;
  }

  double SimNow() const { return ros::Time::now().toSec(); }

  // Waits (wall clock, generous) until `done` holds; false when the wall limit passed first.
  bool WaitFor(const std::function<bool()>& done, double wall_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_s);
    while (ros::ok() && ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (done()) return true;
      }
      ros::WallDuration(0.05).sleep();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    return done();
  }

  void OnScan(const sensor_msgs::LaserScan::ConstPtr& in) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!relay_scans_) return;
    scan_pub_.publish(*in);
  }

  void OnTruth(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = m->header.stamp.toSec();
    truth_xy_ = {m->pose.pose.position.x, m->pose.pose.position.y};
    truth_yaw_ = Yaw(m->pose.pose.orientation);
    truth_speed_ = std::abs(m->twist.twist.linear.x);
    truth_w_ = std::abs(m->twist.twist.angular.z);
    truth_t_ = t;
    if (!have_truth_) {
      start_xy_ = truth_xy_;
      first_truth_t_ = t;
    }
    have_truth_ = true;
    const double c = std::cos(truth_yaw_), s = std::sin(truth_yaw_);
    bool contact = false;
    for (const Eigen::Vector2d& pb : perimeter_) {
      const Eigen::Vector2d p =
          truth_xy_ + Eigen::Vector2d(c * pb.x() - s * pb.y(), s * pb.x() + c * pb.y());
      double d = std::min(
          {p.x(), p.y(), world_->scenario().size_x_m - p.x(), world_->scenario().size_y_m - p.y()});
      for (const auto& obj : world_->scenario().objects) d = std::min(d, obj.FootprintDistance(p));
      for (auto& [id, o] : obstacles_) {
        if (!o.present) continue;
        const double od = o.Distance(p);
        o.min_clearance_m = std::min(o.min_clearance_m, od);
        d = std::min(d, od);
      }
      min_clearance_m_ = std::min(min_clearance_m_, d);
      if (d <= 0.0 || world_->Occupied(p)) contact = true;
    }
    if (contact && !in_contact_) {
      ++own_contacts_;
      ROS_ERROR("[%.1f s] base rectangle touches at (%.3f, %.3f)", t, truth_xy_.x(), truth_xy_.y());
    }
    in_contact_ = contact;
  }

  bool NavStatusStartsWith(const std::string& prefix) const {
    return nav_status_.compare(0, prefix.size(), prefix) == 0;
  }

  // The first status received from index `from` of the history on that starts with one of
  // `prefixes` ("" when none did). mutex_ held.
  std::string FirstStatusSince(size_t from, const std::vector<std::string>& prefixes) const {
    for (size_t i = from; i < nav_history_.size(); ++i) {
      for (const auto& p : prefixes) {
        if (nav_history_[i].compare(0, p.size(), p) == 0) return nav_history_[i];
      }
    }
    return "";
  }

  ros::NodeHandle nh_, pnh_{"~"};
  ros::AsyncSpinner spinner_{2};
  std::mutex mutex_;
  std::string case_;
  double sim_limit_s_ = 300.0;
  bool relay_scan_param_ = false;
  std::unique_ptr<monitor_sim::World> world_;
  std::vector<Eigen::Vector2d> perimeter_;
  ros::Publisher scan_pub_, goal_pub_;
  ros::Subscriber scan_sub_, truth_sub_, nav_sub_, safety_sub_, contacts_sub_, markers_sub_;
  // Guarded by mutex_:
  bool relay_scans_ = true, have_truth_ = false, in_contact_ = false;
  bool have_sim_contacts_ = false;
  unsigned sim_contacts_ = 0;              // the simulator's count
  std::map<int, SeenObstacle> obstacles_;  // by marker id
  Eigen::Vector2d truth_xy_ = Eigen::Vector2d::Zero(), start_xy_ = Eigen::Vector2d::Zero();
  double truth_yaw_ = 0.0, truth_speed_ = 0.0, truth_w_ = 0.0, truth_t_ = 0.0;  // |v|, |w|
  double first_truth_t_ = 0.0;
  int own_contacts_ = 0;  // the base rectangle's, from the ground truth
  double min_clearance_m_ = std::numeric_limits<double>::infinity();
  std::string nav_status_, safety_status_;
  std::vector<std::string> nav_history_;  // every navigation/status received, in order
  std::set<std::string> nav_seen_, safety_seen_;
};

// An obstacle on the route (boxes, people appearing in front of the robot): the round completes,
// no contact, and the robot stopped or detoured for each of them.
TEST_F(SimNavigationTest, ObstacleOnRoute) {
  if (case_ != "obstacle") GTEST_SKIP() << "case " << case_;
  ASSERT_TRUE(world_->has_obstacles()) << "the scenario has no obstacles";
  ASSERT_TRUE(
      WaitFor([this] { return have_truth_ && !FirstStatusSince(0, {"route"}).empty(); }, 120.0))
      << "route never started; status '" << nav_status_ << "'";
  double start_s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    start_s = truth_t_;
  }
  const std::vector<std::string> route_end = {"route finished", "route failed"};
  ASSERT_TRUE(WaitFor(
      [&] { return !FirstStatusSince(0, route_end).empty() || truth_t_ - start_s > sim_limit_s_; },
      1500.0))
      << "status '" << nav_status_ << "' at sim " << truth_t_ - start_s << " s";
  // The route's end stays on the latched topic (not replaced by the idle navigator's status): a
  // subscriber connecting a second later still gets it.
  ros::WallDuration(1.0).sleep();
  const std::string late = FirstLatchedString(nh_, "navigation/status", 30.0);
  EXPECT_EQ(late.rfind("route finished", 0), 0u) << "late subscriber got '" << late << "'";
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string end_status = FirstStatusSince(0, route_end);
  EXPECT_EQ(end_status.rfind("route finished", 0), 0u)
      << "route ended with '" << end_status << "' (status now '" << nav_status_ << "') after "
      << truth_t_ - start_s << " s of sim time";
  EXPECT_TRUE(have_sim_contacts_) << "no /ground_truth/contacts from the simulator";
  EXPECT_EQ(sim_contacts_, 0u);
  EXPECT_EQ(own_contacts_, 0);
  EXPECT_GT(min_clearance_m_, 0.0);
  // Every obstacle appeared, on the robot's way (the base came within 1 m of it while present).
  EXPECT_EQ(obstacles_.size(), world_->scenario().obstacles.size());
  for (const auto& [id, o] : obstacles_) {
    EXPECT_TRUE(o.ever) << world_->scenario().obstacles[id].name << " never appeared";
    EXPECT_LT(o.min_clearance_m, 1.0) << world_->scenario().obstacles[id].name;
    ROS_INFO("obstacle %s: min clearance of the base %.3f m",
             world_->scenario().obstacles[id].name.c_str(), o.min_clearance_m);
  }
  // The robot reacted: it waited, detoured, or the safety layer slowed / stopped it.
  EXPECT_TRUE(nav_seen_.count("route waiting") || nav_seen_.count("route detour"))
      << "neither waited nor detoured";
  bool expect_held = false;
  pnh_.param("expect_held", expect_held, false);
  if (expect_held) {
    bool held = false;
    for (const auto& st : safety_seen_) held |= st.rfind("stopped: obstacle", 0) == 0;
    EXPECT_TRUE(held) << "the safety layer never stopped for the obstacle";
    EXPECT_TRUE(nav_seen_.count("route recovering")) << "no back-off";
  }
  ROS_INFO("obstacle case: %s after %.1f s sim, %u contacts (simulator), min clearance %.3f m",
           end_status.c_str(), truth_t_ - start_s, sim_contacts_, min_clearance_m_);
}

// The scan goes stale while the robot drives its route: it stops within the stop distance of
// where the last scan was taken, reports "scan stale", and drives on once scans come back.
TEST_F(SimNavigationTest, StaleScanStops) {
  if (case_ != "stale") GTEST_SKIP() << "case " << case_;
  double stop_distance_m;
  pnh_.param("stop_distance_m", stop_distance_m, 0.10);
  ASSERT_TRUE(WaitFor([this] { return !FirstStatusSince(0, {"route following"}).empty(); }, 120.0))
      << "route never started; status '" << nav_status_ << "'";
  // Cruising: the route speed reached for a while.
  double cruise_since = -1.0;
  ASSERT_TRUE(WaitFor(
      [&] {
        if (truth_speed_ < 0.08) {
          cruise_since = -1.0;
        } else if (cruise_since < 0.0) {
          cruise_since = truth_t_;
        }
        return cruise_since >= 0.0 && truth_t_ - cruise_since > 2.0;
      },
      300.0))
      << "never cruised; speed " << truth_speed_;
  Eigen::Vector2d at_last_scan;
  double cut_s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    relay_scans_ = false;
    at_last_scan = truth_xy_;  // within one 100 Hz truth step of the last relayed scan
    cut_s = truth_t_;
  }
  ROS_INFO("[%.1f s] scans stopped at (%.3f, %.3f), %.3f m/s", cut_s, at_last_scan.x(),
           at_last_scan.y(), truth_speed_);
  // Standing still for 1 s of sim time, within sim_limit_s.
  double still_since = -1.0;
  ASSERT_TRUE(WaitFor(
      [&] {
        if (truth_speed_ > 1e-3 || truth_w_ > 1e-3) {
          still_since = -1.0;
        } else if (still_since < 0.0) {
          still_since = truth_t_;
        }
        return (still_since >= 0.0 && truth_t_ - still_since > 1.0) ||
               truth_t_ - cut_s > sim_limit_s_;
      },
      300.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double travelled = (truth_xy_ - at_last_scan).norm();
    EXPECT_GE(still_since, 0.0) << "still moving " << truth_t_ - cut_s << " s after the cut";
    EXPECT_LE(travelled, stop_distance_m) << "travelled after the last scan";
    bool stale_reported = false;
    for (const auto& st : safety_seen_) stale_reported |= st.rfind("stopped: scan stale", 0) == 0;
    EXPECT_TRUE(stale_reported) << "safety '" << safety_status_ << "'";
    EXPECT_TRUE(have_sim_contacts_) << "no /ground_truth/contacts from the simulator";
    EXPECT_EQ(sim_contacts_, 0u);
    EXPECT_EQ(own_contacts_, 0);
    ROS_INFO("stale case: stopped %.3f m after the last scan, %.2f s sim after the cut", travelled,
             still_since - cut_s);
    // Held still for a while: stays put with no scans.
    at_last_scan = truth_xy_;
    cut_s = truth_t_;
  }
  ASSERT_TRUE(WaitFor([&] { return truth_t_ - cut_s > 3.0; }, 120.0));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_LT((truth_xy_ - at_last_scan).norm(), 0.005) << "moved without scans";
    relay_scans_ = true;
  }
  // Scans back: the route goes on.
  EXPECT_TRUE(WaitFor([&] { return (truth_xy_ - at_last_scan).norm() > 0.10; }, 300.0))
      << "did not drive on after the scans came back; status '" << nav_status_ << "'";
}

// A goal from /move_base_simple/goal (rviz's 2D Nav Goal) is reached: status "succeeded", the true
// pose within the tolerance, no contact.
TEST_F(SimNavigationTest, GoalReached) {
  if (case_ != "goal") GTEST_SKIP() << "case " << case_;
  double gx, gy, gyaw, tol;
  pnh_.param("goal_x", gx, 0.0);
  pnh_.param("goal_y", gy, 0.0);
  pnh_.param("goal_yaw", gyaw, 0.0);
  pnh_.param("goal_tolerance_m", tol, 0.10);
  ASSERT_TRUE(WaitFor(
      [this] { return have_truth_ && nav_status_ == "idle" && goal_pub_.getNumSubscribers() > 0; },
      120.0))
      << "navigation not ready; status '" << nav_status_ << "'";
  // Let AMCL settle on its initial pose for a few seconds of sim time.
  double t0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    t0 = truth_t_;
  }
  ASSERT_TRUE(WaitFor([&] { return truth_t_ - t0 > 3.0; }, 120.0));
  geometry_msgs::PoseStamped g;
  g.header.frame_id = "map";
  g.header.stamp = ros::Time::now();
  g.pose.position.x = gx;
  g.pose.position.y = gy;
  g.pose.orientation.z = std::sin(0.5 * gyaw);
  g.pose.orientation.w = std::cos(0.5 * gyaw);
  size_t goal_from;  // the statuses caused by this goal come after this index
  {
    std::lock_guard<std::mutex> lock(mutex_);
    goal_from = nav_history_.size();
  }
  goal_pub_.publish(g);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    t0 = truth_t_;
  }
  const std::vector<std::string> goal_end = {"succeeded", "aborted", "rejected"};
  ASSERT_TRUE(WaitFor(
      [&] {
        return !FirstStatusSince(goal_from, goal_end).empty() || truth_t_ - t0 > sim_limit_s_;
      },
      900.0))
      << "status '" << nav_status_ << "'";
  // Standing still at the goal.
  ASSERT_TRUE(WaitFor([&] { return truth_speed_ < 1e-3 && truth_w_ < 1e-3; }, 60.0));
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string end_status = FirstStatusSince(goal_from, goal_end);
  EXPECT_EQ(end_status.rfind("succeeded", 0), 0u)
      << "goal ended with '" << end_status << "' (status now '" << nav_status_ << "') after "
      << truth_t_ - t0 << " s of sim time";
  EXPECT_LT((truth_xy_ - Eigen::Vector2d(gx, gy)).norm(), tol)
      << "at (" << truth_xy_.x() << ", " << truth_xy_.y() << ")";
  EXPECT_LT(std::abs(std::remainder(truth_yaw_ - gyaw, 2.0 * M_PI)), 0.15);
  EXPECT_TRUE(have_sim_contacts_) << "no /ground_truth/contacts from the simulator";
  EXPECT_EQ(sim_contacts_, 0u);
  EXPECT_EQ(own_contacts_, 0);
  ROS_INFO("goal case: %s after %.1f s sim at (%.3f, %.3f, %.3f)", end_status.c_str(),
           truth_t_ - t0, truth_xy_.x(), truth_xy_.y(), truth_yaw_);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_navigation_rostest");
  return RUN_ALL_TESTS();
}
