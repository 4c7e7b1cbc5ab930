#include "monitor_sim/motion.h"

#include <algorithm>
#include <cmath>

#include "monitor_common/robot_geometry.h"

namespace monitor_sim {

using monitor_common::Check;

std::string MotionOptions::Validate() const {
  return Check()
      .Positive("max_speed_m_s", max_speed_m_s)
      .Positive("max_accel_m_s2", max_accel_m_s2)
      .Positive("max_yaw_rate_rad_s", max_yaw_rate_rad_s)
      .Positive("max_yaw_accel_rad_s2", max_yaw_accel_rad_s2)
      .InRange("lookahead_m", lookahead_m, 0.05, 5.0)
      .InRange("wander_std_m", wander_std_m, 0.0, 0.2)
      .Positive("wander_time_s", wander_time_s)
      .InRange("step_s", step_s, 1e-4, 0.1)
      .error();
}

BaseState IntegrateStep(const BaseState& s, double v_cmd, double w_cmd, double dt,
                        const MotionOptions& o) {
  BaseState n = s;
  v_cmd = std::clamp(v_cmd, -o.max_speed_m_s, o.max_speed_m_s);
  w_cmd = std::clamp(w_cmd, -o.max_yaw_rate_rad_s, o.max_yaw_rate_rad_s);
  n.v_m_s = s.v_m_s + std::clamp(v_cmd - s.v_m_s, -o.max_accel_m_s2 * dt, o.max_accel_m_s2 * dt);
  n.w_rad_s = s.w_rad_s + std::clamp(w_cmd - s.w_rad_s, -o.max_yaw_accel_rad_s2 * dt,
                                     o.max_yaw_accel_rad_s2 * dt);
  const double dth = n.w_rad_s * dt;
  if (std::abs(dth) < 1e-9) {
    n.x_m += n.v_m_s * dt * std::cos(s.yaw_rad + 0.5 * dth);
    n.y_m += n.v_m_s * dt * std::sin(s.yaw_rad + 0.5 * dth);
  } else {
    const double r = n.v_m_s / n.w_rad_s;
    n.x_m += r * (std::sin(s.yaw_rad + dth) - std::sin(s.yaw_rad));
    n.y_m -= r * (std::cos(s.yaw_rad + dth) - std::cos(s.yaw_rad));
  }
  n.yaw_rad = monitor_common::WrapAngle(s.yaw_rad + dth);
  n.t_s = s.t_s + dt;
  return n;
}

RouteFollower::RouteFollower(const Route& route, const MotionOptions& options, unsigned seed)
    : route_(route), options_(options), rng_(seed) {
  const auto& w = route_.waypoints_m;
  cumulative_m_.push_back(0.0);
  for (size_t i = 0; i < w.size(); ++i) {
    cumulative_m_.push_back(cumulative_m_.back() + (w[(i + 1) % w.size()] - w[i]).norm());
  }
  perimeter_m_ = cumulative_m_.back();
  total_length_m_ = perimeter_m_ * route_.rounds;
  const Eigen::Vector2d t = TangentAt(0.0);
  state_.x_m = w[0].x();
  state_.y_m = w[0].y();
  state_.yaw_rad = std::atan2(t.y(), t.x());
}

Eigen::Vector2d RouteFollower::PointAt(double s) const {
  const auto& w = route_.waypoints_m;
  double u = std::fmod(s, perimeter_m_);
  if (u < 0.0) u += perimeter_m_;
  const size_t i =
      std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), u) - cumulative_m_.begin() - 1;
  const size_t k = std::min(i, w.size() - 1);
  const double len = cumulative_m_[k + 1] - cumulative_m_[k];
  return w[k] + (w[(k + 1) % w.size()] - w[k]) * ((u - cumulative_m_[k]) / len);
}

Eigen::Vector2d RouteFollower::TangentAt(double s) const {
  return (PointAt(s + 1e-3) - PointAt(s)).normalized();
}

double RouteFollower::Project(const Eigen::Vector2d& p) const {
  double best_s = s_m_, best_d = 1e18;
  for (double s = s_m_ - 0.1; s <= s_m_ + 0.5; s += 0.005) {
    const double d = (PointAt(s) - p).squaredNorm();
    if (d < best_d) best_d = d, best_s = s;
  }
  return std::max(s_m_, best_s);
}

int RouteFollower::round() const {
  return std::min(route_.rounds - 1, static_cast<int>(s_m_ / perimeter_m_));
}

void RouteFollower::Step() {
  const double dt = options_.step_s;
  if (finished_) {
    state_.t_s += dt;
    state_.v_m_s = state_.w_rad_s = 0.0;
    return;
  }
  const Eigen::Vector2d p(state_.x_m, state_.y_m);
  s_m_ = Project(p);
  const double remaining = total_length_m_ - s_m_;
  // Lateral wander: Ornstein-Uhlenbeck offset of the tracked line.
  const double a = std::exp(-dt / options_.wander_time_s);
  std::normal_distribution<double> n01(0.0, 1.0);
  wander_m_ = a * wander_m_ + options_.wander_std_m * std::sqrt(1.0 - a * a) * n01(rng_);
  const double s_target = std::min(s_m_ + options_.lookahead_m, total_length_m_);
  const Eigen::Vector2d tangent = TangentAt(s_target);
  const Eigen::Vector2d target =
      PointAt(s_target) + wander_m_ * Eigen::Vector2d(-tangent.y(), tangent.x());
  const Eigen::Vector2d d = target - p;
  const double c = std::cos(state_.yaw_rad), sn = std::sin(state_.yaw_rad);
  const double x_local = c * d.x() + sn * d.y(), y_local = -sn * d.x() + c * d.y();
  const double l2 = std::max(1e-6, x_local * x_local + y_local * y_local);
  const double curvature = 2.0 * y_local / l2;
  double v = std::min(route_.speed_m_s,
                      std::sqrt(2.0 * options_.max_accel_m_s2 * std::max(0.0, remaining)));
  // Slow down in sharp turns so the yaw-rate limit keeps the robot on the route.
  v = std::min(v, options_.max_yaw_rate_rad_s / std::max(1e-6, std::abs(curvature)));
  if (x_local < 0.0) v = 0.0;  // target behind: turn in place
  state_ =
      IntegrateStep(state_, v, v > 0.0 ? v * curvature : (y_local >= 0 ? 0.5 : -0.5), dt, options_);
  if (remaining < 0.01) {
    finished_ = true;
    state_.v_m_s = state_.w_rad_s = 0.0;
  }
}

DriveModel::DriveModel(const BaseState& start, const MotionOptions& options)
    : options_(options), state_(start) {}

void DriveModel::SetCommand(double v, double w) { v_cmd_ = v, w_cmd_ = w; }

void DriveModel::Step() {
  state_ = IntegrateStep(state_, v_cmd_, w_cmd_, options_.step_s, options_);
}

}  // namespace monitor_sim
