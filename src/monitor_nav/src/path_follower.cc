#include "monitor_nav/path_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace monitor_nav {

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

std::string ControllerOptions::Validate() const {
  return monitor_common::Check()
      .Positive("lookahead_m", lookahead_m)
      .Positive("max_linear_m_s", max_linear_m_s)
      .Positive("max_angular_rad_s", max_angular_rad_s)
      .Positive("max_linear_accel_m_s2", max_linear_accel_m_s2)
      .Positive("max_angular_accel_rad_s2", max_angular_accel_rad_s2)
      .InRange("rotate_in_place_rad", rotate_in_place_rad, 0.05, M_PI)
      .Positive("heading_gain", heading_gain)
      .Positive("goal_tolerance_m", goal_tolerance_m)
      .NonNegative("goal_slowdown_m", goal_slowdown_m)
      .InRange("min_linear_m_s", min_linear_m_s, 0.0, max_linear_m_s)
      .NonNegative("obstacle_check_m", obstacle_check_m)
      .NonNegative("collision_margin_m", collision_margin_m)
      .error();
}

const char* FollowStatusName(FollowStatus s) {
  switch (s) {
    case FollowStatus::kFollowing:
      return "following";
    case FollowStatus::kGoalReached:
      return "goal reached";
    case FollowStatus::kBlocked:
      return "blocked";
    case FollowStatus::kNoPath:
      return "no path";
  }
  return "?";
}

PathFollower::PathFollower(const ControllerOptions& options, const Footprint& footprint)
    : options_(options), footprint_(footprint) {}

void PathFollower::SetPath(const std::vector<Eigen::Vector2d>& path, double speed_m_s) {
  path_.clear();
  cumulative_.clear();
  for (const auto& p : path) {
    if (!p.allFinite()) continue;
    if (!path_.empty() && (p - path_.back()).norm() < 1e-9) continue;
    cumulative_.push_back(path_.empty() ? 0.0 : cumulative_.back() + (p - path_.back()).norm());
    path_.push_back(p);
  }
  speed_m_s_ = std::clamp(speed_m_s, 0.0, options_.max_linear_m_s);
  progress_m_ = 0.0;
}

void PathFollower::ClearPath() {
  path_.clear();
  cumulative_.clear();
  progress_m_ = 0.0;
}

Eigen::Vector2d PathFollower::PointAt(double s) const {
  if (path_.size() == 1) return path_[0];
  s = std::clamp(s, 0.0, cumulative_.back());
  const size_t i = std::min<size_t>(
      std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin(),
      path_.size() - 1);
  const size_t a = i - 1;
  const double len = cumulative_[i] - cumulative_[a];
  return path_[a] + (path_[i] - path_[a]) * ((s - cumulative_[a]) / len);
}

Eigen::Vector2d PathFollower::TangentAt(double s) const {
  if (path_.size() < 2) return Eigen::Vector2d::UnitX();
  s = std::clamp(s, 0.0, cumulative_.back());
  const size_t i = std::min<size_t>(
      std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin(),
      path_.size() - 1);
  return (path_[i] - path_[i - 1]).normalized();
}

double PathFollower::Project(const Eigen::Vector2d& p, double from_m) const {
  if (path_.size() < 2) return 0.0;
  // Searches the segments from `from_m` up to a window ahead, so that a path passing near itself
  // (a closed loop) does not make the projection jump.
  const double window_m = std::max(1.0, 4.0 * options_.lookahead_m);
  double best_s = from_m, best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < path_.size(); ++i) {
    if (cumulative_[i] < from_m) continue;
    if (cumulative_[i - 1] > from_m + window_m) break;
    const Eigen::Vector2d a = path_[i - 1], ab = path_[i] - a;
    const double len = cumulative_[i] - cumulative_[i - 1];
    double t = std::clamp((p - a).dot(ab) / (len * len), 0.0, 1.0);
    double s = cumulative_[i - 1] + t * len;
    if (s < from_m) {
      s = from_m;
      t = (s - cumulative_[i - 1]) / len;
    }
    const double d = (a + ab * t - p).norm();
    if (d < best_d) {
      best_d = d;
      best_s = s;
    }
  }
  return best_s;
}

