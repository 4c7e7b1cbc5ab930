#include "monitor_nav/grid_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace monitor_nav {

std::string PlannerOptions::Validate() const {
  return monitor_common::Check()
      .InRange("cost_weight", cost_weight, 0.0, 100.0)
      .NonNegative("goal_tolerance_m", goal_tolerance_m)
      .error();
}

const char* PlanStatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kStartOffMap: return "start is off the map";
    case PlanStatus::kGoalOffMap: return "goal is off the map";
    case PlanStatus::kStartInObstacle: return "start is in an obstacle";
    case PlanStatus::kGoalInObstacle: return "goal is in an obstacle or too close to one";
    case PlanStatus::kNoPath: return "no path to the goal";
  }
  return "?";
}

PlanResult GridPlanner::Plan(const Costmap& costmap, const Eigen::Vector2d& start,
                             const Eigen::Vector2d& goal) const {
  PlanResult result;
  const auto& grid = costmap.grid();
  const int w = grid.width, h = grid.height;
  int sx, sy, gx, gy;
  if (!grid.WorldToCell(start, &sx, &sy)) {
    result.status = PlanStatus::kStartOffMap;
    return result;
  }
  if (!grid.WorldToCell(goal, &gx, &gy)) {
    result.status = PlanStatus::kGoalOffMap;
    return result;
  }
  auto traversable = [&](int x, int y) { return costmap.Cost(x, y) < Costmap::kInscribed; };
  // From an inscribed cell the search may step onto any non-lethal cell (escape from the
  // inflation zone the robot is already in).
  auto can_enter = [&](int from_x, int from_y, int x, int y) {
    const uint8_t c = costmap.Cost(x, y);
    if (c < Costmap::kInscribed) return true;
    return c == Costmap::kInscribed && costmap.Cost(from_x, from_y) == Costmap::kInscribed;
  };
  if (costmap.Cost(sx, sy) >= Costmap::kLethal) {
    result.status = PlanStatus::kStartInObstacle;
    return result;
  }
  // Goal: its own cell, or the nearest traversable cell within the tolerance.
  if (!traversable(gx, gy)) {
    const int r = static_cast<int>(std::ceil(options_.goal_tolerance_m / grid.resolution_m));
    double best = std::numeric_limits<double>::infinity();
    int bx = -1, by = -1;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const int x = gx + dx, y = gy + dy;
        const double d = std::hypot(dx, dy);
        if (d > r || !grid.InBounds(x, y) || !traversable(x, y) || d >= best) continue;
        best = d;
        bx = x;
        by = y;
      }
    }
    if (bx < 0) {
      result.status = PlanStatus::kGoalInObstacle;
      return result;
    }
    gx = bx;
    gy = by;
  }

  const size_t n = static_cast<size_t>(w) * h;
  std::vector<float> g(n, std::numeric_limits<float>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<uint8_t> closed(n, 0);
  auto index = [w](int x, int y) { return static_cast<int>(y * w + x); };
  auto heuristic = [&](int x, int y) {
    const int dx = std::abs(x - gx), dy = std::abs(y - gy);
    return static_cast<float>(std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy));
  };
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int start_index = index(sx, sy), goal_index = index(gx, gy);
  g[start_index] = 0.0f;
  open.push({heuristic(sx, sy), start_index});
  const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float kLen[8] = {1, 1, 1, 1, float(M_SQRT2), float(M_SQRT2), float(M_SQRT2), float(M_SQRT2)};
  const float weight = static_cast<float>(options_.cost_weight / 252.0);
  bool found = false;
  while (!open.empty()) {
    const int cur = open.top().second;
    open.pop();
    if (closed[cur]) continue;
    closed[cur] = 1;
    ++result.expanded_cells;
    if (cur == goal_index) {
      found = true;
      break;
    }
    const int cx = cur % w, cy = cur / w;
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int ni = index(nx, ny);
      if (closed[ni] || !can_enter(cx, cy, nx, ny)) continue;
      // No corner cutting past a cell that may not be entered.
      if (k >= 4 && (!can_enter(cx, cy, cx + kDx[k], cy) || !can_enter(cx, cy, cx, cy + kDy[k]))) {
        continue;
      }
      const float step =
          kLen[k] * (1.0f + weight * std::min<int>(costmap.Cost(nx, ny), Costmap::kInscribed - 1));
      const float cand = g[cur] + step;
      if (cand < g[ni]) {
        g[ni] = cand;
        parent[ni] = cur;
        open.push({cand + heuristic(nx, ny), ni});
      }
    }
  }
  if (!found) {
    result.status = PlanStatus::kNoPath;
    return result;
  }
  std::vector<int> cells;
  for (int c = goal_index; c != -1; c = parent[c]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  for (int c : cells) result.path_map.push_back(grid.CellCenter(c % w, c / w));
  for (size_t i = 1; i < result.path_map.size(); ++i) {
    result.length_m += (result.path_map[i] - result.path_map[i - 1]).norm();
  }
  result.status = PlanStatus::kOk;
  return result;
}

}  // namespace monitor_nav
