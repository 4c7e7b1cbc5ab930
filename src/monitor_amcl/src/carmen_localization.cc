#include "monitor_amcl/carmen_localization.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "monitor_common/atomic_file.h"

namespace monitor_amcl {

LaserScan2D ScanFromCarmen(const monitor_map::CarmenScan& scan, const AmclOptions& options,
                           const Eigen::Vector3d* laser_offset) {
  LaserScan2D out;
  out.ranges_m = scan.ranges_m;
  out.angle_min_rad = scan.angle_min_rad;
  out.angle_increment_rad = scan.angle_increment_rad;
  out.range_min_m = 0.0;
  out.range_max_m = scan.max_range_m > 0.0 ? scan.max_range_m : kCarmenDefaultMaxRange;
  out.T_base_laser = laser_offset ? *laser_offset : scan.laser_in_base;
  return out;
}

std::vector<LocalizedScan> LocalizeScans(Amcl* amcl,
                                         const std::vector<monitor_map::CarmenScan>& scans,
                                         const Eigen::Vector3d* laser_offset) {
  std::vector<LocalizedScan> out;
  out.reserve(scans.size());
  for (const monitor_map::CarmenScan& scan : scans) {
    const LaserScan2D laser = ScanFromCarmen(scan, amcl->options(), laser_offset);
    LocalizedScan r;
    r.t_s = scan.t_s;
    const auto start = std::chrono::steady_clock::now();
    r.updated = amcl->ProcessScan(scan.odom, laser);
    r.update_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    r.pose = amcl->MapPose(scan.odom);
    out.push_back(r);
  }
  return out;
}

void SaveTumPoses(const std::string& path, const std::vector<LocalizedScan>& poses) {
  monitor_common::WriteFileAtomically(path, [&](std::ofstream& out) {
    out << "# timestamp tx ty tz qx qy qz qw (base_link in map, amcl_offline)\n";
    char line[256];
    for (const LocalizedScan& p : poses) {
      std::snprintf(line, sizeof(line), "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", p.t_s, p.pose.x(),
                    p.pose.y(), std::sin(0.5 * p.pose.z()), std::cos(0.5 * p.pose.z()));
      out << line;
    }
  });
}

}  // namespace monitor_amcl
