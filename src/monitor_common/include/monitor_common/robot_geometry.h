// Geometry of the MONITOR robot (Motroni, D'Avella et al., IEEE J-RFID 2024, Sec. III) and the
// antenna phase-center pose, the paper's eqs. (3)-(4) generalized to a 6-DoF base pose:
//
//   T_world_antenna = T_world_base * Trans(arm_center_x, 0, h_arm) * Rx(phi)      (arm link)
//                     * Trans(dx_a, 0, r_rot) * Rx(-phi)                        (upright mount)
//                     * Trans(0, side * half_separation, 0) * Rz(side * pi/2)   (antenna)
//
// With a planar base (x, y, theta) this is p_n = p_r + R_theta R_phi [dx_a, 0, r_rot]^T + [0,0,h_a]
// plus the back-to-back lateral offset of each antenna along its (upright) boresight. Arm angle
// convention: phi = 0 puts the antennas at the top of the circle (z = h_arm + r_rot); phi grows by
// the right-hand rule about the robot +x axis (the driving direction), so at phi = pi/2 the
// antennas are at -y (to the right of the robot). The antennas stay upright: their orientation does
// not depend on phi; +x of an antenna frame is its boresight, pointing to the robot's left (+y) for
// a left antenna and to its right (-y) otherwise.
//
// Antenna ports: 1 upper-left, 2 lower-left, 3 upper-right, 4 lower-right (#1, #3 upper; #2, #4
// lower, as in the paper).
#ifndef MONITOR_COMMON_ROBOT_GEOMETRY_H_
#define MONITOR_COMMON_ROBOT_GEOMETRY_H_

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "monitor_common/options.h"

namespace monitor_common {

// Mount pose of a sensor in base_link: translation [m] and roll, pitch, yaw [rad] (URDF order).
struct MountPose {
  std::vector<double> xyz = {0.0, 0.0, 0.0};  // [m]
  std::vector<double> rpy = {0.0, 0.0, 0.0};  // [rad]

  template <class V>
  void Visit(V& v) {
    v("xyz", xyz);
    v("rpy", rpy);
  }
  std::string Validate() const;
  Eigen::Isometry3d ToIsometry() const;
};

struct RobotGeometryOptions {
  // Base (differential drive).
  double base_width_m = 0.58;        // W_R, outer width of the base [m]
  double base_length_m = 0.62;       // outer length of the base [m]
  double base_height_m = 0.32;       // top of the chassis above the floor [m]
  double wheel_radius_m = 0.085;     // drive wheel radius [m]
  double wheel_separation_m = 0.50;  // distance between the drive wheels [m]
  // Rotating arms.
  double arm_radius_m = 0.25;          // r_rot, phase-center distance from the arm axis [m]
  double antenna_dx_m = 0.16;          // dx_a, antenna offset along robot x from the arm center [m]
  double arm_center_x_m = 0.0;         // arm axis position along robot x [m]
  double upper_arm_center_z_m = 1.62;  // upper arm axis height: sweep 1.37..1.87 m [m]
  double lower_arm_center_z_m = 1.11;  // lower arm axis height: sweep 0.86..1.36 m [m]
  double antenna_half_separation_m = 0.03;  // back-to-back antennas: lateral half distance [m]
  double mast_height_m = 1.95;  // height of the mast carrying the arms [m] (visual only)
  // Sensor mounts in base_link.
  MountPose camera{{0.30, 0.0, 0.45}, {0.0, 0.0, 0.0}};  // D435 camera_link (x forward)
  MountPose t265{{0.30, 0.0, 0.52}, {0.0, 0.0, 0.0}};    // T265 t265_link (x forward)
  MountPose laser{{0.22, 0.0, 0.36}, {0.0, 0.0, 0.0}};   // LIDAR laser_link
  double camera_color_offset_y_m = 0.015;  // colour optical centre offset from depth along y [m]

