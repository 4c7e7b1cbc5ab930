#include "monitor_ros_common/ros_params.h"

#include <gtest/gtest.h>
#include <ros/ros.h>

namespace monitor_ros_common {
namespace {

struct Inner {
  double gain = 1.0;
  std::vector<double> xyz = {0, 0, 0};
  template <class V>
  void Visit(V& v) {
    v("gain", gain);
    v("xyz", xyz);
  }
  std::string Validate() const { return ""; }
};

struct TestOptions {
  double radius_m = 0.25;
  int count = 1;
  Inner inner;
  template <class V>
  void Visit(V& v) {
    v("radius_m", radius_m);
    v("count", count);
    v("inner", inner);
  }
  std::string Validate() const {
    return monitor_common::Check().Positive("radius_m", radius_m).error();
  }
};

TEST(RosParamsTest, LoadsPrivateNamespace) {
  const TestOptions o = LoadOptions<TestOptions>(ros::NodeHandle("~"));
  EXPECT_DOUBLE_EQ(o.radius_m, 0.5);
  EXPECT_EQ(o.count, 4);
  EXPECT_DOUBLE_EQ(o.inner.gain, 2.0);
  EXPECT_DOUBLE_EQ(o.inner.xyz[1], 2.0);
}

TEST(RosParamsTest, EmptyNamespaceGivesDefaults) {
  const TestOptions o = LoadOptions<TestOptions>(ros::NodeHandle("/nothing_here"));
  EXPECT_DOUBLE_EQ(o.radius_m, 0.25);
}

TEST(RosParamsTest, UnknownAndInvalidKeysAreErrors) {
  try {
    LoadOptions<TestOptions>(ros::NodeHandle("/bad"));
    FAIL();
  } catch (const monitor_common::OptionsError& e) {
    EXPECT_NE(std::string(e.what()).find("rosparam /bad: unknown key 'radius'"), std::string::npos)
        << e.what();
  }
  try {
    LoadOptions<TestOptions>(ros::NodeHandle("/invalid"));
    FAIL();
  } catch (const monitor_common::OptionsError& e) {
    EXPECT_EQ(std::string(e.what()), "rosparam /invalid: radius_m: must be > 0 (got -1)");
  }
}

}  // namespace
}  // namespace monitor_ros_common

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "ros_params_test");
  return RUN_ALL_TESTS();
}
