// monitor_map::OccupancyGrid <-> nav_msgs/OccupancyGrid, and the options of the map nodelets.
#ifndef MONITOR_MAP_ROS_MAP_CONVERSIONS_H_
#define MONITOR_MAP_ROS_MAP_CONVERSIONS_H_

#include <string>

#include <nav_msgs/OccupancyGrid.h>

#include "monitor_common/options.h"
#include "monitor_map/occupancy_grid.h"

namespace monitor_map_ros {

// Fills everything but the header stamp; frame_id from the argument.
nav_msgs::OccupancyGrid ToMsg(const monitor_map::OccupancyGrid& grid, const std::string& frame_id);
// Throws std::invalid_argument on an inconsistent message (size, resolution).
monitor_map::OccupancyGrid FromMsg(const nav_msgs::OccupancyGrid& msg);

struct MapServerOptions {
  std::string map_file;          // map_server YAML to load (required)
  std::string frame_id = "map";  // frame of /map

  template <class V>
  void Visit(V& v) {
    v("map_file", map_file);
    v("frame_id", frame_id);
  }
  std::string Validate() const {
    return monitor_common::Check()
        .NotEmpty("map_file", map_file)
        .NotEmpty("frame_id", frame_id)
        .error();
  }
};

struct MapSaverOptions {
  std::string output_yaml = "map.yaml";  // YAML path; the image goes next to it
  std::string mode = "trinary";          // trinary | scale | raw
  bool save_every_map = false;           // false: save the first map received, then stop

  template <class V>
  void Visit(V& v) {
    v("output_yaml", output_yaml);
    v("mode", mode);
    v("save_every_map", save_every_map);
  }
  std::string Validate() const {
    return monitor_common::Check()
        .NotEmpty("output_yaml", output_yaml)
        .OneOf("mode", mode, {"trinary", "scale", "raw"})
        .error();
  }
};

}  // namespace monitor_map_ros

#endif  // MONITOR_MAP_ROS_MAP_CONVERSIONS_H_
