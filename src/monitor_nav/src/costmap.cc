#include "monitor_nav/costmap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace monitor_nav {

std::string CostmapOptions::Validate() const {
  return monitor_common::Check()
      .Positive("inflation_radius_m", inflation_radius_m)
      .Positive("cost_scaling_factor", cost_scaling_factor)
      .Positive("obstacle_range_m", obstacle_range_m)
      .Positive("raytrace_range_m", raytrace_range_m)
      .That(raytrace_range_m >= obstacle_range_m, "raytrace_range_m", "must be >= obstacle_range_m")
      .InRange("occupied_percent", occupied_percent, 1, 100)
      .error();
}

Costmap::Costmap(const monitor_map::OccupancyGrid& map, const CostmapOptions& options,
                 double inscribed_radius_m)
    : grid_(map), options_(options), inscribed_radius_m_(inscribed_radius_m) {
  if (!(inscribed_radius_m >= 0.0) || inscribed_radius_m > options.inflation_radius_m) {
    throw std::invalid_argument("Costmap: inscribed radius " + std::to_string(inscribed_radius_m) +
                                " m must be in [0, inflation_radius_m = " +
                                std::to_string(options.inflation_radius_m) + "]");
  }
  if (grid_.width <= 0 || grid_.height <= 0 || !(grid_.resolution_m > 0.0) ||
      grid_.data.size() != static_cast<size_t>(grid_.width) * grid_.height) {
    throw std::invalid_argument("Costmap: empty or inconsistent grid");
  }
  const size_t n = static_cast<size_t>(grid_.width) * grid_.height;
  static_obstacle_.assign(n, 0);
  unknown_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const int8_t v = grid_.data[i];
    if (v < 0) {
      unknown_[i] = 1;
    } else if (v >= options_.occupied_percent) {
      static_obstacle_[i] = 1;
    }
  }
  obstacle_ = static_obstacle_;
  Inflate();
}

uint8_t Costmap::CostAt(const Eigen::Vector2d& p) const {
  int cx, cy;
  if (!grid_.WorldToCell(p, &cx, &cy)) return kUnknown;
  return Cost(cx, cy);
}

void Costmap::MarkObstacle(const Eigen::Vector2d& p) {
  int cx, cy;
  if (p.allFinite() && grid_.WorldToCell(p, &cx, &cy)) obstacle_[Index(cx, cy)] = 1;
}

void Costmap::ClearDynamicObstacles() { obstacle_ = static_obstacle_; }

void Costmap::UpdateFromScan(const Eigen::Vector2d& origin, const std::vector<Eigen::Vector2d>& ends,
                             const std::vector<bool>& hit) {
  const double res = grid_.resolution_m;
  for (size_t k = 0; k < ends.size(); ++k) {
    const Eigen::Vector2d& end = ends[k];
    if (!end.allFinite()) continue;
    Eigen::Vector2d d = end - origin;
    const double range = d.norm();
    if (range < 1e-9) continue;
    const double clear_to = std::min(range, options_.raytrace_range_m);
    // Clear along the ray up to (not including) the endpoint cell.
    const int steps = static_cast<int>(clear_to / (0.5 * res));
    int hit_cx = -1, hit_cy = -1;
    const bool marks = k < hit.size() && hit[k] && range <= options_.obstacle_range_m;
    if (marks) grid_.WorldToCell(end, &hit_cx, &hit_cy);
    for (int i = 0; i < steps; ++i) {
      const Eigen::Vector2d p = origin + d * ((i * 0.5 * res) / range);
      int cx, cy;
      if (!grid_.WorldToCell(p, &cx, &cy)) break;
      if (cx == hit_cx && cy == hit_cy) break;
      const size_t idx = Index(cx, cy);
      if (!static_obstacle_[idx]) obstacle_[idx] = 0;
    }
    if (marks && hit_cx >= 0) obstacle_[Index(hit_cx, hit_cy)] = 1;
  }
}

void Costmap::Inflate() {
  const int w = grid_.width, h = grid_.height;
  const double res = grid_.resolution_m;
  const int r = static_cast<int>(std::ceil(options_.inflation_radius_m / res));
  // Kernel of costs by cell offset.
  std::vector<uint8_t> kernel((2 * r + 1) * (2 * r + 1), 0);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const double d = std::hypot(dx, dy) * res;
      uint8_t c = 0;
      if (dx == 0 && dy == 0) {
        c = kLethal;
      } else if (d <= inscribed_radius_m_) {
        c = kInscribed;
      } else if (d <= options_.inflation_radius_m) {
        c = static_cast<uint8_t>(
            std::floor(252.0 * std::exp(-options_.cost_scaling_factor * (d - inscribed_radius_m_))));
      }
      kernel[(dy + r) * (2 * r + 1) + (dx + r)] = c;
    }
  }
  cost_.assign(static_cast<size_t>(w) * h, kFree);
  for (int cy = 0; cy < h; ++cy) {
    for (int cx = 0; cx < w; ++cx) {
      if (!obstacle_[Index(cx, cy)]) continue;
      // Interior obstacle cells (all 4 neighbours obstacles) add nothing their neighbours do not.
      const bool interior = cx > 0 && cy > 0 && cx < w - 1 && cy < h - 1 &&
                            obstacle_[Index(cx - 1, cy)] && obstacle_[Index(cx + 1, cy)] &&
                            obstacle_[Index(cx, cy - 1)] && obstacle_[Index(cx, cy + 1)];
      if (interior) {
        cost_[Index(cx, cy)] = kLethal;
        continue;
      }
      const int y0 = std::max(0, cy - r), y1 = std::min(h - 1, cy + r);
      const int x0 = std::max(0, cx - r), x1 = std::min(w - 1, cx + r);
      for (int y = y0; y <= y1; ++y) {
        const uint8_t* krow = &kernel[(y - cy + r) * (2 * r + 1) + (x0 - cx + r)];
        uint8_t* crow = &cost_[Index(x0, y)];
        for (int x = 0; x <= x1 - x0; ++x) crow[x] = std::max(crow[x], krow[x]);
      }
    }
  }
  if (options_.unknown_is_obstacle) {
    for (size_t i = 0; i < cost_.size(); ++i) {
      if (unknown_[i] && !obstacle_[i]) cost_[i] = kUnknown;
    }
  }
}

}  // namespace monitor_nav
