#include "monitor_map/occupancy_grid.h"

#include <cmath>

namespace monitor_map {

OccupancyGrid::OccupancyGrid(int width_cells, int height_cells, double resolution, double origin_x,
                             double origin_y, int8_t fill)
    : width(width_cells),
      height(height_cells),
      resolution_m(resolution),
      origin_x_m(origin_x),
      origin_y_m(origin_y),
      data(static_cast<size_t>(width_cells) * height_cells, fill) {}

Eigen::Vector2d OccupancyGrid::WorldToGrid(const Eigen::Vector2d& p_map) const {
  const double dx = p_map.x() - origin_x_m, dy = p_map.y() - origin_y_m;
  const double c = std::cos(origin_yaw_rad), s = std::sin(origin_yaw_rad);
  return Eigen::Vector2d(c * dx + s * dy, -s * dx + c * dy) / resolution_m;
}

Eigen::Vector2d OccupancyGrid::CellCenter(int cx, int cy) const {
  const double gx = (cx + 0.5) * resolution_m, gy = (cy + 0.5) * resolution_m;
  const double c = std::cos(origin_yaw_rad), s = std::sin(origin_yaw_rad);
  return Eigen::Vector2d(origin_x_m + c * gx - s * gy, origin_y_m + s * gx + c * gy);
}

bool OccupancyGrid::WorldToCell(const Eigen::Vector2d& p_map, int* cx, int* cy) const {
  const Eigen::Vector2d g = WorldToGrid(p_map);
  if (!std::isfinite(g.x()) || !std::isfinite(g.y())) return false;
  *cx = static_cast<int>(std::floor(g.x()));
  *cy = static_cast<int>(std::floor(g.y()));
  return InBounds(*cx, *cy);
}

CellState Classify(int8_t value, int occupied_percent, int free_percent) {
  if (value >= occupied_percent) return CellState::kOccupied;
  if (value >= 0 && value <= free_percent) return CellState::kFree;
  return CellState::kUnknown;
}

}  // namespace monitor_map
