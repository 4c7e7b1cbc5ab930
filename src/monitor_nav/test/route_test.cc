#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "monitor_nav/route.h"
#include "monitor_nav/shelf_distance.h"

namespace monitor_nav {
namespace {

const char* kGood = R"(frame_id: map
speed_m_s: 0.10
rounds: 3
closed: true
lateral_tolerance_m: 0.05
waypoints:
  - {x_m: 2.2, y_m: 4.0, shelf_side: left, standoff_m: 0.60}
  - {x_m: 6.8, y_m: 4.0}
  - {x_m: 6.8, y_m: 3.2, shelf_side: none}
  - {x_m: 2.2, y_m: 3.2, shelf_side: right, standoff_m: 0.9}
)";

TEST(RouteTest, ParsesAGoodRoute) {
  const InventoryRoute r = ParseRoute(kGood, "r.yaml");
  EXPECT_EQ(r.frame_id, "map");
  EXPECT_DOUBLE_EQ(r.speed_m_s, 0.10);
  EXPECT_EQ(r.rounds, 3);
  EXPECT_TRUE(r.closed);
  ASSERT_EQ(r.waypoints.size(), 4u);
  EXPECT_EQ(r.segment_count(), 4);
  EXPECT_EQ(r.waypoints[0].shelf_side, ShelfSide::kLeft);
  EXPECT_DOUBLE_EQ(r.waypoints[0].standoff_m, 0.60);
  EXPECT_EQ(r.waypoints[1].shelf_side, ShelfSide::kNone);
  EXPECT_EQ(r.waypoints[3].shelf_side, ShelfSide::kRight);
  EXPECT_EQ(&r.segment_end(3), &r.waypoints[0]);
  EXPECT_DOUBLE_EQ(r.waypoints[1].position_m.x(), 6.8);
}

// Replaces the first occurrence of `from` in the good route.
std::string Edit(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

void ExpectError(const std::string& text, const std::string& want) {
  try {
    ParseRoute(text, "r.yaml");
    ADD_FAILURE() << "no error, wanted " << want;
  } catch (const RouteError& e) {
    EXPECT_EQ(std::string(e.what()), want);
  }
}

TEST(RouteTest, EveryErrorNamesLineAndKey) {
  ExpectError(Edit("speed_m_s: 0.10", "speed_m_s: fast"),
              "r.yaml:2: speed_m_s: expected a number, got 'fast'");
  ExpectError(Edit("speed_m_s: 0.10", "speed_m_s: 0"),
              "r.yaml:2: speed_m_s: must be in (0, 1] m/s");
  ExpectError(Edit("rounds: 3", "rounds: 0"), "r.yaml:3: rounds: must be >= 1");
  ExpectError(Edit("rounds: 3", "rounds: 2.5"), "r.yaml:3: rounds: expected an integer, got '2.5'");
  ExpectError(Edit("closed: true", "closed: maybe"),
              "r.yaml:4: closed: expected true or false, got 'maybe'");
  ExpectError(Edit("lateral_tolerance_m: 0.05", "lateral_tolerance_m: -1"),
              "r.yaml:5: lateral_tolerance_m: must be > 0");
  ExpectError(Edit("rounds: 3", "round: 3"), "r.yaml:3: round: unknown key");
  ExpectError(Edit("standoff_m: 0.60", "standoff_m: -0.6"),
              "r.yaml:7: waypoints[0].standoff_m: must be > 0");
  ExpectError(Edit(", standoff_m: 0.60", ""),
              "r.yaml:7: waypoints[0].standoff_m: required with shelf_side");
  ExpectError(Edit("shelf_side: left", "shelf_side: up"),
              "r.yaml:7: waypoints[0].shelf_side: expected left, right or none, got 'up'");
  ExpectError(Edit("{x_m: 6.8, y_m: 4.0}", "{x_m: 6.8}"), "r.yaml:8: waypoints[1].y_m: missing");
  ExpectError(Edit("{x_m: 6.8, y_m: 4.0}", "{x_m: 6.8, y_m: .nan}"),
              "r.yaml:8: waypoints[1].y_m: must be finite");
  ExpectError(Edit("{x_m: 6.8, y_m: 4.0}", "{x_m: 6.8, y_m: 4.0, z_m: 1}"),
              "r.yaml:8: waypoints[1].z_m: unknown key");
  ExpectError(Edit("{x_m: 6.8, y_m: 4.0}", "[6.8, 4.0]"),
              "r.yaml:8: waypoints[1]: expected a map with x_m, y_m");
  ExpectError(Edit("{x_m: 6.8, y_m: 4.0}", "{x_m: 2.2, y_m: 4.0}"),
              "r.yaml:8: waypoints[1]: same position as the previous waypoint");
  ExpectError("speed_m_s: 0.1\n", "r.yaml: waypoints: missing");
  ExpectError("waypoints: 3\n", "r.yaml:1: waypoints: expected a list of waypoints");
  ExpectError("waypoints:\n  - {x_m: 1, y_m: 1}\n",
              "r.yaml:2: waypoints: needs at least 2 waypoints");
  ExpectError("- 1\n", "r.yaml: expected a map with 'waypoints'");
  ExpectError(
      "closed: false\nwaypoints:\n  - {x_m: 1, y_m: 1}\n"
      "  - {x_m: 2, y_m: 1, shelf_side: left, standoff_m: 0.5}\n",
      "r.yaml:4: waypoints[1].shelf_side: the last waypoint of an open route starts no "
      "segment");
  ExpectError("waypoints:\n  - {x_m: 1, y_m: 1}\n  - {x_m: 2, y_m: 1}\n  - {x_m: 1, y_m: 1}\n",
              "r.yaml:4: waypoints: a closed route must not repeat its first waypoint");
  try {
    ParseRoute("waypoints: [\n", "r.yaml");
    ADD_FAILURE();
  } catch (const RouteError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("r.yaml:", 0), 0u) << e.what();
  }
  EXPECT_THROW(LoadRoute("/nonexistent/route.yaml"), RouteError);
}

// Scan points of a wall at lateral distance d (side +1 left), angle a, with noise and clutter.
std::vector<Eigen::Vector2d> ShelfScan(double d, double side, double angle, double noise,
                                       unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<Eigen::Vector2d> pts;
  for (double x = -1.5; x <= 1.5; x += 0.02) {
    pts.push_back({x, side * (d + std::tan(angle) * x) / 1.0 + n(rng)});
  }
  for (double x = -1.5; x <= 1.5; x += 0.05) pts.push_back({x, -side * 1.2});  // other side
  pts.push_back({0.3, side * 0.3});                                            // clutter
  pts.push_back({NAN, 0.0});
  return pts;
}

TEST(ShelfDistanceTest, FitsDistanceOnEitherSide) {
  const ShelfDistanceOptions o;
  for (double side : {1.0, -1.0}) {
    const ShelfFit f = FitShelfLine(ShelfScan(0.6, side, 0.0, 0.005, 3),
                                    side > 0 ? ShelfSide::kLeft : ShelfSide::kRight, o);
    ASSERT_TRUE(f.valid) << f.reason;
    EXPECT_NEAR(f.distance_m, 0.6, 0.004);
    EXPECT_NEAR(f.angle_rad, 0.0, 0.02);
  }
  // Tilted robot: the perpendicular distance is d * cos(angle).
  const ShelfFit t = FitShelfLine(ShelfScan(0.6, 1.0, 0.1, 0.003, 4), ShelfSide::kLeft, o);
  ASSERT_TRUE(t.valid) << t.reason;
  EXPECT_NEAR(t.distance_m, 0.6 * std::cos(0.1), 0.004);
  EXPECT_NEAR(t.angle_rad, 0.1, 0.02);
}

TEST(ShelfDistanceTest, RejectsBadFits) {
  ShelfDistanceOptions o;
  EXPECT_FALSE(FitShelfLine({}, ShelfSide::kLeft, o).valid);
  EXPECT_FALSE(FitShelfLine(ShelfScan(0.6, 1.0, 0.0, 0.0, 1), ShelfSide::kNone, o).valid);
  // Shelf only on the right; asked for the left.
  EXPECT_FALSE(FitShelfLine(ShelfScan(2.0, 1.0, 0.0, 0.0, 1), ShelfSide::kLeft, o).valid);
  // Too steep.
  EXPECT_FALSE(FitShelfLine(ShelfScan(0.6, 1.0, 0.5, 0.0, 1), ShelfSide::kLeft, o).valid);
  // A short stub (shelf end) is not enough.
  std::vector<Eigen::Vector2d> stub;
  for (double x = 0.0; x < 0.2; x += 0.01) stub.push_back({x, 0.6});
  const ShelfFit s = FitShelfLine(stub, ShelfSide::kLeft, o);
  EXPECT_FALSE(s.valid);
  EXPECT_FALSE(s.reason.empty());
  EXPECT_EQ(o.Validate(), "");
  o.min_points = 1;
  EXPECT_NE(o.Validate().find("min_points"), std::string::npos);
}

}  // namespace
}  // namespace monitor_nav
