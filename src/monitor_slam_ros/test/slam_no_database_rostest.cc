// The mapping nodelet started with database_file "" (slam_no_database.test): ~save and ~load fail
// with "no database_file set" and leave the session as it was.
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <string>

#include <gtest/gtest.h>

#include "sim_slam_test_util.h"

namespace {

using monitor_slam_ros_test::Field;
using monitor_slam_ros_test::IntField;

// Calls the Trigger service `name`; waits up to `wait_s` of wall time for it first (a loaded
// machine may take long to start the nodelet; no figure depends on this wait).
std_srvs::Trigger::Response Trigger(const std::string& name, double wait_s) {
  std_srvs::Trigger srv;
  EXPECT_TRUE(ros::service::waitForService(name, ros::Duration(wait_s))) << name;
  EXPECT_TRUE(ros::service::call(name, srv)) << name;
  return srv.response;
}

TEST(SlamNoDatabase, SaveAndLoadAnswerNoDatabaseFileSet) {
  ros::NodeHandle pnh("~");
  double wait_s = 180.0;
  pnh.getParam("wait_s", wait_s);
  std::string database_file = "unset";
  ASSERT_TRUE(ros::param::get("/slam/database_file", database_file));
  ASSERT_EQ(database_file, "");  // what this test is about: the parameter is there, and empty

  for (const char* service : {"/slam/save", "/slam/load"}) {
    const std_srvs::Trigger::Response res = Trigger(service, wait_s);
    EXPECT_FALSE(res.success) << service;
    EXPECT_EQ(res.message, "no database_file set") << service;
  }
  // Nothing was loaded: the session is still the empty mapping session it started as (a ~load
  // that ran would have switched it to localization).
  const std::string status = Trigger("/slam/status", wait_s).message;
  EXPECT_EQ(Field(status, "mode"), "mapping") << status;
  EXPECT_EQ(IntField(status, "keyframes"), 0) << status;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "slam_no_database_rostest");
  return RUN_ALL_TESTS();
}