  template <class V>
  void Visit(V& v) {
    v("base_width_m", base_width_m);
    v("base_length_m", base_length_m);
    v("base_height_m", base_height_m);
    v("wheel_radius_m", wheel_radius_m);
    v("wheel_separation_m", wheel_separation_m);
    v("arm_radius_m", arm_radius_m);
    v("antenna_dx_m", antenna_dx_m);
    v("arm_center_x_m", arm_center_x_m);
    v("upper_arm_center_z_m", upper_arm_center_z_m);
    v("lower_arm_center_z_m", lower_arm_center_z_m);
    v("antenna_half_separation_m", antenna_half_separation_m);
    v("mast_height_m", mast_height_m);
    v("camera", camera);
    v("t265", t265);
    v("laser", laser);
    v("camera_color_offset_y_m", camera_color_offset_y_m);
  }
  std::string Validate() const;
};

enum class ArmId { kUpper = 0, kLower = 1 };

struct AntennaSpec {
  int port;           // reader antenna port, 1..4
  const char* frame;  // tf frame name
  ArmId arm;
  int side;  // +1 looks left (+y of the base), -1 looks right (-y)
};

// The four antennas, indexed by port - 1.
const std::array<AntennaSpec, 4>& Antennas();
// Spec of a port; throws std::out_of_range for a port outside 1..4.
const AntennaSpec& AntennaByPort(int port);
const char* ArmFrame(ArmId arm);      // "arm_upper_link" / "arm_lower_link"
const char* ArmJointName(ArmId arm);  // "arm_upper_joint" / "arm_lower_joint"
const char* MountFrame(ArmId arm);    // "arm_upper_mount" / "arm_lower_mount" (upright)
double ArmCenterZ(const RobotGeometryOptions& geometry, ArmId arm);

// Pose of the arm link (rotated by phi) in base_link.
Eigen::Isometry3d T_base_arm(const RobotGeometryOptions& geometry, ArmId arm, double phi_rad);
// Pose of the upright mount that carries an arm's two antennas, in base_link.
Eigen::Isometry3d T_base_mount(const RobotGeometryOptions& geometry, ArmId arm, double phi_rad);
// Pose of an antenna frame (phase center, +x boresight) in base_link for its arm's angle.
Eigen::Isometry3d T_base_antenna(const RobotGeometryOptions& geometry, int port, double phi_rad);
// Pose of an antenna frame in the world for a full 6-DoF base pose.
Eigen::Isometry3d T_world_antenna(const RobotGeometryOptions& geometry,
                                  const Eigen::Isometry3d& T_world_base, int port, double phi_rad);
// Planar base pose (x, y, yaw) as an isometry with z = 0.
Eigen::Isometry3d PlanarPose(double x_m, double y_m, double yaw_rad);

// How the arms move.
struct ArmMotionOptions {
  std::string mode = "rotating";          // rotating | fixed | encoder
  double omega_rad_s = 0.48;              // rotating: angular speed, one turn in 13 s [rad/s]
  double phi0_rad = 0.0;                  // rotating: angle at t = 0 [rad]
  double fixed_angle_rad = 2.3185589614;  // fixed: acos(-0.17/0.25): lower 0.94 m, upper 1.45 m
  double lower_phase_offset_rad = 0.0;    // lower arm angle minus upper arm angle [rad]

  template <class V>
  void Visit(V& v) {
    v("mode", mode);
    v("omega_rad_s", omega_rad_s);
    v("phi0_rad", phi0_rad);
    v("fixed_angle_rad", fixed_angle_rad);
    v("lower_phase_offset_rad", lower_phase_offset_rad);
  }
  std::string Validate() const;
};

// Model arm angle at time t (rotating: phi0 + omega t; fixed: the fixed angle), wrapped to
// [-pi, pi). The lower arm adds lower_phase_offset_rad. In encoder mode the angle is measured, not
// modelled: this throws std::logic_error.
double ModelArmAngle(const ArmMotionOptions& motion, double t_s, ArmId arm);

double WrapAngle(double angle_rad);  // to [-pi, pi)

}  // namespace monitor_common

#endif  // MONITOR_COMMON_ROBOT_GEOMETRY_H_