void PathFollower::Relocate(const Eigen::Vector2d& p) {
  double best_s = 0.0, best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < path_.size(); ++i) {
    const Eigen::Vector2d a = path_[i - 1], ab = path_[i] - a;
    const double len = cumulative_[i] - cumulative_[i - 1];
    const double t = std::clamp((p - a).dot(ab) / (len * len), 0.0, 1.0);
    const double d = (a + ab * t - p).norm();
    if (d < best_d) {
      best_d = d;
      best_s = cumulative_[i - 1] + t * len;
    }
  }
  progress_m_ = best_s;
}

bool PathFollower::PoseInCollision(const Costmap& costmap, const Pose2d& pose) const {
  const double res = costmap.grid().resolution_m;
  if (perimeter_res_ != res) {
    // Grown rectangle: the same footprint with the margin added to the padding.
    const double m = options_.collision_margin_m;
    FootprintOptions grown;
    grown.length_m = 2.0 * (footprint_.half_length_m() + m);
    grown.width_m = 2.0 * (footprint_.half_width_m() + m);
    grown.center_offset_x_m = footprint_.center_x_m();
    grown.padding_m = 0.0;
    perimeter_ = Footprint(grown).Perimeter(0.5 * res);
    // Interior points too, so that an obstacle wholly under the footprint is found.
    for (double x = -grown.length_m / 2 + res; x < grown.length_m / 2; x += res) {
      for (double y = -grown.width_m / 2 + res; y < grown.width_m / 2; y += res) {
        perimeter_.push_back({grown.center_offset_x_m + x, y});
      }
    }
    perimeter_res_ = res;
  }
  if (costmap.CostAt(pose.position()) == Costmap::kLethal) return true;
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  for (const auto& q : perimeter_) {
    const Eigen::Vector2d p(pose.x_m + c * q.x() - s * q.y(), pose.y_m + s * q.x() + c * q.y());
    if (costmap.CostAt(p) == Costmap::kLethal) return true;
  }
  return false;
}

double PathFollower::FirstBlocked(const Costmap& costmap, double from_m, double to_m) const {
  if (path_.empty()) return -1.0;
  const double step = std::max(0.5 * costmap.grid().resolution_m, 0.02);
  to_m = std::min(to_m, length_m());
  for (double s = from_m; s <= to_m + 1e-9; s += step) {
    const Eigen::Vector2d p = PointAt(s), t = TangentAt(s);
    const Eigen::Vector2d n(-t.y(), t.x());
    const Eigen::Vector2d q = p + n * lateral_offset_m_;
    if (PoseInCollision(costmap, {q.x(), q.y(), std::atan2(t.y(), t.x())})) return s;
  }
  return -1.0;
}

VelocityCommand PathFollower::Limit(const VelocityCommand& target, double dt) const {
  VelocityCommand out;
  const double dv = options_.max_linear_accel_m_s2 * dt;
  const double dw = options_.max_angular_accel_rad_s2 * dt;
  out.v_m_s = std::clamp(target.v_m_s, last_.v_m_s - dv, last_.v_m_s + dv);
  out.w_rad_s = std::clamp(target.w_rad_s, last_.w_rad_s - dw, last_.w_rad_s + dw);
  out.v_m_s = std::clamp(out.v_m_s, -options_.max_linear_m_s, options_.max_linear_m_s);
  out.w_rad_s = std::clamp(out.w_rad_s, -options_.max_angular_rad_s, options_.max_angular_rad_s);
  return out;
}

