#include "monitor_vo/odometry_fusion.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace monitor_vo {

namespace {

double Wrap(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}

// a (+) b for planar poses (x, y, yaw).
Eigen::Vector3d Compose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return {a.x() + c * b.x() - s * b.y(), a.y() + s * b.x() + c * b.y(), Wrap(a.z() + b.z())};
}

Eigen::Vector3d Inverse(const Eigen::Vector3d& a) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return {-c * a.x() - s * a.y(), s * a.x() - c * a.y(), Wrap(-a.z())};
}

constexpr int kConsecutiveGatedBeforeReanchor = 3;

}  // namespace

std::string OdometryFusionOptions::Validate() const {
  return monitor_common::Check()
      .Positive("accel_noise_m_s2", accel_noise_m_s2)
      .Positive("yaw_accel_noise_rad_s2", yaw_accel_noise_rad_s2)
      .NonNegative("scale_drift_per_sqrt_s", scale_drift_per_sqrt_s)
      .NonNegative("bias_drift_rad_s_per_sqrt_s", bias_drift_rad_s_per_sqrt_s)
      .Positive("t265_speed_std_m_s", t265_speed_std_m_s)
      .Positive("t265_yaw_rate_std_rad_s", t265_yaw_rate_std_rad_s)
      .That(t265_low_confidence_factor >= 1, "t265_low_confidence_factor", "must be >= 1")
      .Positive("wheel_speed_std_m_s", wheel_speed_std_m_s)
      .Positive("wheel_yaw_rate_std_rad_s", wheel_yaw_rate_std_rad_s)
      .Positive("visual_position_std_m", visual_position_std_m)
      .Positive("visual_yaw_std_rad", visual_yaw_std_rad)
      .Positive("initial_scale_std", initial_scale_std)
      .Positive("initial_bias_std_rad_s", initial_bias_std_rad_s)
      .Positive("gate_chi2", gate_chi2)
      .NonNegative("max_delay_s", max_delay_s)
      .Positive("reset_on_time_jump_s", reset_on_time_jump_s)
      .error();
}

OdometryFusion::OdometryFusion(const OdometryFusionOptions& options) : options_(options) {
  Reset(0.0);
  initialized_ = false;
}

void OdometryFusion::Reset(double t_s) {
  x_.setZero();
  x_(5) = 1.0;
  P_.setZero();
  P_.diagonal() << 1e-9, 1e-9, 1e-9, 1.0, 1.0, std::pow(options_.initial_scale_std, 2),
      std::pow(options_.initial_bias_std_rad_s, 2);
  t_ = t_s;
  have_vision_offset_ = false;
  history_.clear();
  history_.emplace_back(t_, x_);
  initialized_ = true;
}

void OdometryFusion::Predict(double dt, State* x, Covariance* P) const {
  if (dt <= 0) return;
  const double yaw = (*x)(2), v = (*x)(3), w = (*x)(4);
  const double c = std::cos(yaw), s = std::sin(yaw);
  Covariance F = Covariance::Identity();
  F(0, 2) = -v * s * dt;
  F(0, 3) = c * dt;
  F(1, 2) = v * c * dt;
  F(1, 3) = s * dt;
  F(2, 4) = dt;
  (*x)(0) += v * c * dt;
  (*x)(1) += v * s * dt;
  (*x)(2) = Wrap(yaw + w * dt);
  if (P) {
    Covariance Q = Covariance::Zero();
    Q(0, 0) = Q(1, 1) = 1e-8 * dt;
    Q(3, 3) = std::pow(options_.accel_noise_m_s2, 2) * dt;
    Q(4, 4) = std::pow(options_.yaw_accel_noise_rad_s2, 2) * dt;
    Q(5, 5) = std::pow(options_.scale_drift_per_sqrt_s, 2) * dt;
    Q(6, 6) = std::pow(options_.bias_drift_rad_s_per_sqrt_s, 2) * dt;
    *P = F * *P * F.transpose() + Q;
  }
}

bool OdometryFusion::PrepareTime(double t_s, bool* delayed) {
  *delayed = false;
  if (!std::isfinite(t_s)) return false;
  if (!initialized_) {
    Reset(t_s);
    return true;
  }
  if (t_s < t_ - options_.reset_on_time_jump_s) {
    ++counters_.resets;
    Reset(t_s);
    return true;
  }
  if (t_s < t_) {
    if (t_ - t_s > options_.max_delay_s) {
      ++counters_.too_old;
      return false;
    }
    *delayed = true;
    return true;
  }
  Predict(t_s - t_, &x_, &P_);
  t_ = t_s;
  return true;
}

const OdometryFusion::State& OdometryFusion::StateAt(double t_s) const {
  for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
    if (it->first <= t_s) return it->second;
  }
  return history_.front().second;
}

