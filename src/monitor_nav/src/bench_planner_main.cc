// bench_planner --map M.yaml [--params navigation.yaml] [--pairs N] [--min-distance D] [--seed S]
// Plans N paths between random free cells at least D metres apart (straight line) on the
// inflated map (costmap and planner options from the `navigator` section of the params file) and
// prints the costmap build time and the median and maximum planning times (wall and thread CPU),
// for the planner as configured and for the full-resolution search (coarse_factor 1, the
// reference) on the same pairs, with their ratio and the configured planner's path length excess.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "monitor_common/tool_main.h"
#include "monitor_map/map_io.h"
#include "monitor_nav/costmap.h"
#include "monitor_nav/grid_planner.h"
#include "monitor_nav/navigator.h"

namespace {

constexpr char kUsage[] =
    "usage: bench_planner --map M.yaml [--params navigation.yaml] [--pairs N] "
    "[--min-distance D] [--seed S]";

double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int Run(const monitor_common::ParsedArgs& args) {
  const std::string map_path = args.Get("--map"), params_path = args.Get("--params");
  int pairs = 20;
  double min_distance = 20.0;
  unsigned seed = 1;
  try {
    size_t used = 0;
    std::string v = args.Get("--pairs", "20");
    pairs = std::stoi(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
    v = args.Get("--min-distance", "20");
    min_distance = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
    v = args.Get("--seed", "1");
    seed = static_cast<unsigned>(std::stoul(v, &used));
    if (used != v.size()) throw std::invalid_argument(v);
  } catch (const std::exception&) {
    throw monitor_common::UsageError(
        "--pairs and --seed must be integers, --min-distance a number");
  }
  if (pairs < 1) {
    throw monitor_common::UsageError("--pairs must be >= 1");
  }
  monitor_nav::NavigatorOptions options;
  if (!params_path.empty()) {
    options = monitor_common::OptionsFromYamlFile<monitor_nav::NavigatorOptions>(params_path,
                                                                                 "navigator");
  }
  const monitor_map::OccupancyGrid map = monitor_map::LoadMap(map_path);
  auto t0 = std::chrono::steady_clock::now();
  const monitor_nav::Costmap costmap(
      map, options.costmap, monitor_nav::Footprint(options.footprint).inscribed_radius_m());
  const double costmap_ms = MsSince(t0);
  std::vector<std::pair<int, int>> free_cells;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      if (map.At(x, y) == 0 && costmap.Cost(x, y) == monitor_nav::Costmap::kFree) {
        free_cells.push_back({x, y});
      }
    }
  }
  if (free_cells.empty()) throw std::runtime_error(map_path + ": no free cell");
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, free_cells.size() - 1);
  // The planner as configured, and the reference: the full-resolution search (coarse_factor 1)
  // on the same pairs, in the same process, alternating.
  monitor_nav::PlannerOptions full_options = options.planner;
  full_options.coarse_factor = 1;
  const monitor_nav::GridPlanner planner(options.planner), full(full_options);
  struct Stats {
    std::vector<double> ms, cpu_ms, expanded;
    int ok = 0;
    double longest = 0.0;
  } conf, ref;
  double worst_excess = 0.0, sum_excess = 0.0;
  int compared = 0, attempts = 0;
  auto run = [&](const monitor_nav::GridPlanner& p, const Eigen::Vector2d& s,
                 const Eigen::Vector2d& g, Stats* st) {
    const auto t = std::chrono::steady_clock::now();
    const double c0 = ThreadCpuMs();
    monitor_nav::PlanResult r = p.Plan(costmap, s, g);
    st->cpu_ms.push_back(ThreadCpuMs() - c0);
    st->ms.push_back(MsSince(t));
    st->expanded.push_back(r.expanded_cells);
    if (r.status == monitor_nav::PlanStatus::kOk) {
      ++st->ok;
      st->longest = std::max(st->longest, r.length_m);
    }
    return r;
  };
  while (static_cast<int>(conf.ms.size()) < pairs && attempts < 100 * pairs) {
    ++attempts;
    const auto a = free_cells[pick(rng)], b = free_cells[pick(rng)];
    const Eigen::Vector2d s = map.CellCenter(a.first, a.second);
    const Eigen::Vector2d g = map.CellCenter(b.first, b.second);
    if ((s - g).norm() < min_distance) continue;
    const auto r = run(planner, s, g, &conf);
    const auto f = run(full, s, g, &ref);
    if (r.status == monitor_nav::PlanStatus::kOk && f.status == monitor_nav::PlanStatus::kOk) {
      const double excess = r.length_m / f.length_m - 1.0;
      worst_excess = std::max(worst_excess, excess);
      sum_excess += excess;
      ++compared;
    }
  }
  if (conf.ms.empty()) throw std::runtime_error("no start/goal pair far enough apart");
  auto median_max = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return std::make_pair(median, v.back());
  };
  std::printf(
      "bench_planner: map %dx%d cells at %.3f m, costmap %.1f ms, %zu pairs >= %.1f m "
      "apart\n",
      map.width, map.height, map.resolution_m, costmap_ms, conf.ms.size(), min_distance);
  for (const auto& [name, st] :
       {std::make_pair(
            "configured (coarse_factor " + std::to_string(options.planner.coarse_factor) + ")",
            &conf),
        std::make_pair(std::string("full search (reference)"), &ref)}) {
    const auto wall = median_max(st->ms), cpu = median_max(st->cpu_ms),
               cells = median_max(st->expanded);
    std::printf(
        "  %s: %d found, longest %.1f m; wall median %.1f ms, max %.1f ms; thread CPU median "
        "%.1f ms, max %.1f ms; expanded cells median %.0f, max %.0f\n",
        name.c_str(), st->ok, st->longest, wall.first, wall.second, cpu.first, cpu.second,
        cells.first, cells.second);
  }
  const auto c_cpu = median_max(conf.cpu_ms), r_cpu = median_max(ref.cpu_ms);
  std::printf(
      "  CPU time ratio full / configured: median %.2f, max %.2f; path length over the full "
      "search's: mean %.2f %%, worst %.2f %% (%d pairs)\n",
      r_cpu.first / c_cpu.first, r_cpu.second / c_cpu.second,
      compared ? 100.0 * sum_excess / compared : 0.0, 100.0 * worst_excess, compared);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool("bench_planner", kUsage,
                                {"--map", "--params", "--pairs", "--min-distance", "--seed"}, {},
                                {"--map"});
  return monitor_common::RunTool(tool, argc, argv, Run);
}
