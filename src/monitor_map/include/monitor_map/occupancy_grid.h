// 2D occupancy grid in the nav_msgs/OccupancyGrid convention, without ROS: cell (0, 0) is the
// lower-left cell, data is row-major starting at the bottom row (y grows with the row index),
// values are -1 (unknown) or 0..100 (occupancy probability in percent). `origin` is the map-frame
// pose of the lower-left corner of cell (0, 0); its yaw rotates the grid about that corner
// (map_server semantics; nearly every map has yaw 0).
#ifndef MONITOR_MAP_OCCUPANCY_GRID_H_
#define MONITOR_MAP_OCCUPANCY_GRID_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace monitor_map {

struct OccupancyGrid {
  int width = 0;              // cells along x
  int height = 0;             // cells along y
  double resolution_m = 0.0;  // cell side [m]
  double origin_x_m = 0.0;    // map-frame pose of the lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;
  double origin_yaw_rad = 0.0;
  std::vector<int8_t> data;  // width * height values, row-major from the bottom row

  OccupancyGrid() = default;
  OccupancyGrid(int width_cells, int height_cells, double resolution, double origin_x,
                double origin_y, int8_t fill = -1);

  bool InBounds(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width && cy < height; }
  int8_t At(int cx, int cy) const { return data[static_cast<size_t>(cy) * width + cx]; }
  int8_t& At(int cx, int cy) { return data[static_cast<size_t>(cy) * width + cx]; }

  // Map frame [m] -> continuous grid coordinates [cells] (cell (i, j) spans [i, i+1) x [j, j+1)).
  Eigen::Vector2d WorldToGrid(const Eigen::Vector2d& p_map) const;
  // Centre of cell (cx, cy) in the map frame [m].
  Eigen::Vector2d CellCenter(int cx, int cy) const;
  // Cell containing p_map; false when outside the grid.
  bool WorldToCell(const Eigen::Vector2d& p_map, int* cx, int* cy) const;
};

// Classification of a cell value with map_server/amcl thresholds in percent: occupied when
// value >= occupied_percent, free when 0 <= value <= free_percent, else unknown.
enum class CellState { kFree, kOccupied, kUnknown };
CellState Classify(int8_t value, int occupied_percent = 65, int free_percent = 19);

}  // namespace monitor_map

#endif  // MONITOR_MAP_OCCUPANCY_GRID_H_
