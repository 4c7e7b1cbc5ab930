#include "monitor_vo/rgbd_odometry.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "synthetic_scene.h"

namespace monitor_vo {
namespace {

using testing::RenderedFrame;
using testing::RenderRoom;
using testing::SmoothMotion;

double AngleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

class RgbdOdometryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    poses_ = new std::vector<Eigen::Isometry3d>(SmoothMotion(12));
    frames_ = new std::vector<RenderedFrame>();
    for (const auto& T : *poses_) frames_->push_back(RenderRoom(CameraOptions(), T));
  }
  static void TearDownTestSuite() {
    delete poses_;
    delete frames_;
  }
  static std::vector<Eigen::Isometry3d>* poses_;
  static std::vector<RenderedFrame>* frames_;
  CameraOptions camera_;
  RgbdOdometryOptions options_;
};
std::vector<Eigen::Isometry3d>* RgbdOdometryTest::poses_ = nullptr;
std::vector<RenderedFrame>* RgbdOdometryTest::frames_ = nullptr;

TEST_F(RgbdOdometryTest, RecoversKnownMotion) {
  RgbdOdometry odometry(camera_, options_);
  for (size_t i = 0; i < frames_->size(); ++i) {
    const OdometryResult r =
        odometry.Process(10.0 + i / 30.0, (*frames_)[i].bgr, (*frames_)[i].depth16);
    ASSERT_EQ(r.state, i == 0 ? TrackingState::kInitializing : TrackingState::kOk)
        << "frame " << i << ": " << r.message;
    const Eigen::Isometry3d err = (*poses_)[i].inverse() * r.T_world_cam;
    EXPECT_LT(err.translation().norm(), 0.005) << "frame " << i;
    EXPECT_LT(AngleDeg(err.linear()), 0.2) << "frame " << i;
    if (i > 0) {
      EXPECT_GE(r.inliers, options_.min_inliers);
      EXPECT_GT(r.features, 100);
    }
  }
}

TEST_F(RgbdOdometryTest, MotionPriorIsUsedAndFrame32FDepthWorks) {
  RgbdOdometry odometry(camera_, options_);
  for (size_t i = 0; i < frames_->size(); ++i) {
    cv::Mat depth_m;
    (*frames_)[i].depth16.convertTo(depth_m, CV_32F, 1.0 / camera_.depth_scale);
    Eigen::Isometry3d prior =
        i > 0 ? (*poses_)[i - 1].inverse() * (*poses_)[i] : Eigen::Isometry3d::Identity();
    const OdometryResult r =
        odometry.Process(10.0 + i / 30.0, (*frames_)[i].bgr, depth_m, i > 0 ? &prior : nullptr);
    ASSERT_TRUE(r.pose_valid()) << r.message;
    EXPECT_LT(((*poses_)[i].inverse() * r.T_world_cam).translation().norm(), 0.005);
  }
}

TEST_F(RgbdOdometryTest, PriorThatDisagreesIsAJumpNotAGoodPose) {
  RgbdOdometry odometry(camera_, options_);
  ASSERT_EQ(odometry.Process(1.0, (*frames_)[0].bgr, (*frames_)[0].depth16).state,
            TrackingState::kInitializing);
  Eigen::Isometry3d wrong = Eigen::Isometry3d::Identity();
  wrong.translation() << 0.5, 0, 0;  // a T265 jump
  const OdometryResult r =
      odometry.Process(1.033, (*frames_)[1].bgr, (*frames_)[1].depth16, &wrong);
  EXPECT_NE(r.state, TrackingState::kOk);
  EXPECT_FALSE(r.message.empty());
}

