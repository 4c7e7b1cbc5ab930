// Synthetic reads of tags seen by the MONITOR robot driving a straight aisle (for tests and
// benchmarks until the simulator provides them): antenna phase-center poses from
// monitor_common::T_world_antenna with the arms rotating or fixed, antennas multiplexed every
// read slot, channels hopping, the phase model of sarfid.h with per-(antenna, channel) offsets
// and Gaussian phase noise.
#ifndef MONITOR_SARFID_SYNTHETIC_H_
#define MONITOR_SARFID_SYNTHETIC_H_

#include <random>
#include <vector>

#include <Eigen/Core>

#include "monitor_common/robot_geometry.h"
#include "monitor_sarfid/sarfid.h"

namespace monitor_sarfid {

struct SyntheticPass {
  monitor_common::RobotGeometryOptions geometry;
  monitor_common::ArmMotionOptions motion;  // mode rotating or fixed
  double speed_m_s = 0.10;                  // robot speed along world +x [m/s]
  double x_start_m = -3.0;                  // base x at t = 0 [m]
  double duration_s = 60.0;                 // length of the pass [s]
  double path_y_m = 0.0;                    // base y (the aisle centre line) [m]
  double read_period_s = 0.01;              // one read slot per period, antennas in turn [s]
  double channel_dwell_s = 0.4;             // time on one channel before hopping [s]
  std::vector<double> channels_hz = {865.7e6, 866.3e6, 866.9e6, 867.5e6};
  double phase_noise_rad = 0.1;           // std of the Gaussian phase noise [rad]
  double max_range_m = 1.2;               // tags further than this are not read [m]
  double beam_half_angle_deg = 52.5;      // tags outside this cone are not read [deg]
  int reads_per_tag = 175;                // reads drawn among the slots in which the tag is visible
  std::vector<int> ports = {1, 2, 3, 4};  // antennas in use
};

// Reads of one tag at p_world_tag; fewer than reads_per_tag when it is visible in fewer slots.
// The per-(antenna, channel) phase offsets are drawn from rng (uniform in [0, 2 pi)).
std::vector<Observation> SimulateTagReads(const Eigen::Vector3d& p_world_tag,
                                          const SyntheticPass& pass, std::mt19937* rng);

// Antenna phase-center pose at time t (world frame).
Eigen::Isometry3d SyntheticAntennaPose(const SyntheticPass& pass, int port, double t_s);

}  // namespace monitor_sarfid

#endif  // MONITOR_SARFID_SYNTHETIC_H_
