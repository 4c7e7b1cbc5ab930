#include "monitor_map_ros/map_conversions.h"

#include <cmath>
#include <stdexcept>

namespace monitor_map_ros {

nav_msgs::OccupancyGrid ToMsg(const monitor_map::OccupancyGrid& grid, const std::string& frame_id) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame_id;
  msg.info.resolution = static_cast<float>(grid.resolution_m);
  msg.info.width = static_cast<uint32_t>(grid.width);
  msg.info.height = static_cast<uint32_t>(grid.height);
  msg.info.origin.position.x = grid.origin_x_m;
  msg.info.origin.position.y = grid.origin_y_m;
  msg.info.origin.orientation.z = std::sin(0.5 * grid.origin_yaw_rad);
  msg.info.origin.orientation.w = std::cos(0.5 * grid.origin_yaw_rad);
  msg.data = grid.data;
  return msg;
}

monitor_map::OccupancyGrid FromMsg(const nav_msgs::OccupancyGrid& msg) {
  if (!(msg.info.resolution > 0.0f) ||
      msg.data.size() != static_cast<size_t>(msg.info.width) * msg.info.height) {
    throw std::invalid_argument("inconsistent OccupancyGrid (resolution <= 0 or data size != w*h)");
  }
  monitor_map::OccupancyGrid g;
  g.width = static_cast<int>(msg.info.width);
  g.height = static_cast<int>(msg.info.height);
  g.resolution_m = msg.info.resolution;
  g.origin_x_m = msg.info.origin.position.x;
  g.origin_y_m = msg.info.origin.position.y;
  const auto& q = msg.info.origin.orientation;
  g.origin_yaw_rad = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  g.data = msg.data;
  return g;
}

}  // namespace monitor_map_ros