TEST_F(RgbdOdometryTest, TexturelessFramesAreLostThenVisionReinitializes) {
  options_.lost_frames_before_reset = 2;
  RgbdOdometry odometry(camera_, options_);
  ASSERT_EQ(odometry.Process(1.0, (*frames_)[0].bgr, (*frames_)[0].depth16).state,
            TrackingState::kInitializing);
  const cv::Mat blank((*frames_)[0].bgr.size(), CV_8UC3, cv::Scalar(128, 128, 128));
  for (int k = 0; k < 3; ++k) {
    const OdometryResult r = odometry.Process(1.1 + 0.1 * k, blank, (*frames_)[1].depth16);
    EXPECT_EQ(r.state, TrackingState::kLost);
    EXPECT_NE(r.message.find("features"), std::string::npos) << r.message;
  }
  EXPECT_EQ(odometry.map_size(), 0u);
  EXPECT_EQ(odometry.Process(1.5, (*frames_)[2].bgr, (*frames_)[2].depth16).state,
            TrackingState::kInitializing);
  EXPECT_EQ(odometry.Process(1.55, (*frames_)[3].bgr, (*frames_)[3].depth16).state,
            TrackingState::kOk);
}

TEST_F(RgbdOdometryTest, ZeroAndNanDepthCannotStartAMap) {
  RgbdOdometry odometry(camera_, options_);
  const cv::Mat zero((*frames_)[0].depth16.size(), CV_16UC1, cv::Scalar(0));
  OdometryResult r = odometry.Process(1.0, (*frames_)[0].bgr, zero);
  EXPECT_EQ(r.state, TrackingState::kLost);
  EXPECT_NE(r.message.find("valid depth"), std::string::npos) << r.message;
  const cv::Mat nan((*frames_)[0].depth16.size(), CV_32FC1, cv::Scalar(std::nan("")));
  r = odometry.Process(1.1, (*frames_)[0].bgr, nan);
  EXPECT_EQ(r.state, TrackingState::kLost);
  EXPECT_EQ(odometry.Process(1.2, (*frames_)[0].bgr, (*frames_)[0].depth16).state,
            TrackingState::kInitializing);
}

TEST_F(RgbdOdometryTest, BadSizesEncodingsAndTimesAreInvalidInput) {
  RgbdOdometry odometry(camera_, options_);
  const RenderedFrame& f = (*frames_)[0];
  cv::Mat small;
  cv::resize(f.depth16, small, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  EXPECT_EQ(odometry.Process(1.0, f.bgr, small).state, TrackingState::kInvalidInput);
  const cv::Mat wrong_type(f.bgr.size(), CV_16UC3, cv::Scalar(0));
  EXPECT_EQ(odometry.Process(1.0, wrong_type, f.depth16).state, TrackingState::kInvalidInput);
  EXPECT_EQ(odometry.Process(1.0, f.bgr, cv::Mat()).state, TrackingState::kInvalidInput);
  EXPECT_EQ(odometry.Process(std::nan(""), f.bgr, f.depth16).state, TrackingState::kInvalidInput);
  ASSERT_EQ(odometry.Process(5.0, f.bgr, f.depth16).state, TrackingState::kInitializing);
  const OdometryResult back = odometry.Process(4.9, (*frames_)[1].bgr, (*frames_)[1].depth16);
  EXPECT_EQ(back.state, TrackingState::kInvalidInput);
  EXPECT_NE(back.message.find("time"), std::string::npos);
  // A bag looping (time back by more than time_reset_s): a new map, not an error.
  EXPECT_EQ(odometry.Process(1.0, f.bgr, f.depth16).state, TrackingState::kInitializing);
}

TEST_F(RgbdOdometryTest, LocalMapStaysBounded) {
  options_.max_map_points = 300;
  options_.keyframe_translation_m = 0.001;  // a keyframe every frame
  RgbdOdometry odometry(camera_, options_);
  for (size_t i = 0; i < frames_->size(); ++i) {
    const OdometryResult r = odometry.Process(i / 30.0, (*frames_)[i].bgr, (*frames_)[i].depth16);
    ASSERT_TRUE(r.pose_valid()) << r.message;
    EXPECT_LE(odometry.map_size(), 300u);
  }
}

TEST(RgbdOdometryOptionsTest, ValidateNamesTheKey) {
  RgbdOdometryOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.max_depth_m = 0.1;
  EXPECT_NE(o.Validate().find("max_depth_m"), std::string::npos);
  o = RgbdOdometryOptions();
  o.refinement.huber_px = -1;
  EXPECT_NE(o.Validate().find("refinement.huber_px"), std::string::npos);
}

}  // namespace
}  // namespace monitor_vo
