#include "monitor_common/robot_geometry.h"

#include <cmath>
#include <stdexcept>

namespace monitor_common {
namespace {

Eigen::Isometry3d Trans(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, z;
  return T;
}

Eigen::Isometry3d Rot(double angle_rad, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
  return T;
}

const std::array<AntennaSpec, 4> kAntennas = {{
    {1, "antenna_1", ArmId::kUpper, +1},
    {2, "antenna_2", ArmId::kLower, +1},
    {3, "antenna_3", ArmId::kUpper, -1},
    {4, "antenna_4", ArmId::kLower, -1},
}};

}  // namespace

std::string MountPose::Validate() const {
  Check c;
  c.Size("xyz", xyz.size(), 3).Size("rpy", rpy.size(), 3);
  for (double v : xyz) c.That(std::isfinite(v), "xyz", "values must be finite");
  for (double v : rpy) c.That(std::isfinite(v), "rpy", "values must be finite");
  return c.error();
}

Eigen::Isometry3d MountPose::ToIsometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << xyz[0], xyz[1], xyz[2];
  // URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z.
  T.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

std::string RobotGeometryOptions::Validate() const {
  Check c;
  c.Positive("base_width_m", base_width_m)
      .Positive("base_length_m", base_length_m)
      .Positive("base_height_m", base_height_m)
      .Positive("wheel_radius_m", wheel_radius_m)
      .InRange("wheel_separation_m", wheel_separation_m, 1e-3, base_width_m)
      .Positive("arm_radius_m", arm_radius_m)
      .InRange("antenna_dx_m", antenna_dx_m, -1.0, 1.0)
      .InRange("arm_center_x_m", arm_center_x_m, -1.0, 1.0)
      .Positive("upper_arm_center_z_m", upper_arm_center_z_m)
      .Positive("lower_arm_center_z_m", lower_arm_center_z_m)
      .NonNegative("antenna_half_separation_m", antenna_half_separation_m)
      .Positive("mast_height_m", mast_height_m)
      .Nested("camera", camera.Validate())
      .Nested("t265", t265.Validate())
      .Nested("laser", laser.Validate())
      .InRange("camera_color_offset_y_m", camera_color_offset_y_m, -0.2, 0.2)
      .That(lower_arm_center_z_m - arm_radius_m > 0.0, "lower_arm_center_z_m",
            "the lower antennas would go below the floor (lower_arm_center_z_m - arm_radius_m "
            "must be > 0)")
      .That(upper_arm_center_z_m > lower_arm_center_z_m, "upper_arm_center_z_m",
            "must be above lower_arm_center_z_m")
      .That(2.0 * arm_radius_m < base_width_m + 1e-9, "arm_radius_m",
            "the arms must stay inside the base width (2 * arm_radius_m <= base_width_m)");
  return c.error();
}

const std::array<AntennaSpec, 4>& Antennas() { return kAntennas; }

const AntennaSpec& AntennaByPort(int port) {
  if (port < 1 || port > 4) {
    throw std::out_of_range("antenna port " + std::to_string(port) + " is not in 1..4");
  }
  return kAntennas[port - 1];
}

const char* ArmFrame(ArmId arm) {
  return arm == ArmId::kUpper ? "arm_upper_link" : "arm_lower_link";
}

const char* MountFrame(ArmId arm) {
  return arm == ArmId::kUpper ? "arm_upper_mount" : "arm_lower_mount";
}

const char* ArmJointName(ArmId arm) {
  return arm == ArmId::kUpper ? "arm_upper_joint" : "arm_lower_joint";
}

double ArmCenterZ(const RobotGeometryOptions& geometry, ArmId arm) {
  return arm == ArmId::kUpper ? geometry.upper_arm_center_z_m : geometry.lower_arm_center_z_m;
}

Eigen::Isometry3d T_base_arm(const RobotGeometryOptions& geometry, ArmId arm, double phi_rad) {
  return Trans(geometry.arm_center_x_m, 0.0, ArmCenterZ(geometry, arm)) *
         Rot(phi_rad, Eigen::Vector3d::UnitX());
}

Eigen::Isometry3d T_base_mount(const RobotGeometryOptions& geometry, ArmId arm, double phi_rad) {
  return T_base_arm(geometry, arm, phi_rad) *
         Trans(geometry.antenna_dx_m, 0.0, geometry.arm_radius_m) *
         Rot(-phi_rad, Eigen::Vector3d::UnitX());
}

Eigen::Isometry3d T_base_antenna(const RobotGeometryOptions& geometry, int port, double phi_rad) {
  const AntennaSpec& spec = AntennaByPort(port);
  return T_base_mount(geometry, spec.arm, phi_rad) *
         Trans(0.0, spec.side * geometry.antenna_half_separation_m, 0.0) *
         Rot(spec.side * M_PI / 2.0, Eigen::Vector3d::UnitZ());
}

Eigen::Isometry3d T_world_antenna(const RobotGeometryOptions& geometry,
                                  const Eigen::Isometry3d& T_world_base, int port, double phi_rad) {
  return T_world_base * T_base_antenna(geometry, port, phi_rad);
}

Eigen::Isometry3d PlanarPose(double x_m, double y_m, double yaw_rad) {
  return Trans(x_m, y_m, 0.0) * Rot(yaw_rad, Eigen::Vector3d::UnitZ());
}

std::string ArmMotionOptions::Validate() const {
  return Check()
      .OneOf("mode", mode, {"rotating", "fixed", "encoder"})
      .That(std::isfinite(omega_rad_s) && (mode != "rotating" || omega_rad_s != 0.0), "omega_rad_s",
            "must be finite and non-zero in rotating mode")
      .InRange("omega_rad_s", omega_rad_s, -10.0, 10.0)
      .InRange("phi0_rad", phi0_rad, -2.0 * M_PI, 2.0 * M_PI)
      .InRange("fixed_angle_rad", fixed_angle_rad, -2.0 * M_PI, 2.0 * M_PI)
      .InRange("lower_phase_offset_rad", lower_phase_offset_rad, -2.0 * M_PI, 2.0 * M_PI)
      .error();
}

double WrapAngle(double angle_rad) {
  double a = std::fmod(angle_rad + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

double ModelArmAngle(const ArmMotionOptions& motion, double t_s, ArmId arm) {
  const double offset = arm == ArmId::kLower ? motion.lower_phase_offset_rad : 0.0;
  if (motion.mode == "rotating") {
    return WrapAngle(motion.phi0_rad + motion.omega_rad_s * t_s + offset);
  }
  if (motion.mode == "fixed") return WrapAngle(motion.fixed_angle_rad + offset);
  throw std::logic_error("ModelArmAngle: arm mode '" + motion.mode + "' has no model angle");
}

}  // namespace monitor_common
