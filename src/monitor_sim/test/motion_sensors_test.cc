#include <cmath>

#include <gtest/gtest.h>

#include "monitor_sim/motion.h"
#include "monitor_sim/sensors.h"
#include "monitor_sim/simulator.h"

namespace monitor_sim {
namespace {

Scenario Tiny() { return LoadScenario(std::string(MONITOR_PARAMS_DIR) + "/scenarios/tiny.yaml"); }

double DistanceToLoop(const std::vector<Eigen::Vector2d>& w, const Eigen::Vector2d& p) {
  double best = 1e9;
  for (size_t i = 0; i < w.size(); ++i) {
    const Eigen::Vector2d a = w[i], b = w[(i + 1) % w.size()];
    const double u = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + u * (b - a) - p).norm());
  }
  return best;
}

TEST(MotionTest, ExactUnicycleSteps) {
  MotionOptions o;
  BaseState s;
  s.v_m_s = 0.1;
  for (int i = 0; i < 200; ++i) s = IntegrateStep(s, 0.1, 0.0, 0.005, o);
  EXPECT_NEAR(s.x_m, 0.1, 1e-12);
  EXPECT_NEAR(s.y_m, 0.0, 1e-12);
  EXPECT_NEAR(s.t_s, 1.0, 1e-12);
  // A quarter circle of radius 1 m at v = 0.5, w = 0.5 (pi s).
  BaseState c;
  c.v_m_s = 0.5, c.w_rad_s = 0.5;
  const int n = 1000;
  for (int i = 0; i < n; ++i) c = IntegrateStep(c, 0.5, 0.5, M_PI / n, o);
  EXPECT_NEAR(c.x_m, 1.0, 1e-9);
  EXPECT_NEAR(c.y_m, 1.0, 1e-9);
  EXPECT_NEAR(c.yaw_rad, M_PI / 2, 1e-9);
}

TEST(MotionTest, DriveModelRespectsLimits) {
  MotionOptions o;
  DriveModel d(BaseState(), o);
  d.SetCommand(5.0, 5.0);
  d.Step();
  EXPECT_NEAR(d.state().v_m_s, o.max_accel_m_s2 * o.step_s, 1e-12);
  EXPECT_NEAR(d.state().w_rad_s, o.max_yaw_accel_rad_s2 * o.step_s, 1e-12);
  for (int i = 0; i < 2000; ++i) d.Step();
  EXPECT_NEAR(d.state().v_m_s, o.max_speed_m_s, 1e-12);
  EXPECT_NEAR(d.state().w_rad_s, o.max_yaw_rate_rad_s, 1e-12);
}

TEST(MotionTest, RouteFollowerDrivesTheLoopAtTheRouteSpeed) {
  const Scenario s = Tiny();
  MotionOptions o;
  RouteFollower a(s.route, o, 5), b(s.route, o, 5);
  double max_off = 0.0, max_speed = 0.0;
  while (!a.finished() && a.state().t_s < 200.0) {
    a.Step();
    b.Step();
    max_off =
        std::max(max_off, DistanceToLoop(s.route.waypoints_m, {a.state().x_m, a.state().y_m}));
    max_speed = std::max(max_speed, a.state().v_m_s);
  }
  ASSERT_TRUE(a.finished());
  EXPECT_EQ(a.state().x_m, b.state().x_m);  // deterministic
  EXPECT_NEAR(max_speed, s.route.speed_m_s, 1e-9);
  EXPECT_LT(max_off, 0.15);  // smooth corners cut a little
  EXPECT_NEAR(a.state().x_m, s.route.waypoints_m[0].x(), 0.05);
  EXPECT_NEAR(a.state().y_m, s.route.waypoints_m[0].y(), 0.05);
  const double length = a.path_length_m();
  EXPECT_NEAR(length, 4.8, 1e-9);
  EXPECT_GT(a.state().t_s, 0.85 * length / s.route.speed_m_s);  // corners are cut
  EXPECT_LT(a.state().t_s, length / s.route.speed_m_s + 8.0);
}

TEST(OdometryTest, T265ScaleErrorIsOneToTwoPercent) {
  T265Options o;
  o.heading_random_walk_rad_sqrt_s = 0.0;
  o.position_jitter_m = 0.0;
  o.jump_rate_hz = 0.0;
  o.low_confidence_rate_hz = 0.0;
  for (unsigned seed = 1; seed < 6; ++seed) {
    BaseState truth;
    T265Model t265(o, truth, seed);
    OdomEstimate e;
    for (int i = 1; i <= 2000; ++i) {
      truth.t_s = i * 0.005;
      truth.x_m = 0.001 * i;
      e = t265.Update(truth);
    }
    const double ratio = e.x_m / truth.x_m;
    EXPECT_GE(std::abs(ratio - 1.0), 0.01 - 1e-9);
    EXPECT_LE(std::abs(ratio - 1.0), 0.02 + 1e-9);
    EXPECT_NEAR(ratio, t265.scale(), 1e-9);
  }
}

