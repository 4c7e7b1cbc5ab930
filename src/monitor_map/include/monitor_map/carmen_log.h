// CARMEN log reader (plain or gzip-compressed): the laser messages
//   FLASER n r_1 .. r_n x y theta odom_x odom_y odom_theta ipc_timestamp [ipc_hostname logger_ts]
//   ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy remission_mode
//       n r_1 .. r_n n_rem rem_1 .. rem_n_rem laser_x laser_y laser_theta robot_x robot_y
//       robot_theta tv rv forward_safety side_safety turn_axis ipc_timestamp [ipc_hostname
//       logger_ts]
// Other messages (ODOM, PARAM, NEFF, ...) and comment lines are skipped.
// FLASER beams cover 180 deg from -90 deg: beam i at -pi/2 + i * s, s = pi / (180 * round(n / 180))
// (1 deg for 180 or 181 beams, 0.5 deg for 360 or 361); for n < 90, s = pi / (n - 1). ROBOTLASER1
// gives its own start angle and resolution. Ranges are passed through unchanged: no-returns (at or
// above the sensor maximum) are for the consumer to drop.
#ifndef MONITOR_MAP_CARMEN_LOG_H_
#define MONITOR_MAP_CARMEN_LOG_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace monitor_map {

enum class CarmenScanType { kFlaser, kRobotLaser1 };

struct CarmenScan {
  CarmenScanType type = CarmenScanType::kFlaser;
  int line = 0;                      // 1-based line number in the log
  double t_s = 0.0;                  // ipc_timestamp [s]
  double angle_min_rad = 0.0;        // angle of beam 0 in the laser frame [rad]
  double angle_increment_rad = 0.0;  // [rad]
  double max_range_m = 0.0;          // ROBOTLASER1's maximum_range; 0 = not given (FLASER) [m]
  std::vector<float> ranges_m;
  // FLASER: the x y theta fields (laser pose; the corrected pose in "corrected" logs) and the odom
  // fields. ROBOTLASER1: robot_pose for both (the message carries one robot pose).
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // [m, m, rad]
  Eigen::Vector3d odom = Eigen::Vector3d::Zero();  // [m, m, rad]
  // ROBOTLASER1: the laser pose expressed in the robot frame; FLASER: zero (the laser is at the
  // origin unless the caller knows better).
  Eigen::Vector3d laser_in_base = Eigen::Vector3d::Zero();
};

// Parses one line. Returns false for a line that is not a laser message; throws
// monitor_common::InputError "file:line: what" for a malformed laser message.
bool ParseCarmenLine(const std::string& line, const std::string& file, int line_number,
                     CarmenScan* scan);

// Rebuilds a FLASER or ROBOTLASER1 line (as parsed into `scan`) with new pose and odom fields;
// ROBOTLASER1: robot_pose := odom and laser_pose := odom (+) laser_in_base. Every other field is
// copied verbatim. Throws InputError like ParseCarmenLine.
std::string ReplaceCarmenPoses(const std::string& line, const std::string& file, int line_number,
                               const Eigen::Vector3d& pose, const Eigen::Vector3d& odom);

class CarmenLogReader {
 public:
  // Throws monitor_common::InputError when the file cannot be opened.
  explicit CarmenLogReader(const std::string& path);
  ~CarmenLogReader();

  // Next raw line (without '\n'); false at the end.
  bool NextLine(std::string* line);
  // Next laser message; false at the end. Throws InputError on a malformed one.
  bool NextScan(CarmenScan* scan);

  const std::string& path() const { return path_; }
  int line_number() const { return line_number_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  int line_number_ = 0;
};

// All laser messages of a log. Throws InputError.
std::vector<CarmenScan> ReadCarmenScans(const std::string& path);

// Composition of planar poses a (+) b and the relative pose a^-1 (+) b; theta wrapped to [-pi, pi).
Eigen::Vector3d ComposePose2(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
Eigen::Vector3d RelativePose2(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace monitor_map

#endif  // MONITOR_MAP_CARMEN_LOG_H_
