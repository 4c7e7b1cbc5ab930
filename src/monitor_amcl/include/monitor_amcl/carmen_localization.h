// Localization over a CARMEN log with the AMCL core: the shared loop of amcl_offline and the
// benchmark. One ProcessScan per FLASER/ROBOTLASER1 line; the odometry is the line's odom fields;
// the output is one base pose per scan (T_map_odom (+) odom), stamped with the line's timestamp.
#ifndef MONITOR_AMCL_CARMEN_LOCALIZATION_H_
#define MONITOR_AMCL_CARMEN_LOCALIZATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor_amcl/amcl.h"
#include "monitor_map/carmen_log.h"

namespace monitor_amcl {

// FLASER lines do not carry the sensor maximum: ranges at or above this are no-returns unless
// laser_max_range says otherwise [m].
constexpr double kCarmenDefaultMaxRange = 50.0;

// Laser scan of a CARMEN line; the laser pose in the base is `laser_offset` when given (non-null),
// else the line's own (ROBOTLASER1) or the origin (FLASER).
LaserScan2D ScanFromCarmen(const monitor_map::CarmenScan& scan, const AmclOptions& options,
                           const Eigen::Vector3d* laser_offset);

struct LocalizedScan {
  double t_s = 0.0;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // base in map
  bool updated = false;
  double update_ms = 0.0;  // wall time of the ProcessScan call [ms]
};

// Runs the filter (already initialized, with its map) over the scans.
std::vector<LocalizedScan> LocalizeScans(Amcl* amcl,
                                         const std::vector<monitor_map::CarmenScan>& scans,
                                         const Eigen::Vector3d* laser_offset);

// TUM trajectory "t x y 0 0 0 qz qw", written atomically; stamps are kept as in the log.
void SaveTumPoses(const std::string& path, const std::vector<LocalizedScan>& poses);

}  // namespace monitor_amcl

#endif  // MONITOR_AMCL_CARMEN_LOCALIZATION_H_
