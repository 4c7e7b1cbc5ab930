// Synthetic maps and scans for the monitor_amcl tests.
#ifndef MONITOR_AMCL_TEST_TEST_UTIL_H_
#define MONITOR_AMCL_TEST_TEST_UTIL_H_

#include <cmath>

#include "monitor_amcl/amcl.h"
#include "monitor_map/occupancy_grid.h"

namespace monitor_amcl {

// An asymmetric 10 m x 6 m room at 0.05 m with walls, a pillar and a notch, origin (-1, -1).
inline monitor_map::OccupancyGrid TestMap() {
  monitor_map::OccupancyGrid g(240, 160, 0.05, -1.0, -1.0, 0);
  auto box = [&](double x0, double y0, double x1, double y1) {
    for (int cy = 0; cy < g.height; ++cy) {
      for (int cx = 0; cx < g.width; ++cx) {
        const Eigen::Vector2d c = g.CellCenter(cx, cy);
        if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1) g.At(cx, cy) = 100;
      }
    }
  };
  box(-0.5, -0.5, 10.5, -0.4);
  box(-0.5, 6.4, 10.5, 6.5);
  box(-0.5, -0.5, -0.4, 6.5);
  box(10.4, -0.5, 10.5, 6.5);
  box(3.0, 2.0, 3.5, 2.6);
  box(7.0, 4.0, 7.2, 6.5);
  box(6.0, -0.5, 6.3, 1.2);
  for (int cy = 0; cy < g.height; ++cy) {  // outside the walls: unknown
    for (int cx = 0; cx < g.width; ++cx) {
      const Eigen::Vector2d c = g.CellCenter(cx, cy);
      if (c.x() < -0.5 || c.x() > 10.5 || c.y() < -0.5 || c.y() > 6.5) g.At(cx, cy) = -1;
    }
  }
  return g;
}

// Ray-cast scan (181 beams over 180 deg, or `beams` over 360) from a laser pose in the map.
inline LaserScan2D CastScan(const monitor_map::OccupancyGrid& g, const Eigen::Vector3d& laser,
                            int beams = 181, double fov = M_PI, double max_range = 20.0) {
  LaserScan2D s;
  s.angle_min_rad = -fov / 2;
  s.angle_increment_rad = fov / (beams - 1);
  s.range_max_m = max_range;
  for (int i = 0; i < beams; ++i) {
    const double a = laser.z() + s.angle_min_rad + i * s.angle_increment_rad;
    double r = max_range;
    for (double t = 0.0; t < max_range; t += 0.02) {
      int cx, cy;
      if (!g.WorldToCell(laser.head<2>() + t * Eigen::Vector2d(std::cos(a), std::sin(a)), &cx,
                         &cy)) {
        break;
      }
      if (g.At(cx, cy) >= 65) {
        r = t;
        break;
      }
    }
    s.ranges_m.push_back(static_cast<float>(r));
  }
  return s;
}

}  // namespace monitor_amcl

#endif  // MONITOR_AMCL_TEST_TEST_UTIL_H_
