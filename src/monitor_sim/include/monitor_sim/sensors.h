// Odometry and LIDAR sensor models, fed with the ground-truth base motion. Each model owns its
// seeded RNG (deterministic, not thread-safe).
//  - T265Model: visual-inertial tracking camera: integrates the true body-frame increments with a
//    per-run scale error (1-2 %, random sign), a heading random walk, white jitter, rare small
//    position jumps (relocalization) and episodes of low confidence during which the drift grows
//    `low_confidence_drift_factor` times faster. Pose of base_link in the odometry frame, which
//    starts at the true start pose.
//  - WheelOdomModel: encoder odometry with per-run wheel radius / separation errors and per-step
//    slip noise proportional to each wheel's travel, plus rare slip events.
//  - LidarModel: YDLIDAR G2, 360 deg ray casting of the world footprint from the laser pose, range
//    noise growing with range, dropouts, min/max range (no-returns are +inf).
#ifndef MONITOR_SIM_SENSORS_H_
#define MONITOR_SIM_SENSORS_H_

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "monitor_common/options.h"
#include "monitor_sim/motion.h"
#include "monitor_sim/world.h"

namespace monitor_sim {

// Planar pose estimate of an odometry source.
struct OdomEstimate {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0, yaw_rad = 0.0;
  double v_m_s = 0.0, w_rad_s = 0.0;  // body velocities as the sensor measures them
  int confidence = 3;                 // T265 tracker confidence: 3 high, 1 low
  Eigen::Isometry3d Pose() const;
};

struct T265Options {
  double rate_hz = 200.0;                         // output rate [Hz]
  double scale_error_min = 0.01;                  // |scale error| lower bound (fraction)
  double scale_error_max = 0.02;                  // |scale error| upper bound (fraction)
  double heading_random_walk_rad_sqrt_s = 0.002;  // yaw random walk [rad/sqrt(s)]
  double position_jitter_m = 0.002;               // white position noise std [m]
  double jump_rate_hz = 0.01;                     // mean rate of position jumps [1/s]
  double jump_std_m = 0.03;                       // jump size std per axis [m]
  double low_confidence_rate_hz = 0.01;           // mean rate of low-confidence episodes [1/s]
  double low_confidence_duration_s = 2.0;         // episode length [s]
  double low_confidence_drift_factor = 5.0;       // drift multiplier during an episode

  template <class V>
  void Visit(V& v) {
    v("rate_hz", rate_hz);
    v("scale_error_min", scale_error_min);
    v("scale_error_max", scale_error_max);
    v("heading_random_walk_rad_sqrt_s", heading_random_walk_rad_sqrt_s);
    v("position_jitter_m", position_jitter_m);
    v("jump_rate_hz", jump_rate_hz);
    v("jump_std_m", jump_std_m);
    v("low_confidence_rate_hz", low_confidence_rate_hz);
    v("low_confidence_duration_s", low_confidence_duration_s);
    v("low_confidence_drift_factor", low_confidence_drift_factor);
  }
  std::string Validate() const;
};

class T265Model {
 public:
  T265Model(const T265Options& options, const BaseState& start, unsigned seed);
  // Feeds the true state at the sensor's sample time; returns the estimate.
  OdomEstimate Update(const BaseState& truth);
  double scale() const { return scale_; }

 private:
  T265Options options_;
  std::mt19937_64 rng_;
  double scale_;
  BaseState last_;
  OdomEstimate est_;
  double drift_x_ = 0.0, drift_y_ = 0.0;
  double low_until_s_ = -1.0;
};

struct WheelOdomOptions {
  double rate_hz = 50.0;               // output rate [Hz]
  double wheel_separation_m = 0.50;    // nominal separation used by the odometry [m]
  double radius_error_std = 0.004;     // per-run relative error of each wheel radius
  double separation_error_std = 0.01;  // per-run relative error of the effective separation
  double slip_std = 0.02;              // per-step wheel travel noise, relative to the travel
  double slip_event_rate_hz = 0.02;    // rare slips [1/s]
  double slip_event_fraction = 0.3;    // travel lost by a wheel in a slip event (fraction)

  template <class V>
  void Visit(V& v) {
    v("rate_hz", rate_hz);
    v("wheel_separation_m", wheel_separation_m);
    v("radius_error_std", radius_error_std);
    v("separation_error_std", separation_error_std);
    v("slip_std", slip_std);
    v("slip_event_rate_hz", slip_event_rate_hz);
    v("slip_event_fraction", slip_event_fraction);
  }
  std::string Validate() const;
};

class WheelOdomModel {
 public:
  WheelOdomModel(const WheelOdomOptions& options, const BaseState& start, unsigned seed);
  OdomEstimate Update(const BaseState& truth);

 private:
  WheelOdomOptions options_;
  std::mt19937_64 rng_;
  double k_left_, k_right_, k_separation_;
  BaseState last_;
  OdomEstimate est_;
};

struct LidarOptions {
  double rate_hz = 10.0;              // scan rate, 5..12 Hz for the G2 [Hz]
  int beams = 720;                    // beams per 360 deg scan
  double range_min_m = 0.12;          // [m]
  double range_max_m = 16.0;          // [m]
  double range_noise_m = 0.01;        // range noise std at 0 m [m]
  double range_noise_per_m = 0.002;   // additional std per metre of range
  double dropout_probability = 0.01;  // beams with no return

  template <class V>
  void Visit(V& v) {
    v("rate_hz", rate_hz);
    v("beams", beams);
    v("range_min_m", range_min_m);
    v("range_max_m", range_max_m);
    v("range_noise_m", range_noise_m);
    v("range_noise_per_m", range_noise_per_m);
    v("dropout_probability", dropout_probability);
  }
  std::string Validate() const;
};

struct LaserScan {
  double t_s = 0.0;
  double angle_min_rad = -M_PI;  // first beam, in laser_link
  double angle_increment_rad = 0.0;
  std::vector<float> ranges_m;  // +inf: no return
};

class LidarModel {
 public:
  LidarModel(const LidarOptions& options, const World& world, unsigned seed);
  // Scan from the laser pose in the world (planar part used); noise-free when `noise` is false.
  LaserScan Scan(double t_s, const Eigen::Isometry3d& T_world_laser, bool noise = true);

 private:
  LidarOptions options_;
  const World& world_;
  std::mt19937_64 rng_;
};

}  // namespace monitor_sim

#endif  // MONITOR_SIM_SENSORS_H_
