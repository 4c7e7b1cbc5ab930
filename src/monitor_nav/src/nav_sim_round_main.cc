// nav_sim_round --scenario S.yaml --route R.yaml [--params navigation.yaml]
//               [--safety safety_layer.yaml] [--rounds N] [--box
//               x,y,size[,appear_s[,stay_s]][;...]]
//               [--bias dx,dy] [--seed S] [--appear-min-distance D] [--trace T.csv]
// Drives the route in the simulator's world (drive mode) with the route follower and the safety
// layer, boxes placed on the floor that the map does not have (from the start, or appearing at
// appear_s at least D = 0.9 m (--appear-min-distance) from the robot's centre and staying stay_s),
// and a localization bias; prints one line: completed, time, contacts, minimum clearance, detours,
// recoveries (held by the safety layer: back-offs / re-plans), and the share of the shelf length
// within the route's lateral tolerance with the rms and maximum lateral error.
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "monitor_common/tool_main.h"
#include "monitor_nav/sim_round.h"
#include "monitor_sim/scenario.h"

namespace {

constexpr char kUsage[] =
    "usage: nav_sim_round --scenario S.yaml --route R.yaml [--params navigation.yaml] "
    "[--safety safety_layer.yaml] [--rounds N] [--box "
    "x,y,size[,appear_s[,stay_s]][;...]] [--bias dx,dy] "
    "[--seed S] [--appear-min-distance D] [--trace T.csv]";

bool ParseList(const std::string& s, size_t n, std::vector<double>* out) {
  std::stringstream ss(s);
  std::string item;
  out->clear();
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      out->push_back(std::stod(item, &used));
      if (used != item.size()) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  return out->size() == n;
}

int Run(const monitor_common::ParsedArgs& args) {
  const std::string scenario_path = args.Get("--scenario"), route_path = args.Get("--route"),
                    params_path = args.Get("--params"), safety_path = args.Get("--safety");
  int rounds = -1;
  monitor_nav::SimRoundOptions sim;
  sim.trace_path = args.Get("--trace");
  try {
    if (args.Has("--rounds")) {
      size_t used = 0;
      const std::string v = args.Get("--rounds");
      rounds = std::stoi(v, &used);
      if (used != v.size() || rounds < 1) throw std::invalid_argument(v);
    }
    if (args.Has("--seed")) {
      size_t used = 0;
      const std::string v = args.Get("--seed");
      sim.seed = static_cast<unsigned>(std::stoul(v, &used));
      if (used != v.size()) throw std::invalid_argument(v);
    }
  } catch (const std::exception&) {
    throw monitor_common::UsageError("--rounds must be an integer >= 1, --seed an integer >= 0");
  }
  std::vector<double> xs;
  if (args.Has("--appear-min-distance")) {
    if (!ParseList(args.Get("--appear-min-distance"), 1, &xs) || !(xs[0] >= 0.0)) {
      throw monitor_common::UsageError("--appear-min-distance: not a distance >= 0");
    }
    sim.appear_min_distance_m = xs[0];
  }
  if (args.Has("--box")) {
    std::stringstream boxes(args.Get("--box"));
    std::string box;
    while (std::getline(boxes, box, ';')) {
      if (!(ParseList(box, 3, &xs) || ParseList(box, 4, &xs) || ParseList(box, 5, &xs)) ||
          !(xs[2] > 0)) {
        throw monitor_common::UsageError("--box: '" + box +
                                         "' is not x,y,size[,appear_s[,stay_s]] with size > 0");
      }
      sim.obstacle_appear_s.push_back(xs.size() > 3 ? xs[3] : 0.0);
      sim.obstacle_stay_s.push_back(xs.size() > 4 ? xs[4]
                                                  : std::numeric_limits<double>::infinity());
      monitor_sim::Object o;
      o.name = "box_" + std::to_string(sim.obstacles.size());
      o.center_m = {xs[0], xs[1]};
      o.length_m = o.depth_m = xs[2];
      o.height_m = 1.0;
      sim.obstacles.push_back(o);
    }
  }
  if (args.Has("--bias")) {
    if (!ParseList(args.Get("--bias"), 2, &xs)) {
      throw monitor_common::UsageError("--bias: not dx,dy");
    }
    sim.localization_bias_m = {xs[0], xs[1]};
  }
  const monitor_sim::Scenario scenario = monitor_sim::LoadScenario(scenario_path);
  monitor_nav::InventoryRoute route = monitor_nav::LoadRoute(route_path);
  if (rounds > 0) route.rounds = rounds;
  monitor_nav::RouteFollowerOptions follower;
  if (!params_path.empty()) {
    follower = monitor_common::OptionsFromYamlFile<monitor_nav::RouteFollowerOptions>(
        params_path, "route_follower");
  }
  monitor_nav::SafetyOptions safety;
  if (!safety_path.empty()) {
    // params/safety_layer.yaml also holds the nodelet's own keys: drop them.
    YAML::Node node = monitor_common::LoadYamlFile(safety_path);
    for (const char* key : {"rate_hz", "command_timeout_s", "localization_timeout_s", "base_frame",
                            "use_depth", "depth_timeout_s", "depth"}) {
      if (node.IsMap()) node.remove(key);
    }
    safety = monitor_common::OptionsFromYaml<monitor_nav::SafetyOptions>(node, safety_path);
  }
  const monitor_nav::SimRoundResult r =
      monitor_nav::RunSimRound(scenario, route, follower, safety, sim);
  std::printf(
      "nav_sim_round: %s, %s, %d round(s) in %.1f s, contacts %d, min clearance %.3f m, detours "
      "%d, recoveries %d, safety stops %d, shelf length within +-%.2f m: %.1f %% (%d/%d bins), "
      "without the "
      "length passed waiting / detouring: %.1f %% (%d/%d bins), lateral rms %.4f m, max %.4f "
      "m\n",
      scenario.name.c_str(), r.completed ? "completed" : ("NOT completed: " + r.message).c_str(),
      route.rounds, r.time_s, r.contacts, r.min_clearance_m, r.detours, r.recoveries,
      r.safety_stops, route.lateral_tolerance_m, 100.0 * r.shelf_fraction(), r.shelf_bins_within,
      r.shelf_bins, 100.0 * r.clear_fraction(), r.clear_bins_within, r.clear_bins, r.lateral_rms_m,
      r.lateral_max_abs_m);
  for (const auto& st : r.segments) {
    std::printf(
        "  round %d segment %d: shelf length within %.1f %% (%d/%d bins), rms %.4f m, max %.4f "
        "m\n",
        st.round + 1, st.segment + 1, 100.0 * st.fraction(), st.bins_within, st.bins, st.rms_m,
        st.max_abs_m);
  }
  return r.completed && r.contacts == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool("nav_sim_round", kUsage,
                                {"--scenario", "--route", "--params", "--safety", "--rounds",
                                 "--box", "--bias", "--seed", "--appear-min-distance", "--trace"},
                                {}, {"--scenario", "--route"});
  return monitor_common::RunTool(tool, argc, argv, Run);
}
