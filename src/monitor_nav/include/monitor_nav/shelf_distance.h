// Lateral distance to a shelf face from the scan: the points on the shelf side of the robot within
// a window along x (base_link) are fitted with a line (total least squares, then refitted on the
// inliers within inlier_distance_m), and the distance from the base_link origin to that line is
// returned. A fit with too few inliers, too short an extent along the shelf, a line more than
// max_angle_rad off the robot's x axis, or a distance outside [min_distance_m, max_distance_m] is
// rejected (an obstacle or a person next to the shelf, the end of the shelf). Stateless;
// thread-safe.
#ifndef MONITOR_NAV_SHELF_DISTANCE_H_
#define MONITOR_NAV_SHELF_DISTANCE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor_common/options.h"
#include "monitor_nav/route.h"

namespace monitor_nav {

struct ShelfDistanceOptions {
  double window_back_m = 0.40;      // points from this far behind base_link... [m]
  double window_front_m = 0.60;     // ...to this far ahead are used [m]
  double min_distance_m = 0.20;     // nearer candidate points are ignored [m]
  double max_distance_m = 1.50;     // farther candidate points are ignored [m]
  double inlier_distance_m = 0.03;  // residual of the points kept in the refit [m]
  int min_points = 15;              // inliers needed
  double min_extent_m = 0.40;       // inliers must span this much along x [m]
  double max_angle_rad = 0.25;      // largest angle between the line and the x axis [rad]

  template <class V>
  void Visit(V& v) {
    v("window_back_m", window_back_m);
    v("window_front_m", window_front_m);
    v("min_distance_m", min_distance_m);
    v("max_distance_m", max_distance_m);
    v("inlier_distance_m", inlier_distance_m);
    v("min_points", min_points);
    v("min_extent_m", min_extent_m);
    v("max_angle_rad", max_angle_rad);
  }
  std::string Validate() const;
};

struct ShelfFit {
  bool valid = false;
  double distance_m = 0.0;  // base_link origin to the fitted line [m]
  double angle_rad = 0.0;   // line direction w.r.t. base_link x [rad], in (-pi/2, pi/2]
  int inliers = 0;
  std::string reason;  // why the fit was rejected
};

// points_base: scan points in base_link (non-finite ones are ignored).
ShelfFit FitShelfLine(const std::vector<Eigen::Vector2d>& points_base, ShelfSide side,
                      const ShelfDistanceOptions& options);

}  // namespace monitor_nav

#endif  // MONITOR_NAV_SHELF_DISTANCE_H_
