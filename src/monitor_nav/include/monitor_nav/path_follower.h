// Local controller: pure pursuit along a polyline path (map frame) within speed and acceleration
// limits, with an obstacle check of the footprint placed on the path ahead. The look-ahead point is
// the path point lookahead_m of arc length beyond the robot's projection on the path, shifted
// sideways by the lateral offset (positive to the left of the path direction); the route follower
// sets that offset to hold the measured distance to a shelf. Heading errors above
// rotate_in_place_rad make the robot turn on the spot. Near the end the speed scales down, and the
// goal counts as reached within goal_tolerance_m of the end point (or once the end point is behind
// the robot and within twice that). The projection only moves forward along the path, so a path
// that doubles back is followed in order. Not thread-safe.
#ifndef MONITOR_NAV_PATH_FOLLOWER_H_
#define MONITOR_NAV_PATH_FOLLOWER_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor_common/options.h"
#include "monitor_nav/costmap.h"
#include "monitor_nav/footprint.h"
#include "monitor_nav/safety_layer.h"

namespace monitor_nav {

// Planar pose of base_link in the map frame.
struct Pose2d {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  Eigen::Vector2d position() const { return {x_m, y_m}; }
};

// Wraps an angle to (-pi, pi].
double WrapAngle(double a);

struct ControllerOptions {
  double lookahead_m = 0.35;              // pure-pursuit look-ahead distance [m], > 0
  double max_linear_m_s = 0.30;           // |v| limit [m/s]
  double max_angular_rad_s = 0.8;         // |w| limit [rad/s]
  double max_linear_accel_m_s2 = 0.3;     // |dv/dt| limit [m/s^2]
  double max_angular_accel_rad_s2 = 1.5;  // |dw/dt| limit [rad/s^2]
  double rotate_in_place_rad = 0.6;       // heading error above which the robot turns on the spot
  double heading_gain = 2.0;              // yaw-rate gain of the turn on the spot [1/s]
  double goal_tolerance_m = 0.03;         // end of path reached within this distance [m]
  double goal_slowdown_m = 0.30;          // speed ramps down over this distance to the end [m]
  double min_linear_m_s = 0.02;           // speed floor while driving (avoids stalling) [m/s]
  double obstacle_check_m = 0.60;         // path length ahead checked for obstacles [m], >= 0
  double collision_margin_m = 0.0;        // added to the footprint in the obstacle check [m]

  template <class V>
  void Visit(V& v) {
    v("lookahead_m", lookahead_m);
    v("max_linear_m_s", max_linear_m_s);
    v("max_angular_rad_s", max_angular_rad_s);
    v("max_linear_accel_m_s2", max_linear_accel_m_s2);
    v("max_angular_accel_rad_s2", max_angular_accel_rad_s2);
    v("rotate_in_place_rad", rotate_in_place_rad);
    v("heading_gain", heading_gain);
    v("goal_tolerance_m", goal_tolerance_m);
    v("goal_slowdown_m", goal_slowdown_m);
    v("min_linear_m_s", min_linear_m_s);
    v("obstacle_check_m", obstacle_check_m);
    v("collision_margin_m", collision_margin_m);
  }
  std::string Validate() const;
};

enum class FollowStatus { kFollowing, kGoalReached, kBlocked, kNoPath };
const char* FollowStatusName(FollowStatus s);

struct FollowOutput {
  VelocityCommand command;
  FollowStatus status = FollowStatus::kNoPath;
  double remaining_m = 0.0;    // path length from the projection to the end [m]
  double cross_track_m = 0.0;  // signed distance of the robot to the (offset) path, left > 0 [m]
  double blocked_at_m = -1.0;  // arc length of the first blocked path pose, -1 when none [m]
};

class PathFollower {
 public:
  PathFollower(const ControllerOptions& options, const Footprint& footprint);

  // A new path (>= 1 point) driven at speed_m_s (clamped to max_linear_m_s). Keeps the current
  // velocities (for the acceleration limits).
  void SetPath(const std::vector<Eigen::Vector2d>& path_map, double speed_m_s);
  void ClearPath();
  void SetLateralOffset(double offset_m) { lateral_offset_m_ = offset_m; }
  double lateral_offset_m() const { return lateral_offset_m_; }
  // Moves the projection to the point of the whole path nearest to p (after a detour).
  void Relocate(const Eigen::Vector2d& p);
  // The velocities the base is executing (after the safety layer), for the acceleration limits.
  void SetCurrentVelocity(const VelocityCommand& v) { last_ = v; }

  // One control step of dt_s. costmap: may be null (no obstacle check). A blocked path gives a
  // braking command (within the deceleration limit) and kBlocked.
  FollowOutput Step(const Pose2d& pose, double dt_s, const Costmap* costmap);

  // True when the footprint (grown by collision_margin_m) at `pose` covers the centre of a lethal
  // cell: its boundary is sampled at half the cell size, and a lethal cell under the base_link
  // origin counts too.
  bool PoseInCollision(const Costmap& costmap, const Pose2d& pose) const;
  // Arc length of the first path pose between from_m and to_m that is in collision, -1 if none.
  double FirstBlocked(const Costmap& costmap, double from_m, double to_m) const;

  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  double progress_m() const { return progress_m_; }
  double length_m() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  // Point and unit tangent at arc length s (clamped to the path).
  Eigen::Vector2d PointAt(double s) const;
  Eigen::Vector2d TangentAt(double s) const;
  // Arc length of the projection of p on the path, searched from `from_m` onwards.
  double Project(const Eigen::Vector2d& p, double from_m) const;

 private:
  VelocityCommand Limit(const VelocityCommand& target, double dt_s) const;

  ControllerOptions options_;
  Footprint footprint_;
  mutable std::vector<Eigen::Vector2d> perimeter_;  // of the grown footprint, per resolution
  mutable double perimeter_res_ = -1.0;
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> cumulative_;
  double speed_m_s_ = 0.0, progress_m_ = 0.0, lateral_offset_m_ = 0.0;
  VelocityCommand last_;
};

}  // namespace monitor_nav

#endif  // MONITOR_NAV_PATH_FOLLOWER_H_
