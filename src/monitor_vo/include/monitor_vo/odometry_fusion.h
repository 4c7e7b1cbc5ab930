// Planar (3-DoF) odometry fusion of the ground robot: an extended Kalman filter over
//   x = [x_m, y_m, yaw_rad, v_m_s, yaw_rate_rad_s, t265_scale, t265_yaw_rate_bias_rad_s]
// in the odom frame, with a constant-velocity motion model. Inputs, all of base_link:
//  - T265 twist (forward speed, yaw rate) with its tracker confidence: measures s * v and
//    yaw_rate + bias, so the T265's drifting scale and heading (a yaw-rate bias) are estimated
//    rather than integrated; confidence 0 drops the sample, 1 and 2 inflate its noise.
//  - wheel twist (forward speed, yaw rate).
//  - visual poses (x, y, yaw of base_link in the odometry's own world frame): absolute measurements
//    through an offset T_odom_vision that is set when a new visual segment starts (first pose, or
//    after the visual odometry re-initialized), so a re-initialization never moves the output.
// Every measurement passes a chi-square gate on its innovation (a T265 or wheel glitch or a visual
// jump is rejected and counted). Measurements older than the filter time by less than
// max_delay_s are applied against the state stored at their time (a lag-compensated update);
// older ones are dropped. A time going backwards by more than reset_on_time_jump_s resets the
// filter (a bag looping).
//
// Why an EKF rather than a sliding window: the state is 7-dimensional, the models are nearly linear
// once the heading is known, the output is needed at the T265's 200 Hz with a bounded cost per
// sample, and relinearising past states buys little when the visual measurements are absolute.
//
// Thread safety: none.
#ifndef MONITOR_VO_ODOMETRY_FUSION_H_
#define MONITOR_VO_ODOMETRY_FUSION_H_

#include <deque>
#include <string>

#include <Eigen/Core>

#include "monitor_common/options.h"

namespace monitor_vo {

struct OdometryFusionOptions {
  double accel_noise_m_s2 = 0.5;              // process noise of the forward speed [m/s^2/sqrt(Hz)]
  double yaw_accel_noise_rad_s2 = 1.0;        // process noise of the yaw rate [rad/s^2/sqrt(Hz)]
  double scale_drift_per_sqrt_s = 1e-3;       // random walk of the T265 scale [1/sqrt(s)]
  double bias_drift_rad_s_per_sqrt_s = 1e-4;  // random walk of the T265 yaw-rate bias
  double t265_speed_std_m_s = 0.02;           // T265 forward speed noise at high confidence [m/s]
  double t265_yaw_rate_std_rad_s = 0.01;      // T265 yaw rate noise at high confidence [rad/s]
  double t265_low_confidence_factor = 10;     // noise multiplier at confidence 1 (2: its sqrt)
  double wheel_speed_std_m_s = 0.03;          // wheel forward speed noise [m/s]
  double wheel_yaw_rate_std_rad_s = 0.05;     // wheel yaw rate noise [rad/s]
  double visual_position_std_m = 0.01;        // visual position noise [m]
  double visual_yaw_std_rad = 0.01;           // visual heading noise [rad]
  double initial_scale_std = 0.05;            // prior std of the T265 scale
  double initial_bias_std_rad_s = 0.01;       // prior std of the T265 yaw-rate bias [rad/s]
  double gate_chi2 = 16.0;                    // innovation gate (chi-square, per measurement)
  double max_delay_s = 0.5;                   // older measurements are dropped [s]
  double reset_on_time_jump_s = 1.0;          // time going back by more resets the filter [s]

  template <class V>
  void Visit(V& v) {
    v("accel_noise_m_s2", accel_noise_m_s2);
    v("yaw_accel_noise_rad_s2", yaw_accel_noise_rad_s2);
    v("scale_drift_per_sqrt_s", scale_drift_per_sqrt_s);
    v("bias_drift_rad_s_per_sqrt_s", bias_drift_rad_s_per_sqrt_s);
    v("t265_speed_std_m_s", t265_speed_std_m_s);
    v("t265_yaw_rate_std_rad_s", t265_yaw_rate_std_rad_s);
    v("t265_low_confidence_factor", t265_low_confidence_factor);
    v("wheel_speed_std_m_s", wheel_speed_std_m_s);
    v("wheel_yaw_rate_std_rad_s", wheel_yaw_rate_std_rad_s);
    v("visual_position_std_m", visual_position_std_m);
    v("visual_yaw_std_rad", visual_yaw_std_rad);
    v("initial_scale_std", initial_scale_std);
    v("initial_bias_std_rad_s", initial_bias_std_rad_s);
    v("gate_chi2", gate_chi2);
    v("max_delay_s", max_delay_s);
    v("reset_on_time_jump_s", reset_on_time_jump_s);
  }
  std::string Validate() const;
};

struct FusionCounters {
  int t265_used = 0, t265_low_confidence = 0, t265_dropped = 0, t265_gated = 0;
  int wheel_used = 0, wheel_gated = 0;
  int visual_used = 0, visual_gated = 0, visual_segments = 0;
  int too_old = 0, resets = 0;
};

class OdometryFusion {
 public:
  using State = Eigen::Matrix<double, 7, 1>;
  using Covariance = Eigen::Matrix<double, 7, 7>;

  explicit OdometryFusion(const OdometryFusionOptions& options);

  // Each returns true when the measurement was used. confidence: T265 tracker confidence 0..3.
  bool AddT265Twist(double t_s, double speed_m_s, double yaw_rate_rad_s, int confidence);
  bool AddWheelTwist(double t_s, double speed_m_s, double yaw_rate_rad_s);
  // Pose of base_link in the visual odometry's world; new_segment: the visual odometry started a
  // new map (its world changed), the pose only re-anchors the offset.
  bool AddVisualPose(double t_s, double x_m, double y_m, double yaw_rad, bool new_segment);

  // State extrapolated to t_s (>= time()) without changing the filter.
  State PredictedState(double t_s) const;
  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  double time() const { return t_; }
  bool initialized() const { return initialized_; }
  const FusionCounters& counters() const { return counters_; }

 private:
  bool PrepareTime(double t_s, bool* delayed);
  void Predict(double dt, State* x, Covariance* P) const;
  template <int M>
  bool Update(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, 7>& H,
              const Eigen::Matrix<double, M, M>& R);
  void Reset(double t_s);
  const State& StateAt(double t_s) const;

  OdometryFusionOptions options_;
  State x_;
  Covariance P_;
  double t_ = 0.0;
  bool initialized_ = false;
  bool have_vision_offset_ = false;
  Eigen::Vector3d vision_offset_ = Eigen::Vector3d::Zero();  // T_odom_vision as (x, y, yaw)
  int consecutive_visual_gated_ = 0;  // re-anchor after a few gated visual poses in a row
  std::deque<std::pair<double, State>> history_;
  FusionCounters counters_;
};

}  // namespace monitor_vo

#endif  // MONITOR_VO_ODOMETRY_FUSION_H_
