// Options of the SARFID nodelet (params/sarfid_nodelet.yaml): the node's own keys plus the core's
// solver and incremental sections (monitor_sarfid::SarfidOptions, params/sarfid.yaml).
#ifndef MONITOR_SARFID_ROS_SARFID_NODE_OPTIONS_H_
#define MONITOR_SARFID_ROS_SARFID_NODE_OPTIONS_H_

#include <string>

#include "monitor_common/options.h"
#include "monitor_sarfid/offline.h"

namespace monitor_sarfid_ros {

struct SarfidNodeOptions {
  std::string map_frame = "map";    // frame of the antenna poses and of the estimates
  double tf_wait_s = 1.0;           // a read waits this long for its antenna pose on tf [s]
  int max_pending_reads = 20000;    // reads waiting for tf beyond this: oldest dropped
  double tf_cache_s = 30.0;         // tf buffer length [s]
  double tick_period_s = 0.2;       // period of tf retries, burst checks and publishing [s]
  double publish_period_s = 1.0;    // estimates republished at least this often [s]
  std::string inventory_file = "";  // T.csv written on shutdown and ~save_inventory ("": none)
  std::string volume = "";          // fixed search box "xmin,xmax,ymin,ymax,zmin,zmax" ("": auto)
  double min_marker_size_m = 0.02;  // marker spheres are at least this wide [m]
  monitor_sarfid::SarfidOptions sarfid;

  template <class V>
  void Visit(V& v) {
    v("map_frame", map_frame);
    v("tf_wait_s", tf_wait_s);
    v("max_pending_reads", max_pending_reads);
    v("tf_cache_s", tf_cache_s);
    v("tick_period_s", tick_period_s);
    v("publish_period_s", publish_period_s);
    v("inventory_file", inventory_file);
    v("volume", volume);
    v("min_marker_size_m", min_marker_size_m);
    v("solver", sarfid.solver);
    v("incremental", sarfid.incremental);
  }
  std::string Validate() const {
    if (map_frame.empty()) return "map_frame: must not be empty";
    if (!(tf_wait_s >= 0.0)) return "tf_wait_s: must be >= 0";
    if (max_pending_reads < 1) return "max_pending_reads: must be >= 1";
    if (!(tf_cache_s > 0.0)) return "tf_cache_s: must be > 0";
    if (!(tick_period_s > 0.0)) return "tick_period_s: must be > 0";
    if (!(publish_period_s > 0.0)) return "publish_period_s: must be > 0";
    if (!(min_marker_size_m > 0.0)) return "min_marker_size_m: must be > 0";
    monitor_sarfid::Volume box;
    if (!volume.empty() && !monitor_sarfid::ParseVolume(volume, &box))
      return "volume: expected xmin,xmax,ymin,ymax,zmin,zmax with min <= max";
    const std::string e = sarfid.Validate();
    return e;
  }
};

}  // namespace monitor_sarfid_ros

#endif  // MONITOR_SARFID_ROS_SARFID_NODE_OPTIONS_H_
