// grid_from_poses --carmen LOG[.gz] --resolution 0.05 --out M.yaml [--params F.yaml]
// Occupancy map with known poses (the FLASER x, y, theta fields), written as map_server YAML + PGM.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "monitor_common/csv.h"
#include "monitor_common/options.h"
#include "monitor_common/tool_main.h"
#include "monitor_map/carmen_log.h"
#include "monitor_map/grid_builder.h"
#include "monitor_map/map_io.h"

namespace {

constexpr char kUsage[] =
    "usage: grid_from_poses --carmen LOG[.gz] --resolution 0.05 --out M.yaml [--params F.yaml]";

int Run(const monitor_common::ParsedArgs& args) {
  const std::string carmen = args.Get("--carmen"), out = args.Get("--out"),
                    params = args.Get("--params"), resolution = args.Get("--resolution");
  if (args.Has("--resolution") && resolution.empty()) {
    throw monitor_common::UsageError("--resolution must be a number > 0, got ''");
  }
  monitor_map::GridBuilderOptions options;
  if (!params.empty()) {
    options = monitor_common::OptionsFromYamlFile<monitor_map::GridBuilderOptions>(params);
  }
  if (!resolution.empty()) {
    char* end = nullptr;
    options.resolution_m = std::strtod(resolution.c_str(), &end);
    if (end == resolution.c_str() || *end != '\0' || !(options.resolution_m > 0.0)) {
      throw monitor_common::UsageError("--resolution must be a number > 0, got '" + resolution +
                                       "'");
    }
  }
  const std::vector<monitor_map::CarmenScan> scans = monitor_map::ReadCarmenScans(carmen);
  if (scans.empty()) throw std::runtime_error(carmen + ": no FLASER or ROBOTLASER1 line");
  const monitor_map::OccupancyGrid grid = monitor_map::BuildGridFromScans(scans, options);
  monitor_map::SaveMap(grid, out);
  size_t occupied = 0, free = 0;
  for (int8_t v : grid.data) {
    occupied += v == 100;
    free += v == 0;
  }
  std::printf(
      "grid_from_poses: %zu scans -> %s (%dx%d cells at %.3f m, origin %.3f %.3f; %zu "
      "occupied, %zu free)\n",
      scans.size(), out.c_str(), grid.width, grid.height, grid.resolution_m, grid.origin_x_m,
      grid.origin_y_m, occupied, free);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool("grid_from_poses", kUsage,
                                {"--carmen", "--out", "--resolution", "--params"}, {},
                                {"--carmen", "--out"});
  return monitor_common::RunTool(tool, argc, argv, Run);
}
