// Map saver: writes the maps received on map (nav_msgs/OccupancyGrid) to ~output_yaml + image in
// the map_server format (monitor_map::SaveMap, atomic), the first one only unless
// ~save_every_map.
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <pluginlib/class_list_macros.hpp>

#include "monitor_map/map_io.h"
#include "monitor_map_ros/map_conversions.h"
#include "monitor_ros_common/ros_params.h"

namespace monitor_map_ros {

class MapSaverNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    if (!monitor_ros_common::LoadOptionsOrShutdown(getPrivateNodeHandle(), getName(), &options_)) {
      return;
    }
    sub_ = getNodeHandle().subscribe("map", 1, &MapSaverNodelet::OnMap, this);
  }

  void OnMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    if (saved_ && !options_.save_every_map) return;
    try {
      monitor_map::SaveMap(FromMsg(*msg), options_.output_yaml,
                           monitor_map::ParseMapMode(options_.mode));
      saved_ = true;
      NODELET_INFO("map_saver: wrote %s (%ux%u)", options_.output_yaml.c_str(), msg->info.width,
                   msg->info.height);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "map_saver: %s", e.what());
    }
  }

  MapSaverOptions options_;
  ros::Subscriber sub_;
  bool saved_ = false;
};

}  // namespace monitor_map_ros

PLUGINLIB_EXPORT_CLASS(monitor_map_ros::MapSaverNodelet, nodelet::Nodelet)
