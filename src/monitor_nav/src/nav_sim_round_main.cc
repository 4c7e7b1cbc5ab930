// nav_sim_round --scenario S.yaml --route R.yaml [--params navigation.yaml]
//               [--safety safety_layer.yaml] [--rounds N] [--box x,y,size]... [--bias dx,dy]
//               [--seed S] [--trace T.csv]
// Drives the route in the simulator's world (drive mode) with the route follower and the safety
// layer, boxes placed on the floor that the map does not have, and a localization bias; prints
// one line: completed, time, contacts, minimum clearance, detours, and the share of the shelf
// length within the route's lateral tolerance with the rms and maximum lateral error.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "monitor_nav/sim_round.h"
#include "monitor_sim/scenario.h"

namespace {

int Usage() {
  std::cerr << "usage: nav_sim_round --scenario S.yaml --route R.yaml [--params navigation.yaml] "
               "[--safety safety_layer.yaml] [--rounds N] [--box x,y,size]... [--bias dx,dy] "
               "[--seed S] [--trace T.csv]\n";
  return 2;
}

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

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, route_path, params_path, safety_path;
  int rounds = -1;
  monitor_nav::SimRoundOptions sim;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return Usage();
    const std::string v = argv[++i];
    std::vector<double> xs;
    if (a == "--scenario") {
      scenario_path = v;
    } else if (a == "--route") {
      route_path = v;
    } else if (a == "--params") {
      params_path = v;
    } else if (a == "--safety") {
      safety_path = v;
    } else if (a == "--rounds") {
      try {
        rounds = std::stoi(v);
      } catch (const std::exception&) {
        return Usage();
      }
      if (rounds < 1) return Usage();
    } else if (a == "--box" && ParseList(v, 3, &xs) && xs[2] > 0) {
      monitor_sim::Object o;
      o.name = "box_" + std::to_string(sim.obstacles.size());
      o.center_m = {xs[0], xs[1]};
      o.length_m = o.depth_m = xs[2];
      o.height_m = 1.0;
      sim.obstacles.push_back(o);
    } else if (a == "--bias" && ParseList(v, 2, &xs)) {
      sim.localization_bias_m = {xs[0], xs[1]};
    } else if (a == "--trace") {
      sim.trace_path = v;
    } else if (a == "--seed") {
      try {
        sim.seed = static_cast<unsigned>(std::stoul(v));
      } catch (const std::exception&) {
        return Usage();
      }
    } else {
      return Usage();
    }
  }
  if (scenario_path.empty() || route_path.empty()) return Usage();
  try {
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
      for (const char* key :
           {"rate_hz", "command_timeout_s", "localization_timeout_s", "base_frame"}) {
        if (node.IsMap()) node.remove(key);
      }
      safety = monitor_common::OptionsFromYaml<monitor_nav::SafetyOptions>(node, safety_path);
    }
    const monitor_nav::SimRoundResult r =
        monitor_nav::RunSimRound(scenario, route, follower, safety, sim);
    std::printf(
        "nav_sim_round: %s, %s, %d round(s) in %.1f s, contacts %d, min clearance %.3f m, detours "
        "%d, safety stops %d, shelf length within +-%.2f m: %.1f %% (%d/%d bins), lateral rms "
        "%.4f m, max %.4f m\n",
        scenario.name.c_str(), r.completed ? "completed" : ("NOT completed: " + r.message).c_str(),
        route.rounds, r.time_s, r.contacts, r.min_clearance_m, r.detours, r.safety_stops,
        route.lateral_tolerance_m, 100.0 * r.shelf_fraction(), r.shelf_bins_within, r.shelf_bins,
        r.lateral_rms_m, r.lateral_max_abs_m);
    for (const auto& st : r.segments) {
      std::printf(
          "  round %d segment %d: shelf length within %.1f %% (%d/%d bins), rms %.4f m, max %.4f "
          "m\n",
          st.round + 1, st.segment + 1, 100.0 * st.fraction(), st.bins_within, st.bins, st.rms_m,
          st.max_abs_m);
    }
    return r.completed && r.contacts == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "nav_sim_round: " << e.what() << "\n";
    return 1;
  }
}
