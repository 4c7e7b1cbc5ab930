// Map server: loads the map_server YAML named by ~map_file once, publishes it latched on map and
// map_metadata, and serves static_map (nav_msgs/GetMap).
#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <pluginlib/class_list_macros.hpp>

#include "monitor_map/map_io.h"
#include "monitor_map_ros/map_conversions.h"
#include "monitor_ros_common/ros_params.h"

namespace monitor_map_ros {

class MapServerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    MapServerOptions options;
    if (!monitor_ros_common::LoadOptionsOrShutdown(pnh, getName(), &options)) return;
    try {
      map_ = ToMsg(monitor_map::LoadMap(options.map_file), options.frame_id);
    } catch (const monitor_map::MapError& e) {
      NODELET_FATAL("%s", e.what());
      ros::requestShutdown();
      return;
    }
    map_.header.stamp = ros::Time::now();
    map_.info.map_load_time = map_.header.stamp;
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    metadata_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
    map_pub_.publish(map_);
    metadata_pub_.publish(map_.info);
    service_ = nh.advertiseService("static_map", &MapServerNodelet::OnGetMap, this);
    NODELET_INFO("map_server: %s: %ux%u cells at %.3f m", options.map_file.c_str(), map_.info.width,
                 map_.info.height, map_.info.resolution);
  }

  bool OnGetMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& response) {
    response.map = map_;
    return true;
  }

  nav_msgs::OccupancyGrid map_;
  ros::Publisher map_pub_, metadata_pub_;
  ros::ServiceServer service_;
};

}  // namespace monitor_map_ros

PLUGINLIB_EXPORT_CLASS(monitor_map_ros::MapServerNodelet, nodelet::Nodelet)
