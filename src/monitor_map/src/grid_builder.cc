#include "monitor_map/grid_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace monitor_map {

std::string GridBuilderOptions::Validate() const {
  return monitor_common::Check()
      .Positive("resolution_m", resolution_m)
      .NonNegative("margin_m", margin_m)
      .NonNegative("min_range_m", min_range_m)
      .Positive("no_return_range_m", no_return_range_m)
      .Positive("max_trace_range_m", max_trace_range_m)
      .Positive("log_odds_occupied", log_odds_occupied)
      .That(log_odds_free < 0.0, "log_odds_free", "must be < 0")
      .Positive("log_odds_clamp", log_odds_clamp)
      .InRange("occupied_prob", occupied_prob, 0.5, 1.0)
      .InRange("free_prob", free_prob, 0.0, 0.5)
      .error();
}

void TraceCells(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                std::vector<Eigen::Vector2i>* cells) {
  cells->clear();
  int x = static_cast<int>(std::floor(a.x())), y = static_cast<int>(std::floor(a.y()));
  const int x_end = static_cast<int>(std::floor(b.x())),
            y_end = static_cast<int>(std::floor(b.y()));
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double t_dx = dx != 0 ? std::abs(1.0 / dx) : inf;
  const double t_dy = dy != 0 ? std::abs(1.0 / dy) : inf;
  double t_x = dx != 0 ? (dx > 0 ? (x + 1 - a.x()) : (a.x() - x)) * t_dx : inf;
  double t_y = dy != 0 ? (dy > 0 ? (y + 1 - a.y()) : (a.y() - y)) * t_dy : inf;
  const int max_steps = std::abs(x_end - x) + std::abs(y_end - y) + 1;
  cells->emplace_back(x, y);
  for (int i = 0; i < max_steps && (x != x_end || y != y_end); ++i) {
    if (t_x < t_y) {
      x += step_x;
      t_x += t_dx;
    } else {
      y += step_y;
      t_y += t_dy;
    }
    cells->emplace_back(x, y);
  }
  if (cells->back() != Eigen::Vector2i(x_end, y_end)) cells->emplace_back(x_end, y_end);
}

OccupancyGrid BuildGridFromScans(const std::vector<CarmenScan>& scans, const GridBuilderOptions& o,
                                 const Eigen::Vector3d& laser_offset) {
  struct Beam {
    Eigen::Vector2d from, to;
  };
  std::vector<Beam> beams;
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  auto extend = [&](const Eigen::Vector2d& p) {
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  };
  for (const CarmenScan& scan : scans) {
    Eigen::Vector3d laser = scan.type == CarmenScanType::kRobotLaser1
                                ? ComposePose2(scan.pose, scan.laser_in_base)
                                : scan.pose;
    laser = ComposePose2(laser, laser_offset);
    const Eigen::Vector2d origin = laser.head<2>();
    extend(origin);
    const double no_return = scan.max_range_m > 0.0
                                 ? std::min(scan.max_range_m, o.no_return_range_m)
                                 : o.no_return_range_m;
    for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
      const double r = scan.ranges_m[i];
      if (!std::isfinite(r) || r < o.min_range_m || r >= no_return || r > o.max_trace_range_m) {
        continue;
      }
      const double angle = laser.z() + scan.angle_min_rad + i * scan.angle_increment_rad;
      const Eigen::Vector2d end = origin + r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      extend(end);
      beams.push_back({origin, end});
    }
  }
  if (beams.empty()) throw std::invalid_argument("no valid laser beam to build a map from");
  const double res = o.resolution_m;
  const double ox = std::floor((min_x - o.margin_m) / res) * res;
  const double oy = std::floor((min_y - o.margin_m) / res) * res;
  const int width = static_cast<int>(std::ceil((max_x + o.margin_m - ox) / res)) + 1;
  const int height = static_cast<int>(std::ceil((max_y + o.margin_m - oy) / res)) + 1;
  OccupancyGrid grid(width, height, res, ox, oy, -1);
  std::vector<float> log_odds(grid.data.size(), 0.0f);
  std::vector<uint8_t> seen(grid.data.size(), 0);
  std::vector<Eigen::Vector2i> cells;
  const Eigen::Vector2d offset(ox, oy);
  const float clamp = static_cast<float>(o.log_odds_clamp);
  for (const Beam& beam : beams) {
    TraceCells((beam.from - offset) / res, (beam.to - offset) / res, &cells);
    for (size_t k = 0; k < cells.size(); ++k) {
      const Eigen::Vector2i& c = cells[k];
      if (!grid.InBounds(c.x(), c.y())) continue;
      const size_t idx = static_cast<size_t>(c.y()) * width + c.x();
      const bool hit = k + 1 == cells.size();
      float& l = log_odds[idx];
      l = std::clamp(l + static_cast<float>(hit ? o.log_odds_occupied : o.log_odds_free), -clamp,
                     clamp);
      seen[idx] = 1;
    }
  }
  const double l_occ = std::log(o.occupied_prob / (1.0 - o.occupied_prob));
  const double l_free = std::log(o.free_prob / (1.0 - o.free_prob));
  for (size_t i = 0; i < grid.data.size(); ++i) {
    if (!seen[i]) continue;
    grid.data[i] = log_odds[i] > l_occ ? 100 : (log_odds[i] < l_free ? 0 : -1);
  }
  return grid;
}

}  // namespace monitor_map
