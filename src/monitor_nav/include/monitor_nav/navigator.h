// Goal navigation with an action-like interface (what move_base gives a ROS user): SetGoal()
// accepts or rejects a goal (no map, goal off the map, goal in an obstacle, no path), Update()
// runs one control step (costmap update from the scan, periodic replanning, pure pursuit, a turn
// to the goal heading, recovery) and returns the command for the safety layer; feedback() is the
// status, a message, the remaining distance and the recoveries so far; Cancel() stops. When the
// path ahead is blocked the navigator brakes, replans at once, and if that fails runs the recovery
// behaviours in order after blocked_wait_s: rotate in place (one turn, the scans clear the
// costmap), back off backoff_distance_m (when the rear is free), replan; after max_recoveries
// failed rounds of recovery the goal is aborted as blocked (as unreachable when the last replan
// found no path at all). Not thread-safe.
#ifndef MONITOR_NAV_NAVIGATOR_H_
#define MONITOR_NAV_NAVIGATOR_H_

#include <memory>
#include <string>
#include <vector>

#include "monitor_common/options.h"
#include "monitor_map/occupancy_grid.h"
#include "monitor_nav/costmap.h"
#include "monitor_nav/grid_planner.h"
#include "monitor_nav/path_follower.h"
#include "monitor_nav/route_follower.h"

namespace monitor_nav {

struct NavigatorOptions {
  double yaw_tolerance_rad = 0.10;   // goal heading reached within [rad]
  double replan_period_s = 2.0;      // replanning period while following [s], > 0
  double blocked_wait_s = 2.0;       // blocked longer than this: recovery [s]
  double rotate_speed_rad_s = 0.4;   // recovery turn on the spot [rad/s]
  double backoff_distance_m = 0.20;  // recovery back-off distance [m]
  double backoff_speed_m_s = 0.05;   // recovery back-off speed [m/s]
  int max_recoveries = 2;            // rounds of recovery before aborting, >= 0
  FootprintOptions footprint;
  ControllerOptions controller;
  CostmapOptions costmap;
  PlannerOptions planner;

  template <class V>
  void Visit(V& v) {
    v("yaw_tolerance_rad", yaw_tolerance_rad);
    v("replan_period_s", replan_period_s);
    v("blocked_wait_s", blocked_wait_s);
    v("rotate_speed_rad_s", rotate_speed_rad_s);
    v("backoff_distance_m", backoff_distance_m);
    v("backoff_speed_m_s", backoff_speed_m_s);
    v("max_recoveries", max_recoveries);
    v("footprint", footprint);
    v("controller", controller);
    v("costmap", costmap);
    v("planner", planner);
  }
  std::string Validate() const;
};

enum class NavStatus {
  kIdle,
  kActive,
  kRecovering,
  kSucceeded,
  kCanceled,
  kNoMap,
  kInvalidGoal,
  kGoalOffMap,
  kGoalInObstacle,
  kStartInObstacle,
  kUnreachable,
  kBlocked
};
const char* NavStatusName(NavStatus s);
// Succeeded, canceled or aborted (every status after kCanceled is an abort).
inline bool IsTerminal(NavStatus s) { return s >= NavStatus::kSucceeded; }

struct NavFeedback {
  NavStatus status = NavStatus::kIdle;
  std::string message;
  double remaining_m = 0.0;  // along the current plan [m]
  int recoveries = 0;
  int replans = 0;
};

class Navigator {
 public:
  explicit Navigator(const NavigatorOptions& options);

  void SetMap(const monitor_map::OccupancyGrid& map);
  bool has_map() const { return costmap_ != nullptr; }
  // Plans from `pose` to `goal`; returns the resulting status (kActive when accepted).
  NavStatus SetGoal(const Pose2d& goal, const Pose2d& pose);
  void Cancel();
  // One control step at t_s (scan: may have no rays). Returns the command for the safety layer.
  VelocityCommand Update(double t_s, const Pose2d& pose, const ScanMap& scan);
  void SetCurrentVelocity(const VelocityCommand& v);

  const NavFeedback& feedback() const { return feedback_; }
  const std::vector<Eigen::Vector2d>& plan() const { return follower_.path(); }
  const Costmap* costmap() const { return costmap_.get(); }

 private:
  enum class Phase { kFollow, kAlign, kRotate, kBackoff };
  NavStatus Replan(const Pose2d& pose);  // remembers the result in last_replan_
  NavStatus ReplanImpl(const Pose2d& pose);
  void Finish(NavStatus status, const std::string& message);

  NavigatorOptions options_;
  Footprint footprint_;
  GridPlanner planner_;
  PathFollower follower_;
  std::unique_ptr<Costmap> costmap_;
  NavFeedback feedback_;
  Pose2d goal_;
  Phase phase_ = Phase::kFollow;
  NavStatus last_replan_ = NavStatus::kActive;
  double last_t_s_ = -1.0, last_plan_s_ = -1.0, blocked_since_s_ = -1.0;
  double rotated_rad_ = 0.0, last_yaw_ = 0.0;
  Eigen::Vector2d backoff_start_ = Eigen::Vector2d::Zero();
  VelocityCommand current_;
};

}  // namespace monitor_nav

#endif  // MONITOR_NAV_NAVIGATOR_H_
