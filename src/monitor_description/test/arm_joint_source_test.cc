#include "monitor_description/arm_joint_source.h"

#include <cmath>

#include <gtest/gtest.h>

namespace monitor_description {
namespace {

TEST(ArmJointSourceTest, RotatingModelAngle) {
  ArmJointPublisherOptions o;
  o.motion.lower_phase_offset_rad = 0.5;
  ArmJointSource source(o);
  ArmAngles a;
  std::string why;
  ASSERT_TRUE(source.AnglesAt(2.0, &a, &why));
  EXPECT_NEAR(a.upper_rad, 0.96, 1e-12);
  EXPECT_NEAR(a.lower_rad, 1.46, 1e-12);
}

TEST(ArmJointSourceTest, FixedModeIsConstant) {
  ArmJointPublisherOptions o;
  o.motion.mode = "fixed";
  ArmJointSource source(o);
  ArmAngles a, b;
  std::string why;
  ASSERT_TRUE(source.AnglesAt(0.0, &a, &why));
  ASSERT_TRUE(source.AnglesAt(100.0, &b, &why));
  EXPECT_DOUBLE_EQ(a.upper_rad, b.upper_rad);
  EXPECT_NEAR(a.upper_rad, o.motion.fixed_angle_rad, 1e-12);
}

TEST(ArmJointSourceTest, EncoderModeNeedsFreshReadings) {
  ArmJointPublisherOptions o;
  o.motion.mode = "encoder";
  o.encoder_topic = "/arm/encoder";
  ASSERT_EQ(o.Validate(), "");
  ArmJointSource source(o);
  ArmAngles a;
  std::string why;
  EXPECT_FALSE(source.AnglesAt(1.0, &a, &why));
  EXPECT_NE(why.find("no encoder reading"), std::string::npos);
  ASSERT_TRUE(source.AddEncoderReading(1.0, 0.3, std::nan("")));
  ASSERT_TRUE(source.AnglesAt(1.2, &a, &why));
  EXPECT_NEAR(a.upper_rad, 0.3, 1e-12);
  EXPECT_NEAR(a.lower_rad, 0.3, 1e-12);
  EXPECT_FALSE(source.AnglesAt(2.0, &a, &why));
  EXPECT_NE(why.find("stale"), std::string::npos);
  EXPECT_FALSE(source.AddEncoderReading(0.5, 0.1, 0.1));  // time went backwards
  EXPECT_FALSE(source.AddEncoderReading(1.5, std::nan(""), 0.1));
  EXPECT_EQ(source.rejected_readings(), 2);
}

TEST(ArmJointSourceTest, ValidateNamesTheKey) {
  ArmJointPublisherOptions o;
  o.publish_rate_hz = 0.0;
  EXPECT_EQ(o.Validate(), "publish_rate_hz: must be in [1, 1000] (got 0)");
  o = ArmJointPublisherOptions();
  o.motion.mode = "encoder";
  EXPECT_EQ(o.Validate(), "encoder_topic: must be set when motion.mode is encoder");
  o.motion.mode = "spinning";
  EXPECT_NE(o.Validate().find("motion.mode: must be one of rotating|fixed|encoder"),
            std::string::npos);
}

TEST(ArmJointSourceTest, ShippedParamsFileListsEveryKey) {
  EXPECT_EQ(monitor_common::CheckParamsFile<ArmJointPublisherOptions>(
                std::string(MONITOR_PARAMS_DIR) + "/arm_joint_publisher.yaml"),
            "");
}

}  // namespace
}  // namespace monitor_description
