// amcl_offline --map M.yaml --carmen LOG[.gz] --out traj.txt [--initial x,y,theta | --global]
//              [--params F.yaml] [--laser-offset x,y,theta]
// AMCL over a CARMEN log: one update per FLASER/ROBOTLASER1 line (subject to update_min_d /
// update_min_a), odometry from the line's odom fields, one TUM pose per scan.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "monitor_amcl/amcl.h"
#include "monitor_amcl/carmen_localization.h"
#include "monitor_common/csv.h"
#include "monitor_common/options.h"
#include "monitor_common/tool_main.h"
#include "monitor_map/carmen_log.h"
#include "monitor_map/map_io.h"

namespace {

constexpr char kUsage[] =
    "usage: amcl_offline --map M.yaml --carmen LOG[.gz] --out traj.txt "
    "[--initial x,y,theta | --global] [--params F.yaml] [--laser-offset x,y,theta]";

Eigen::Vector3d Triplet(const std::string& flag, const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x)) {
      throw monitor_common::UsageError(flag + " expects x,y,theta (numbers), got '" + text + "'");
    }
    v.push_back(x);
  }
  if (v.size() != 3) {
    throw monitor_common::UsageError(flag + " expects x,y,theta, got '" + text + "'");
  }
  return {v[0], v[1], v[2]};
}

int Run(const monitor_common::ParsedArgs& args) {
  const std::string map_path = args.Get("--map"), carmen = args.Get("--carmen"),
                    out = args.Get("--out"), params = args.Get("--params"),
                    initial = args.Get("--initial"), offset = args.Get("--laser-offset");
  const bool global = args.Has("--global");
  if (global && !initial.empty()) {
    throw monitor_common::UsageError("--initial and --global exclude each other");
  }
  Eigen::Vector3d initial_pose = Eigen::Vector3d::Zero(), laser_offset = Eigen::Vector3d::Zero();
  if (!initial.empty()) initial_pose = Triplet("--initial", initial);
  if (!offset.empty()) laser_offset = Triplet("--laser-offset", offset);
  // The tool's defaults: the core's, with one filter update per laser line (DESIGN.md item 3)
  // and room for a global initialization (KLD shrinks the set once converged).
  monitor_amcl::AmclOptions options;
  options.update_min_d = 0.0;
  options.update_min_a = 0.0;
  options.max_particles = 20000;
  if (!params.empty()) {
    options = monitor_common::OptionsFromYamlFile<monitor_amcl::AmclOptions>(params);
  }
  const monitor_map::OccupancyGrid grid = monitor_map::LoadMap(map_path);
  const std::vector<monitor_map::CarmenScan> scans = monitor_map::ReadCarmenScans(carmen);
  if (scans.empty()) throw std::runtime_error(carmen + ": no FLASER or ROBOTLASER1 line");
  monitor_amcl::Amcl amcl(options);
  amcl.SetMap(grid);
  if (global) {
    amcl.InitializeGlobal();
  } else if (!initial.empty()) {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    cov.diagonal() << options.initial_cov_xx, options.initial_cov_yy, options.initial_cov_aa;
    amcl.InitializePose(initial_pose, cov);
  } else {
    amcl.InitializeFromOptions();
  }
  const std::vector<monitor_amcl::LocalizedScan> poses =
      monitor_amcl::LocalizeScans(&amcl, scans, offset.empty() ? nullptr : &laser_offset);
  monitor_amcl::SaveTumPoses(out, poses);
  std::vector<double> ms;
  for (const auto& p : poses) {
    if (p.updated) ms.push_back(p.update_ms);
  }
  std::sort(ms.begin(), ms.end());
  const auto& st = amcl.stats();
  std::printf(
      "amcl_offline: %zu scans -> %s (%lld updates, %lld resamples, %lld boosts, %zu "
      "particles at the end, median update %.3f ms; rejected %lld scans, %lld odometry, %lld "
      "odometry jumps)\n",
      scans.size(), out.c_str(), static_cast<long long>(st.updates),
      static_cast<long long>(st.resamples), static_cast<long long>(st.boosts),
      amcl.particles().size(), ms.empty() ? 0.0 : ms[ms.size() / 2],
      static_cast<long long>(st.rejected_scans), static_cast<long long>(st.rejected_odometry),
      static_cast<long long>(st.odometry_jumps));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool(
      "amcl_offline", kUsage,
      {"--map", "--carmen", "--out", "--params", "--initial", "--laser-offset"}, {"--global"},
      {"--map", "--carmen", "--out"});
  return monitor_common::RunTool(tool, argc, argv, Run);
}
