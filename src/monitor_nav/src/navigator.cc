#include "monitor_nav/navigator.h"

#include <algorithm>
#include <cmath>

namespace monitor_nav {

std::string NavigatorOptions::Validate() const {
  return monitor_common::Check()
      .InRange("yaw_tolerance_rad", yaw_tolerance_rad, 1e-3, M_PI)
      .Positive("replan_period_s", replan_period_s)
      .NonNegative("blocked_wait_s", blocked_wait_s)
      .Positive("rotate_speed_rad_s", rotate_speed_rad_s)
      .NonNegative("backoff_distance_m", backoff_distance_m)
      .Positive("backoff_speed_m_s", backoff_speed_m_s)
      .That(max_recoveries >= 0, "max_recoveries", "must be >= 0")
      .Nested("footprint", footprint.Validate())
      .Nested("controller", controller.Validate())
      .Nested("costmap", costmap.Validate())
      .Nested("planner", planner.Validate())
      .That(costmap.inflation_radius_m >= Footprint(footprint).inscribed_radius_m(),
            "costmap.inflation_radius_m", "must be >= the footprint's inscribed radius")
      .error();
}

const char* NavStatusName(NavStatus s) {
  switch (s) {
    case NavStatus::kIdle:
      return "idle";
    case NavStatus::kActive:
      return "active";
    case NavStatus::kRecovering:
      return "recovering";
    case NavStatus::kSucceeded:
      return "succeeded";
    case NavStatus::kCanceled:
      return "canceled";
    case NavStatus::kNoMap:
      return "aborted: no map";
    case NavStatus::kInvalidGoal:
      return "rejected: goal is not finite";
    case NavStatus::kGoalOffMap:
      return "rejected: goal off the map";
    case NavStatus::kGoalInObstacle:
      return "rejected: goal in an obstacle";
    case NavStatus::kStartInObstacle:
      return "aborted: robot in an obstacle";
    case NavStatus::kUnreachable:
      return "aborted: goal unreachable";
    case NavStatus::kBlocked:
      return "aborted: path blocked";
  }
  return "?";
}

Navigator::Navigator(const NavigatorOptions& options)
    : options_(options),
      footprint_(options.footprint),
      planner_(options.planner),
      follower_(options.controller, footprint_) {}

void Navigator::SetMap(const monitor_map::OccupancyGrid& map) {
  costmap_ = std::make_unique<Costmap>(map, options_.costmap, footprint_.inscribed_radius_m());
  // A new map invalidates the plan: replan at the next update.
  last_plan_s_ = -1e9;
}

void Navigator::Finish(NavStatus status, const std::string& message) {
  feedback_.status = status;
  feedback_.message = message;
  follower_.ClearPath();
  phase_ = Phase::kFollow;
}

NavStatus Navigator::Replan(const Pose2d& pose) {
  last_replan_ = ReplanImpl(pose);
  return last_replan_;
}

NavStatus Navigator::ReplanImpl(const Pose2d& pose) {
  ++feedback_.replans;
  const PlanResult r = planner_.Plan(*costmap_, pose.position(), goal_.position());
  switch (r.status) {
    case PlanStatus::kOk: {
      std::vector<Eigen::Vector2d> path = r.path_map;
      path.front() = pose.position();
      if (r.path_map.size() > 1 && costmap_->CostAt(goal_.position()) < Costmap::kInscribed) {
        path.back() = goal_.position();
      }
      follower_.SetPath(path, options_.controller.max_linear_m_s);
      follower_.SetCurrentVelocity(current_);
      feedback_.remaining_m = r.length_m;
      return NavStatus::kActive;
    }
    case PlanStatus::kStartOffMap:
    case PlanStatus::kStartInObstacle:
      return NavStatus::kStartInObstacle;
    case PlanStatus::kGoalOffMap:
      return NavStatus::kGoalOffMap;
    case PlanStatus::kGoalInObstacle:
      return NavStatus::kGoalInObstacle;
    case PlanStatus::kNoPath:
      return NavStatus::kUnreachable;
  }
  return NavStatus::kUnreachable;
}

NavStatus Navigator::SetGoal(const Pose2d& goal, const Pose2d& pose) {
  feedback_ = NavFeedback();
  phase_ = Phase::kFollow;
  blocked_since_s_ = -1.0;
  if (!std::isfinite(goal.x_m) || !std::isfinite(goal.y_m) || !std::isfinite(goal.yaw_rad)) {
    Finish(NavStatus::kInvalidGoal, NavStatusName(NavStatus::kInvalidGoal));
    return feedback_.status;
  }
  if (!costmap_) {
    Finish(NavStatus::kNoMap, NavStatusName(NavStatus::kNoMap));
    return feedback_.status;
  }
  goal_ = goal;
  const NavStatus s = Replan(pose);
  if (s != NavStatus::kActive) {
    Finish(s, NavStatusName(s));
    return s;
  }
  feedback_.status = NavStatus::kActive;
  feedback_.message = "following a path of " + std::to_string(feedback_.remaining_m) + " m";
  last_plan_s_ = last_t_s_;
  return feedback_.status;
}

void Navigator::Cancel() {
  if (!IsTerminal(feedback_.status) && feedback_.status != NavStatus::kIdle) {
    Finish(NavStatus::kCanceled, "canceled");
  }
}

void Navigator::SetCurrentVelocity(const VelocityCommand& v) {
  current_ = v;
  // Only a stop resets the controller's acceleration ramp (see RouteFollower).
  if (v.v_m_s == 0.0 && v.w_rad_s == 0.0) follower_.SetCurrentVelocity(v);
}

VelocityCommand Navigator::Update(double t_s, const Pose2d& pose, const ScanMap& scan) {
  const double dt = last_t_s_ < 0.0 ? 0.1 : std::clamp(t_s - last_t_s_, 1e-3, 0.5);
  last_t_s_ = t_s;
  if (costmap_ && !scan.ends_map.empty()) {
    costmap_->UpdateFromScan(scan.origin_map, scan.ends_map, scan.hit);
    costmap_->Inflate();
  }
  const NavStatus st = feedback_.status;
  if (st != NavStatus::kActive && st != NavStatus::kRecovering) return VelocityCommand();
  if (!costmap_) {
    Finish(NavStatus::kNoMap, NavStatusName(NavStatus::kNoMap));
    return VelocityCommand();
  }
  VelocityCommand cmd;
  switch (phase_) {
    case Phase::kRotate: {
      rotated_rad_ += std::fabs(WrapAngle(pose.yaw_rad - last_yaw_));
      last_yaw_ = pose.yaw_rad;
      if (rotated_rad_ < 2.0 * M_PI) {
        cmd.w_rad_s = options_.rotate_speed_rad_s;
        return cmd;
      }
      // Turned once: back off if the rear is free, else replan.
      const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
      const Pose2d back{pose.x_m - c * options_.backoff_distance_m,
                        pose.y_m - s * options_.backoff_distance_m, pose.yaw_rad};
      if (options_.backoff_distance_m > 0.0 && !follower_.PoseInCollision(*costmap_, back)) {
        phase_ = Phase::kBackoff;
        backoff_start_ = pose.position();
        feedback_.message = "recovery: backing off";
        cmd.v_m_s = -options_.backoff_speed_m_s;
        return cmd;
      }
      phase_ = Phase::kFollow;
      last_plan_s_ = -1e9;
      break;
    }
    case Phase::kBackoff:
      if ((pose.position() - backoff_start_).norm() < options_.backoff_distance_m) {
        cmd.v_m_s = -options_.backoff_speed_m_s;
        return cmd;
      }
      phase_ = Phase::kFollow;
      last_plan_s_ = -1e9;
      break;
    case Phase::kAlign: {
      const double err = WrapAngle(goal_.yaw_rad - pose.yaw_rad);
      if (std::fabs(err) <= options_.yaw_tolerance_rad) {
        Finish(NavStatus::kSucceeded, "goal reached");
        return VelocityCommand();
      }
      cmd.w_rad_s =
          std::clamp(options_.controller.heading_gain * err, -options_.controller.max_angular_rad_s,
                     options_.controller.max_angular_rad_s);
      return cmd;
    }
    case Phase::kFollow:
      break;
  }

  if (t_s - last_plan_s_ >= options_.replan_period_s) {
    last_plan_s_ = t_s;
    const NavStatus s = Replan(pose);
    if (s != NavStatus::kActive && s != NavStatus::kUnreachable) {
      Finish(s, NavStatusName(s));
      return VelocityCommand();
    }
    if (s == NavStatus::kUnreachable) follower_.ClearPath();
  }
  const FollowOutput out = follower_.Step(pose, dt, costmap_.get());
  feedback_.remaining_m = out.remaining_m;
  if (out.status == FollowStatus::kGoalReached) {
    phase_ = Phase::kAlign;
    feedback_.message = "aligning with the goal heading";
    return out.command;
  }
  if (out.status == FollowStatus::kFollowing) {
    blocked_since_s_ = -1.0;
    feedback_.status = NavStatus::kActive;
    return out.command;
  }
  // Blocked (or no path after a failed replan): replan now, then recover after the wait.
  if (blocked_since_s_ < 0.0) {
    blocked_since_s_ = t_s;
    if (Replan(pose) == NavStatus::kActive) {
      last_plan_s_ = t_s;
      const double ahead =
          follower_.FirstBlocked(*costmap_, 0.0, options_.controller.obstacle_check_m);
      if (ahead < 0.0) return out.command;
    }
  }
  if (t_s - blocked_since_s_ >= options_.blocked_wait_s) {
    if (feedback_.recoveries >= options_.max_recoveries) {
      Finish(NavStatus::kBlocked,
             "path blocked after " + std::to_string(feedback_.recoveries) + " recoveries");
      return VelocityCommand();
    }
    ++feedback_.recoveries;
    feedback_.status = NavStatus::kRecovering;
    feedback_.message = "recovery: rotating in place";
    phase_ = Phase::kRotate;
    rotated_rad_ = 0.0;
    last_yaw_ = pose.yaw_rad;
    blocked_since_s_ = -1.0;
  }
  return out.command;
}

}  // namespace monitor_nav
