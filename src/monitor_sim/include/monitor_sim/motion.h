// Motion of the simulated differential-drive base, stepped in time. Two modes:
//  - RouteFollower: follows the scenario's closed route for its number of rounds at the route speed
//    with a pure-pursuit controller (smooth turns at the corners), then stops; a slow
//    Ornstein-Uhlenbeck wander of the tracked line (seeded) stands for real tracking error.
//  - DriveModel: integrates a commanded (v, w) (e.g. /cmd_vel) with speed and acceleration limits.
// Both integrate the unicycle model exactly over each step (arc), so the pose is the one a
// differential drive with those wheel speeds would reach. Not thread-safe.
#ifndef MONITOR_SIM_MOTION_H_
#define MONITOR_SIM_MOTION_H_

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor_common/options.h"
#include "monitor_sim/scenario.h"

namespace monitor_sim {

struct BaseState {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;  // base_link in the world
  double v_m_s = 0.0, w_rad_s = 0.0;           // body velocities
};

struct MotionOptions {
  double max_speed_m_s = 0.5;         // |v| limit [m/s]
  double max_accel_m_s2 = 0.3;        // |dv/dt| limit [m/s^2]
  double max_yaw_rate_rad_s = 1.0;    // |w| limit [rad/s]
  double max_yaw_accel_rad_s2 = 1.5;  // |dw/dt| limit [rad/s^2]
  double lookahead_m = 0.40;          // route mode: pure-pursuit look-ahead distance [m]
  double wander_std_m = 0.01;         // route mode: std of the lateral tracking wander [m]
  double wander_time_s = 5.0;         // route mode: correlation time of the wander [s]
  double step_s = 0.005;              // integration step [s]

  template <class V>
  void Visit(V& v) {
    v("max_speed_m_s", max_speed_m_s);
    v("max_accel_m_s2", max_accel_m_s2);
    v("max_yaw_rate_rad_s", max_yaw_rate_rad_s);
    v("max_yaw_accel_rad_s2", max_yaw_accel_rad_s2);
    v("lookahead_m", lookahead_m);
    v("wander_std_m", wander_std_m);
    v("wander_time_s", wander_time_s);
    v("step_s", step_s);
  }
  std::string Validate() const;
};

// One exact unicycle step with the limits of `options` applied to the commanded velocities.
BaseState IntegrateStep(const BaseState& s, double v_cmd, double w_cmd, double dt_s,
                        const MotionOptions& options);

class RouteFollower {
 public:
  RouteFollower(const Route& route, const MotionOptions& options, unsigned seed);
  // Advances by options.step_s.
  void Step();
  bool finished() const { return finished_; }
  const BaseState& state() const { return state_; }
  double path_length_m() const { return total_length_m_; }
  double progress_m() const { return s_m_; }
  int round() const;  // 0-based round being driven

 private:
  Eigen::Vector2d PointAt(double s) const;
  Eigen::Vector2d TangentAt(double s) const;
  double Project(const Eigen::Vector2d& p) const;

  Route route_;
  MotionOptions options_;
  std::mt19937 rng_;
  std::vector<double> cumulative_m_;  // arc length at each waypoint, last = perimeter
  double perimeter_m_ = 0.0, total_length_m_ = 0.0, s_m_ = 0.0, wander_m_ = 0.0;
  BaseState state_;
  bool finished_ = false;
};

class DriveModel {
 public:
  DriveModel(const BaseState& start, const MotionOptions& options);
  void SetCommand(double v_m_s, double w_rad_s);
  void Step();  // by options.step_s
  const BaseState& state() const { return state_; }

 private:
  MotionOptions options_;
  BaseState state_;
  double v_cmd_ = 0.0, w_cmd_ = 0.0;
};

}  // namespace monitor_sim

#endif  // MONITOR_SIM_MOTION_H_