FollowOutput PathFollower::Step(const Pose2d& pose, double dt_s, const Costmap* costmap) {
  FollowOutput out;
  if (path_.empty() || !std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) ||
      !std::isfinite(pose.yaw_rad)) {
    out.status = FollowStatus::kNoPath;
    out.command = Limit(VelocityCommand(), dt_s);
    last_ = out.command;
    return out;
  }
  const Eigen::Vector2d p = pose.position();
  progress_m_ = Project(p, progress_m_);
  const double length = length_m();
  out.remaining_m = length - progress_m_;
  const Eigen::Vector2d tangent = TangentAt(progress_m_);
  const Eigen::Vector2d normal(-tangent.y(), tangent.x());
  const Eigen::Vector2d foot = PointAt(progress_m_) + normal * lateral_offset_m_;
  out.cross_track_m = (p - foot).dot(normal);

  // End point (with the offset of the last segment) in base_link.
  const Eigen::Vector2d end_t = TangentAt(length);
  const Eigen::Vector2d end = path_.back() + Eigen::Vector2d(-end_t.y(), end_t.x()) *
                                                 (path_.size() > 1 ? lateral_offset_m_ : 0.0);
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  auto to_base = [&](const Eigen::Vector2d& q) {
    const Eigen::Vector2d d = q - p;
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  const Eigen::Vector2d end_base = to_base(end);
  const double end_dist = end_base.norm();
  if (end_dist < options_.goal_tolerance_m ||
      (end_base.x() < 0.0 && end_dist < 2.0 * options_.goal_tolerance_m) ||
      (path_.size() > 1 && out.remaining_m < 1e-6 && end_base.x() < 0.0)) {
    out.status = FollowStatus::kGoalReached;
    out.remaining_m = 0.0;
    out.command = Limit(VelocityCommand(), dt_s);
    last_ = out.command;
    return out;
  }

  if (costmap && options_.obstacle_check_m > 0.0) {
    out.blocked_at_m = FirstBlocked(*costmap, progress_m_, progress_m_ + options_.obstacle_check_m);
    if (out.blocked_at_m >= 0.0) {
      out.status = FollowStatus::kBlocked;
      out.command = Limit(VelocityCommand(), dt_s);
      last_ = out.command;
      return out;
    }
  }

  // Look-ahead point on the offset path.
  Eigen::Vector2d target;
  if (path_.size() == 1 || progress_m_ + options_.lookahead_m >= length) {
    target = end;
  } else {
    const double sl = progress_m_ + options_.lookahead_m;
    const Eigen::Vector2d t = TangentAt(sl);
    target = PointAt(sl) + Eigen::Vector2d(-t.y(), t.x()) * lateral_offset_m_;
  }
  const Eigen::Vector2d tb = to_base(target);
  const double alpha = std::atan2(tb.y(), tb.x());
  VelocityCommand want;
  if (std::fabs(alpha) > options_.rotate_in_place_rad) {
    want.w_rad_s = std::clamp(options_.heading_gain * alpha, -options_.max_angular_rad_s,
                              options_.max_angular_rad_s);
  } else {
    const double d2 = std::max(tb.squaredNorm(), 1e-6);
    const double kappa = 2.0 * tb.y() / d2;
    double v = speed_m_s_;
    if (options_.goal_slowdown_m > 0.0) {
      v *= std::min(1.0, std::max(end_dist, 0.0) / options_.goal_slowdown_m);
    }
    // Slower in tight turns and when not yet facing the path.
    v *= std::max(0.0, std::cos(alpha));
    if (std::fabs(kappa) > 1e-9) v = std::min(v, options_.max_angular_rad_s / std::fabs(kappa));
    v = std::max(v, std::min(options_.min_linear_m_s, speed_m_s_));
    want.v_m_s = v;
    want.w_rad_s = kappa * v;
  }
  out.status = FollowStatus::kFollowing;
  out.command = Limit(want, dt_s);
  last_ = out.command;
  return out;
}

}  // namespace monitor_nav
