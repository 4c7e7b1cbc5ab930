#include "monitor_vo/odometry_fusion.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace monitor_vo {
namespace {

// A robot driving a circle of radius 2 m at 0.2 m/s; the T265 reads its speed 4 % too high and its
// yaw rate with a bias; the wheels are noisy; vision gives the pose at 10 Hz.
class FusionSim {
 public:
  explicit FusionSim(unsigned seed) : rng_(seed) {}
  static constexpr double kSpeed = 0.2, kYawRate = 0.1;
  static Eigen::Vector3d TruePose(double t) {
    const double yaw = kYawRate * t;
    return {kSpeed / kYawRate * std::sin(yaw), kSpeed / kYawRate * (1 - std::cos(yaw)), yaw};
  }
  // Runs from t0 to t1; vision off in [vision_off0, vision_off1).
  void Run(OdometryFusion* f, double t0, double t1, double vision_off0 = 1e9,
           double vision_off1 = 1e9, bool t265 = true) {
    std::normal_distribution<double> n(0.0, 1.0);
    bool new_segment = true;
    for (int k = static_cast<int>(std::lround(t0 * 200)); k < std::lround(t1 * 200); ++k) {
      const double t = k / 200.0;
      if (t265)
        f->AddT265Twist(t, 1.04 * kSpeed + 0.01 * n(rng_), kYawRate + 0.02 + 0.005 * n(rng_), 3);
      if (k % 4 == 0) f->AddWheelTwist(t, kSpeed + 0.02 * n(rng_), kYawRate + 0.03 * n(rng_));
      if (k % 20 == 0) {
        if (t >= vision_off0 && t < vision_off1) {
          new_segment = true;  // vision re-initializes after the outage: a new world
          continue;
        }
        // Vision world: rotated and shifted relative to odom, and shifted again after each reset.
        if (new_segment) ++new_segment_count_;
        const Eigen::Vector3d p = TruePose(t);
        const double a = new_segment_count_ * 0.5, c = std::cos(a), s = std::sin(a);
        const Eigen::Vector3d q(c * p.x() - s * p.y() + new_segment_count_, s * p.x() + c * p.y(),
                                p.z() + a);
        f->AddVisualPose(t, q.x() + 0.003 * n(rng_), q.y() + 0.003 * n(rng_),
                         q.z() + 0.003 * n(rng_), new_segment);
        new_segment = false;
      }
    }
  }
  int new_segment_count_ = 0;

 private:
  std::mt19937 rng_;
};

double PositionError(const OdometryFusion& f, double t) {
  const Eigen::Vector3d p = FusionSim::TruePose(t);
  return std::hypot(f.state()(0) - p.x(), f.state()(1) - p.y());
}

TEST(OdometryFusionTest, EstimatesT265ScaleAndBiasAndTracksThePose) {
  OdometryFusion f{OdometryFusionOptions()};
  FusionSim sim(7);
  sim.Run(&f, 0.0, 60.0);
  EXPECT_LT(PositionError(f, f.time()), 0.02);
  EXPECT_NEAR(f.state()(5), 1.04, 0.01);
  EXPECT_NEAR(f.state()(6), 0.02, 0.005);
  EXPECT_GT(f.counters().visual_used, 500);
}

TEST(OdometryFusionTest, VisionOutageCarriesOnAndReanchorsWithoutAJump) {
  OdometryFusion f{OdometryFusionOptions()};
  FusionSim sim(8);
  sim.Run(&f, 0.0, 30.0);
  sim.Run(&f, 30.0, 45.0, 30.0, 45.0);  // 15 s without vision: T265 + wheels
  const double error_after_outage = PositionError(f, f.time());
  EXPECT_LT(error_after_outage, 0.05);  // 3 m driven, the scale and bias were learned
  const Eigen::Vector3d before(f.state()(0), f.state()(1), f.state()(2));
  sim.Run(&f, 45.0, 45.2);  // vision is back in a new world
  const Eigen::Vector3d after(f.state()(0), f.state()(1), f.state()(2));
  EXPECT_LT((after - before).head<2>().norm(), 0.06);  // 0.2 s of motion, no jump
  EXPECT_GE(f.counters().visual_segments, 2);
  sim.Run(&f, 45.2, 60.0);
  EXPECT_LT(PositionError(f, f.time()), error_after_outage + 0.02);
}

TEST(OdometryFusionTest, LowConfidenceDropsAndGlitchesAreGated) {
  OdometryFusion f{OdometryFusionOptions()};
  FusionSim sim(9);
  sim.Run(&f, 0.0, 10.0);
  EXPECT_EQ(f.counters().visual_gated, 0);
  EXPECT_EQ(f.counters().t265_gated, 0);
  EXPECT_EQ(f.counters().wheel_gated, 0);
  EXPECT_FALSE(f.AddT265Twist(10.0, 0.2, 0.1, 0));  // tracking lost
  EXPECT_EQ(f.counters().t265_dropped, 1);
  const Eigen::Vector3d before(f.state()(0), f.state()(1), f.state()(2));
  EXPECT_FALSE(f.AddT265Twist(10.001, 25.0, 0.1, 3));  // a T265 jump
  EXPECT_EQ(f.counters().t265_gated, 1);
  EXPECT_FALSE(f.AddVisualPose(10.002, 100.0, 100.0, 0.0, false));  // a visual jump
  EXPECT_EQ(f.counters().visual_gated, 1);
  const Eigen::Vector3d after(f.state()(0), f.state()(1), f.state()(2));
  EXPECT_LT((after - before).norm(), 0.01);
  EXPECT_TRUE(f.AddT265Twist(10.005, 0.21, 0.12, 1));  // low confidence: used, with more noise
  EXPECT_EQ(f.counters().t265_low_confidence, 1);
}

TEST(OdometryFusionTest, WheelsAloneKeepGoingAndTimeLoopResets) {
  OdometryFusion f{OdometryFusionOptions()};
  FusionSim sim(10);
  sim.Run(&f, 0.0, 5.0, 0.0, 1e9, /*t265=*/false);
  EXPECT_LT(PositionError(f, f.time()), 0.1);
  EXPECT_GT(f.counters().wheel_used, 200);
  EXPECT_TRUE(f.AddWheelTwist(f.time() - 0.2, 0.2, 0.1));   // late, within max_delay_s: used
  EXPECT_FALSE(f.AddWheelTwist(f.time() - 0.8, 0.2, 0.1));  // older than max_delay_s: dropped
  EXPECT_EQ(f.counters().too_old, 1);
  EXPECT_TRUE(f.AddWheelTwist(2.0, 0.2, 0.1));  // 3 s back: a bag loop resets the filter
  EXPECT_EQ(f.counters().resets, 1);
  EXPECT_NEAR(f.state()(0), 0.0, 1e-9);
}

TEST(OdometryFusionTest, PredictedStateExtrapolates) {
  OdometryFusion f{OdometryFusionOptions()};
  FusionSim sim(11);
  sim.Run(&f, 0.0, 5.0);
  const auto x = f.PredictedState(f.time() + 1.0);
  EXPECT_NEAR(std::hypot(x(0) - f.state()(0), x(1) - f.state()(1)), 0.2, 0.02);
}

}  // namespace
}  // namespace monitor_vo