template <int M>
bool OdometryFusion::Update(const Eigen::Matrix<double, M, 1>& innovation,
                            const Eigen::Matrix<double, M, 7>& H,
                            const Eigen::Matrix<double, M, M>& R) {
  const Eigen::Matrix<double, M, M> S = H * P_ * H.transpose() + R;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  if (ldlt.info() != Eigen::Success) return false;
  const double chi2 = innovation.dot(ldlt.solve(innovation));
  if (!(chi2 <= options_.gate_chi2)) return false;
  const Eigen::Matrix<double, 7, M> K =
      P_ * H.transpose() * ldlt.solve(Eigen::Matrix<double, M, M>::Identity());
  x_ += K * innovation;
  x_(2) = Wrap(x_(2));
  const Covariance I_KH = Covariance::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();  // Joseph form
  history_.emplace_back(t_, x_);
  while (history_.size() > 2 && history_.front().first < t_ - 2.0 * options_.max_delay_s - 0.1) {
    history_.pop_front();
  }
  return true;
}

bool OdometryFusion::AddT265Twist(double t_s, double speed_m_s, double yaw_rate_rad_s,
                                  int confidence) {
  if (confidence <= 0 || !std::isfinite(speed_m_s) || !std::isfinite(yaw_rate_rad_s)) {
    ++counters_.t265_dropped;
    return false;
  }
  bool delayed;
  if (!PrepareTime(t_s, &delayed)) return false;
  double factor = 1.0;
  if (confidence == 1) factor = options_.t265_low_confidence_factor;
  if (confidence == 2) factor = std::sqrt(options_.t265_low_confidence_factor);
  if (confidence < 3) ++counters_.t265_low_confidence;
  Eigen::Matrix<double, 2, 7> H = Eigen::Matrix<double, 2, 7>::Zero();
  H(0, 3) = x_(5);
  H(0, 5) = x_(3);
  H(1, 4) = 1.0;
  H(1, 6) = 1.0;
  const Eigen::Vector2d innovation(speed_m_s - x_(5) * x_(3), yaw_rate_rad_s - (x_(4) + x_(6)));
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
  R(0, 0) = std::pow(options_.t265_speed_std_m_s * factor, 2);
  R(1, 1) = std::pow(options_.t265_yaw_rate_std_rad_s * factor, 2);
  if (!Update<2>(innovation, H, R)) {
    ++counters_.t265_gated;
    return false;
  }
  ++counters_.t265_used;
  return true;
}

bool OdometryFusion::AddWheelTwist(double t_s, double speed_m_s, double yaw_rate_rad_s) {
  if (!std::isfinite(speed_m_s) || !std::isfinite(yaw_rate_rad_s)) {
    ++counters_.wheel_gated;
    return false;
  }
  bool delayed;
  if (!PrepareTime(t_s, &delayed)) return false;
  Eigen::Matrix<double, 2, 7> H = Eigen::Matrix<double, 2, 7>::Zero();
  H(0, 3) = 1.0;
  H(1, 4) = 1.0;
  const Eigen::Vector2d innovation(speed_m_s - x_(3), yaw_rate_rad_s - x_(4));
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
  R(0, 0) = std::pow(options_.wheel_speed_std_m_s, 2);
  R(1, 1) = std::pow(options_.wheel_yaw_rate_std_rad_s, 2);
  if (!Update<2>(innovation, H, R)) {
    ++counters_.wheel_gated;
    return false;
  }
  ++counters_.wheel_used;
  return true;
}

bool OdometryFusion::AddVisualPose(double t_s, double x_m, double y_m, double yaw_rad,
                                   bool new_segment) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(yaw_rad)) {
    ++counters_.visual_gated;
    return false;
  }
  bool delayed;
  if (!PrepareTime(t_s, &delayed)) return false;
  const State& at = delayed ? StateAt(t_s) : x_;
  const Eigen::Vector3d pose_odom(at(0), at(1), at(2));
  const Eigen::Vector3d pose_vision(x_m, y_m, Wrap(yaw_rad));
  if (new_segment || !have_vision_offset_ ||
      consecutive_visual_gated_ >= kConsecutiveGatedBeforeReanchor) {
    vision_offset_ = Compose(pose_odom, Inverse(pose_vision));
    have_vision_offset_ = true;
    consecutive_visual_gated_ = 0;
    ++counters_.visual_segments;
    return false;
  }
  const Eigen::Vector3d z = Compose(vision_offset_, pose_vision);
  Eigen::Vector3d innovation = z - pose_odom;
  innovation.z() = Wrap(innovation.z());
  Eigen::Matrix<double, 3, 7> H = Eigen::Matrix<double, 3, 7>::Zero();
  H.leftCols<3>().setIdentity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  R(0, 0) = R(1, 1) = std::pow(options_.visual_position_std_m, 2);
  R(2, 2) = std::pow(options_.visual_yaw_std_rad, 2);
  if (!Update<3>(innovation, H, R)) {
    ++counters_.visual_gated;
    ++consecutive_visual_gated_;
    return false;
  }
  consecutive_visual_gated_ = 0;
  ++counters_.visual_used;
  return true;
}

OdometryFusion::State OdometryFusion::PredictedState(double t_s) const {
  State x = x_;
  if (t_s > t_) Predict(t_s - t_, &x, nullptr);
  return x;
}

}  // namespace monitor_vo
