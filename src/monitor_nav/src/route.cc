#include "monitor_nav/route.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace monitor_nav {

const char* ShelfSideName(ShelfSide s) {
  switch (s) {
    case ShelfSide::kNone:
      return "none";
    case ShelfSide::kLeft:
      return "left";
    case ShelfSide::kRight:
      return "right";
  }
  return "?";
}

int InventoryRoute::segment_count() const {
  const int n = static_cast<int>(waypoints.size());
  if (n < 2) return 0;
  return closed ? n : n - 1;
}

namespace {

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    std::string where = source_;
    if (node && node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
    throw RouteError(where + ": " + key + ": " + what);
  }

  void CheckKeys(const YAML::Node& map, const std::string& prefix,
                 const std::set<std::string>& allowed) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) Fail(kv.first, prefix + key, "unknown key");
    }
  }

  double Number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected a number");
    double v;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, key, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) Fail(node, key, "must be finite");
    return v;
  }

  int Integer(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected an integer");
    try {
      return node.as<int>();
    } catch (const YAML::Exception&) {
      Fail(node, key, "expected an integer, got '" + node.Scalar() + "'");
    }
  }

  bool Bool(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(node, key, "expected true or false");
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(node, key, "expected true or false, got '" + node.Scalar() + "'");
    }
  }

 private:
  std::string source_;
};

}  // namespace

InventoryRoute ParseRoute(const std::string& text, const std::string& source) {
  Parser parser(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw RouteError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root || !root.IsMap()) throw RouteError(source + ": expected a map with 'waypoints'");
  parser.CheckKeys(
      root, "", {"frame_id", "speed_m_s", "rounds", "closed", "lateral_tolerance_m", "waypoints"});
  InventoryRoute route;
  if (root["frame_id"]) {
    if (!root["frame_id"].IsScalar() || root["frame_id"].Scalar().empty()) {
      parser.Fail(root["frame_id"], "frame_id", "expected a frame name");
    }
    route.frame_id = root["frame_id"].Scalar();
  }
  if (root["speed_m_s"]) {
    route.speed_m_s = parser.Number(root["speed_m_s"], "speed_m_s");
    if (!(route.speed_m_s > 0.0 && route.speed_m_s <= 1.0)) {
      parser.Fail(root["speed_m_s"], "speed_m_s", "must be in (0, 1] m/s");
    }
  }
  if (root["rounds"]) {
    route.rounds = parser.Integer(root["rounds"], "rounds");
    if (route.rounds < 1) parser.Fail(root["rounds"], "rounds", "must be >= 1");
  }
  if (root["closed"]) route.closed = parser.Bool(root["closed"], "closed");
  if (root["lateral_tolerance_m"]) {
    route.lateral_tolerance_m = parser.Number(root["lateral_tolerance_m"], "lateral_tolerance_m");
    if (!(route.lateral_tolerance_m > 0.0)) {
      parser.Fail(root["lateral_tolerance_m"], "lateral_tolerance_m", "must be > 0");
    }
  }
  const YAML::Node wps = root["waypoints"];
  if (!wps) throw RouteError(source + ": waypoints: missing");
  if (!wps.IsSequence()) parser.Fail(wps, "waypoints", "expected a list of waypoints");
  if (wps.size() < 2) parser.Fail(wps, "waypoints", "needs at least 2 waypoints");
  for (size_t i = 0; i < wps.size(); ++i) {
    const YAML::Node w = wps[i];
    const std::string key = "waypoints[" + std::to_string(i) + "]";
    if (!w.IsMap()) parser.Fail(w, key, "expected a map with x_m, y_m");
    parser.CheckKeys(w, key + ".", {"x_m", "y_m", "shelf_side", "standoff_m"});
    RouteWaypoint wp;
    for (const char* axis : {"x_m", "y_m"}) {
      if (!w[axis]) parser.Fail(w, key + "." + axis, "missing");
    }
    wp.position_m = {parser.Number(w["x_m"], key + ".x_m"), parser.Number(w["y_m"], key + ".y_m")};
    if (w["shelf_side"]) {
      const std::string side = w["shelf_side"].IsScalar() ? w["shelf_side"].Scalar() : "";
      if (side == "left") {
        wp.shelf_side = ShelfSide::kLeft;
      } else if (side == "right") {
        wp.shelf_side = ShelfSide::kRight;
      } else if (side == "none") {
        wp.shelf_side = ShelfSide::kNone;
      } else {
        parser.Fail(w["shelf_side"], key + ".shelf_side",
                    "expected left, right or none, got '" + side + "'");
      }
    }
    if (w["standoff_m"]) {
      wp.standoff_m = parser.Number(w["standoff_m"], key + ".standoff_m");
      if (!(wp.standoff_m > 0.0)) parser.Fail(w["standoff_m"], key + ".standoff_m", "must be > 0");
    } else if (wp.shelf_side != ShelfSide::kNone) {
      parser.Fail(w, key + ".standoff_m", "required with shelf_side");
    }
    if (!route.waypoints.empty() &&
        (wp.position_m - route.waypoints.back().position_m).norm() < 1e-3) {
      parser.Fail(w, key, "same position as the previous waypoint");
    }
    route.waypoints.push_back(wp);
  }
  if (!route.closed && route.waypoints.back().shelf_side != ShelfSide::kNone) {
    parser.Fail(wps[wps.size() - 1], "waypoints[" + std::to_string(wps.size() - 1) + "].shelf_side",
                "the last waypoint of an open route starts no segment");
  }
  if (route.closed &&
      (route.waypoints.front().position_m - route.waypoints.back().position_m).norm() < 1e-3) {
    parser.Fail(wps[wps.size() - 1], "waypoints",
                "a closed route must not repeat its first waypoint");
  }
  return route;
}

InventoryRoute LoadRoute(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RouteError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseRoute(ss.str(), path);
}

}  // namespace monitor_nav
