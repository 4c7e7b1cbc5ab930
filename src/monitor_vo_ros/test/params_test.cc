// The nodelet's shipped parameters (odometry_fusion.yaml + rgbd_odometry.yaml under odometry/)
// load and list every key of OdometryNodeOptions.
#include <algorithm>

#include <gtest/gtest.h>

#include "monitor_vo_ros/node_options.h"

namespace monitor_vo_ros {
namespace {

TEST(NodeParamsTest, ShippedFilesListEveryKey) {
  const std::string dir = MONITOR_PARAMS_DIR;
  YAML::Node node = YAML::Clone(monitor_common::LoadYamlFile(dir + "/odometry_fusion.yaml"));
  node["odometry"] = monitor_common::LoadYamlFile(dir + "/rgbd_odometry.yaml");
  EXPECT_NO_THROW(monitor_common::OptionsFromYaml<OdometryNodeOptions>(node, "params"));
  EXPECT_EQ(monitor_common::KeysMismatch<OdometryNodeOptions>(node,
                                                              "odometry_fusion.yaml + "
                                                              "rgbd_odometry.yaml"),
            "");
}

TEST(NodeParamsTest, T265ConfidenceFromCovariance) {
  EXPECT_EQ(T265Confidence(0.01, 0.01), 3);
  EXPECT_EQ(T265Confidence(0.1, 0.01), 2);
  EXPECT_EQ(T265Confidence(1.0, 0.01), 1);
  EXPECT_EQ(T265Confidence(10.0, 0.01), 0);
  EXPECT_EQ(T265Confidence(1e6, 0.01), 0);
  EXPECT_EQ(T265Confidence(0.0, 0.01), 3);  // no covariance given: trust the driver
}

}  // namespace
}  // namespace monitor_vo_ros
