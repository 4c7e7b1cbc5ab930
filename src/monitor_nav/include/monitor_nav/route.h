// Inventory route files (YAML), e.g. params/routes/shop_A.yaml:
//   frame_id: map              # frame of the waypoints (informational; the stack uses map)
//   speed_m_s: 0.10            # inventory speed V [m/s], > 0
//   rounds: 3                  # loops of the closed route, >= 1
//   closed: true               # the last waypoint connects back to the first
//   lateral_tolerance_m: 0.05  # allowed deviation of the shelf distance [m], > 0
//   waypoints:                 # >= 2; each may open a shelf segment to the next waypoint
//     - {x_m: 2.2, y_m: 4.0, shelf_side: left, standoff_m: 0.60}
//     - {x_m: 6.8, y_m: 4.0}
// shelf_side: left | right | none (default none): where the shelf is along the segment that starts
// at this waypoint, seen in the driving direction; standoff_m (required with a side, > 0): the
// distance from the base_link origin to the shelf face to hold along that segment [m].
// Every error is a RouteError with one line "<file>:<line>: <key path>: <what is wrong>", e.g.
// "shop_A.yaml:9: waypoints[1].standoff_m: must be > 0".
#ifndef MONITOR_NAV_ROUTE_H_
#define MONITOR_NAV_ROUTE_H_

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace monitor_nav {

class RouteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ShelfSide { kNone = 0, kLeft = 1, kRight = -1 };
const char* ShelfSideName(ShelfSide s);

struct RouteWaypoint {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // map frame [m]
  ShelfSide shelf_side = ShelfSide::kNone;  // shelf along the segment from here to the next
  double standoff_m = 0.0;                  // base_link origin to shelf face on that segment [m]
};

struct InventoryRoute {
  std::string frame_id = "map";
  double speed_m_s = 0.10;
  int rounds = 1;
  bool closed = true;
  double lateral_tolerance_m = 0.05;
  std::vector<RouteWaypoint> waypoints;

  // Number of segments: waypoints - 1, plus the closing one when closed.
  int segment_count() const;
  const RouteWaypoint& segment_start(int k) const { return waypoints[k]; }
  const RouteWaypoint& segment_end(int k) const {
    return waypoints[(k + 1) % static_cast<int>(waypoints.size())];
  }
};

// Parses YAML text; `source` names it in messages. Throws RouteError.
InventoryRoute ParseRoute(const std::string& yaml_text, const std::string& source);
InventoryRoute LoadRoute(const std::string& path);

}  // namespace monitor_nav

#endif  // MONITOR_NAV_ROUTE_H_
