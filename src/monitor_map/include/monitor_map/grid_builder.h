// Occupancy mapping with known poses: every beam is ray-traced (Amanatides-Woo cell walk) from the
// laser origin; the cells it crosses get the free log-odds, the end cell the occupied log-odds;
// no-returns (range >= no_return_range_m, or beyond the log's max range) and invalid ranges are
// skipped. Log-odds are clamped. The grid covers every beam end point and laser pose plus a margin.
#ifndef MONITOR_MAP_GRID_BUILDER_H_
#define MONITOR_MAP_GRID_BUILDER_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor_common/options.h"
#include "monitor_map/carmen_log.h"
#include "monitor_map/occupancy_grid.h"

namespace monitor_map {

struct GridBuilderOptions {
  double resolution_m = 0.05;       // cell side [m], > 0
  double margin_m = 1.0;            // free border around the data [m], >= 0
  double min_range_m = 0.05;        // shorter ranges are invalid [m]
  double no_return_range_m = 50.0;  // ranges at or above this are no-returns [m]
  double max_trace_range_m = 40.0;  // longer returns are skipped [m]
  double log_odds_occupied = 0.85;  // added to a hit cell (p = 0.7)
  double log_odds_free = -0.4;      // added to a traversed cell (p = 0.4)
  double log_odds_clamp = 5.0;      // |log-odds| limit
  double occupied_prob = 0.65;      // cells above this probability are written occupied (100)
  double free_prob = 0.196;         // cells below it are free (0); observed cells between: -1

  template <class V>
  void Visit(V& v) {
    v("resolution_m", resolution_m);
    v("margin_m", margin_m);
    v("min_range_m", min_range_m);
    v("no_return_range_m", no_return_range_m);
    v("max_trace_range_m", max_trace_range_m);
    v("log_odds_occupied", log_odds_occupied);
    v("log_odds_free", log_odds_free);
    v("log_odds_clamp", log_odds_clamp);
    v("occupied_prob", occupied_prob);
    v("free_prob", free_prob);
  }
  std::string Validate() const;
};

// Grid from scans at known laser poses: T_map_laser = scan.pose (+) laser_in_base for
// ROBOTLASER1 (whose pose is the robot's), scan.pose for FLASER (the x y theta fields are the
// laser's pose), each followed by `laser_offset` (x, y, theta) when non-zero. Throws
// std::invalid_argument when there is no valid beam.
OccupancyGrid BuildGridFromScans(const std::vector<CarmenScan>& scans,
                                 const GridBuilderOptions& options,
                                 const Eigen::Vector3d& laser_offset = Eigen::Vector3d::Zero());

// Cells crossed by the segment a -> b in grid coordinates [cells], in order, end cell last.
void TraceCells(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                std::vector<Eigen::Vector2i>* cells);

}  // namespace monitor_map

#endif  // MONITOR_MAP_GRID_BUILDER_H_