TEST(OdometryTest, T265DriftsAndReportsLowConfidence) {
  T265Options o;
  o.low_confidence_rate_hz = 0.5;
  BaseState truth;
  T265Model t265(o, truth, 3);
  int low = 0;
  OdomEstimate e;
  for (int i = 1; i <= 20000; ++i) {
    truth.t_s = i * 0.005;
    e = t265.Update(truth);
    low += e.confidence == 1;
  }
  EXPECT_GT(low, 0);
  EXPECT_GT(std::abs(e.yaw_rad), 1e-5);  // heading random walk while standing still
}

TEST(OdometryTest, WheelOdometryWithoutNoiseIsExact) {
  WheelOdomOptions o;
  o.radius_error_std = o.separation_error_std = o.slip_std = o.slip_event_rate_hz = 0.0;
  BaseState truth;
  WheelOdomModel wheel(o, truth, 1);
  MotionOptions m;
  OdomEstimate e;
  for (int i = 0; i < 1000; ++i) {
    truth = IntegrateStep(truth, 0.2, 0.3, 0.02, m);
    e = wheel.Update(truth);
  }
  EXPECT_NEAR(e.x_m, truth.x_m, 1e-5);  // midpoint vs exact arc integration
  EXPECT_NEAR(e.y_m, truth.y_m, 1e-5);
  EXPECT_NEAR(std::remainder(e.yaw_rad - truth.yaw_rad, 2 * M_PI), 0.0, 1e-9);
  // With the default slip noise the estimate drifts.
  WheelOdomModel noisy(WheelOdomOptions(), BaseState(), 1);
  BaseState t2;
  OdomEstimate e2;
  for (int i = 0; i < 1000; ++i) {
    t2 = IntegrateStep(t2, 0.2, 0.3, 0.02, m);
    e2 = noisy.Update(t2);
  }
  EXPECT_GT(std::hypot(e2.x_m - t2.x_m, e2.y_m - t2.y_m), 1e-3);
}

class CountingSink : public SimSink {
 public:
  void OnGroundTruth(const BaseState&) override { ++gt; }
  void OnReads(const std::vector<RfRead>& r) override {
    for (const auto& read : r) {
      EXPECT_GE(read.t_s, last_read_t);
      last_read_t = read.t_s;
    }
    reads += r.size();
  }
  void OnT265(const OdomEstimate&) override { ++t265; }
  void OnWheelOdom(const OdomEstimate&) override { ++wheel; }
  void OnScan(const LaserScan&) override { ++scans; }
  int gt = 0, t265 = 0, wheel = 0, scans = 0;
  size_t reads = 0;
  double last_read_t = -1.0;
};

TEST(SimulatorTest, StreamsAtTheirRates) {
  SimOptions o;
  Simulator sim(Tiny(), o, monitor_common::RobotGeometryOptions(), 1);
  CountingSink sink;
  while (sim.time_s() < 10.0 - 1e-9) sim.Step(&sink);
  EXPECT_EQ(sink.gt, 1001);
  EXPECT_EQ(sink.t265, 2001);
  EXPECT_EQ(sink.wheel, 501);
  EXPECT_EQ(sink.scans, 101);
  EXPECT_GT(sink.reads, 50u);
  EXPECT_FALSE(sim.finished());
  // Rotating arms: antenna 1 (upper) at the top of its circle at t = 0, at the bottom half a turn
  // later; fixed arms: upper antennas at 1.45 m.
  const Simulator fresh(Tiny(), o, monitor_common::RobotGeometryOptions(), 1);
  EXPECT_NEAR(fresh.T_world_antenna(1, 0.0).translation().z(), 1.87, 1e-9);
  EXPECT_NEAR(fresh.T_world_antenna(2, M_PI / 0.48).translation().z(), 0.86, 1e-9);
  const Simulator fixed(Tiny(), o, monitor_common::RobotGeometryOptions(), 1, "fixed");
  EXPECT_NEAR(fixed.T_world_antenna(3, 7.0).translation().z(), 1.45, 1e-6);
  EXPECT_NEAR(fixed.T_world_antenna(4, 9.0).translation().z(), 0.94, 1e-6);
  EXPECT_THROW(Simulator(Tiny(), o, monitor_common::RobotGeometryOptions(), 1, "spinning"),
               std::invalid_argument);
}

}  // namespace
}  // namespace monitor_sim
