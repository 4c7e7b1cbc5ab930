// URDF of the MONITOR robot generated from RobotGeometryOptions (there is no xacro on Debian 12):
// the same numbers drive the URDF and T_base_antenna(), so tf and the core agree by construction
// (a rostest checks it). base_link lies on the floor below the middle of the drive axle.
//
// Joints: arm_upper_joint and arm_lower_joint are continuous about base +x; arm_upper_mount_joint
// and arm_lower_mount_joint mimic them with multiplier -1 (the parallelogram that keeps the
// antennas upright), so /joint_states needs only the two arm joints. Tree:
//   base_link -> arm_upper_link -> arm_upper_mount -> antenna_1, antenna_3
//   base_link -> arm_lower_link -> arm_lower_mount -> antenna_2, antenna_4
#ifndef MONITOR_COMMON_URDF_WRITER_H_
#define MONITOR_COMMON_URDF_WRITER_H_

#include <string>

#include "monitor_common/robot_geometry.h"

namespace monitor_common {

std::string GenerateUrdf(const RobotGeometryOptions& geometry,
                         const std::string& robot_name = "monitor");

}  // namespace monitor_common

#endif  // MONITOR_COMMON_URDF_WRITER_H_
