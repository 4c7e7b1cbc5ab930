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
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartOffMap:
      return "start is off the map";
    case PlanStatus::kGoalOffMap:
      return "goal is off the map";
    case PlanStatus::kStartInObstacle:
      return "start is in an obstacle";
    case PlanStatus::kGoalInObstacle:
      return "goal is in an obstacle or too close to one";
    case PlanStatus::kNoPath:
      return "no path to the goal";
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
  // Octile distance, times 1 + 1e-4 to break the ties between the many equal-f cells of open
  // areas (fewer expansions; the path stays within 0.01 % of the optimum).
  auto heuristic = [&](int x, int y) {
    const int dx = std::abs(x - gx), dy = std::abs(y - gy);
    return static_cast<float>((std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy)) * 1.0001);
  };
  using Entry = std::pair<float, int>;
  std::vector<Entry> heap_storage;
  heap_storage.reserve(1 << 16);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open(std::greater<Entry>(),
                                                                           std::move(heap_storage));
  const int start_index = index(sx, sy), goal_index = index(gx, gy);
  g[start_index] = 0.0f;
  open.push({heuristic(sx, sy), start_index});
  // Straight neighbours first (0..3), then the diagonals (4..7), each diagonal between the two
  // straight ones it must not cut: kSide[k - 4].
  const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int kSide[4][2] = {{0, 2}, {0, 3}, {1, 2}, {1, 3}};
  const float kLen[8] = {
      1, 1, 1, 1, float(M_SQRT2), float(M_SQRT2), float(M_SQRT2), float(M_SQRT2)};
  const float weight = static_cast<float>(options_.cost_weight / 252.0);
  bool found = false;
  while (!open.empty()) {
    const auto [f, cur] = open.top();
    open.pop();
    if (closed[cur]) continue;
    closed[cur] = 1;
    ++result.expanded_cells;
    if (cur == goal_index) {
      found = true;
      break;
    }
    const int cx = cur % w, cy = cur / w;
    const bool cur_inscribed = costmap.Cost(cx, cy) == Costmap::kInscribed;
    bool enter[8];
    uint8_t cost[8];
    for (int k = 0; k < 8; ++k) {
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      enter[k] = false;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      cost[k] = costmap.Cost(nx, ny);
      // From an inscribed cell the search may step onto inscribed cells (escape), never else.
      enter[k] = cost[k] < Costmap::kInscribed || (cost[k] == Costmap::kInscribed && cur_inscribed);
      // No corner cutting past a cell that may not be entered.
      if (k >= 4 && enter[k]) enter[k] = enter[kSide[k - 4][0]] && enter[kSide[k - 4][1]];
    }
    for (int k = 0; k < 8; ++k) {
      if (!enter[k]) continue;
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      const int ni = index(nx, ny);
      if (closed[ni]) continue;
      const float step =
          kLen[k] * (1.0f + weight * std::min<int>(cost[k], Costmap::kInscribed - 1));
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
