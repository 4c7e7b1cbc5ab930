// sim_coverage: link coverage (link_coverage.h) of the rotating and the fixed antennas, and
// optionally of the arms stopped at N angles around their circle, along a base trajectory (the
// groundtruth.txt of a sim_export run). Prints one line per configuration and a summary.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "monitor_common/atomic_file.h"
#include "monitor_common/command_line.h"
#include "monitor_common/options.h"
#include "monitor_common/robot_geometry.h"
#include "monitor_common/trajectory.h"
#include "monitor_sim/link_coverage.h"
#include "monitor_sim/scenario.h"
#include "monitor_sim/simulator.h"
#include "monitor_sim/world.h"

namespace {

using monitor_common::UsageError;

const char* kUsage =
    "usage: sim_coverage --scenario S.yaml --trajectory GT.txt [--params SIM.yaml] [--robot "
    "ROBOT.yaml]\n"
    "                    [--seed N] [--step S] [--stops N] [--out COVERAGE.csv]\n"
    "  --trajectory  base_link poses in the world (TUM), e.g. groundtruth.txt of sim_export\n"
    "  --params      simulator parameters (rf.*, arm_*), as params/sim.yaml\n"
    "  --seed        reader model seed (default: the scenario's seed, as sim_export)\n"
    "  --step        sample period [s] (default 0.1)\n"
    "  --stops       also the arms stopped at N angles evenly spaced from -pi (default 0)";

struct Row {
  std::string config;
  double phi_rad;
  monitor_sim::LinkCoverage c;
};

int Run(int argc, char** argv) {
  const auto args = monitor_common::ParseArgs(
      argc, argv,
      {"--scenario", "--trajectory", "--params", "--robot", "--seed", "--step", "--stops", "--out"},
      {}, {"--scenario", "--trajectory"});
  if (args.help()) {
    std::cout << kUsage << "\n";
    return 0;
  }
  const double step = args.Number("--step", 0.1, 1e-3, 100.0);
  const int stops = args.Integer("--stops", 0, 0, 360);
  const monitor_sim::Scenario scenario = monitor_sim::LoadScenario(args.Get("--scenario"));
  const unsigned seed =
      static_cast<unsigned>(args.Number("--seed", scenario.seed, 0, 4294967295.0));
  monitor_sim::SimOptions options;
  if (args.Has("--params")) {
    options = monitor_common::OptionsFromYamlFile<monitor_sim::SimOptions>(args.Get("--params"));
  }
  monitor_common::RobotGeometryOptions geometry;
  if (args.Has("--robot")) {
    geometry = monitor_common::OptionsFromYamlFile<monitor_common::RobotGeometryOptions>(
        args.Get("--robot"));
  }
  const auto base = monitor_common::Trajectory::LoadTum(args.Get("--trajectory"));
  if (base.size() < 2) throw std::runtime_error(args.Get("--trajectory") + ": fewer than 2 poses");
  const monitor_sim::World world(scenario);
  const monitor_sim::ReaderModel model(world, options.rf, seed);

  monitor_common::ArmMotionOptions arm;
  arm.omega_rad_s = options.arm_omega_rad_s;
  arm.phi0_rad = options.arm_phi0_rad;
  arm.fixed_angle_rad = options.arm_fixed_angle_rad;
  arm.lower_phase_offset_rad = options.arm_lower_phase_offset_rad;
  std::vector<Row> rows;
  auto add = [&](const std::string& config, const std::string& mode, double phi) {
    monitor_common::ArmMotionOptions a = arm;
    a.mode = mode;
    if (mode == "fixed") a.fixed_angle_rad = phi;
    rows.push_back({config, phi, monitor_sim::TrajectoryCoverage(model, geometry, base, a, step)});
  };
  add("rotating", "rotating", std::nan(""));
  add("fixed", "fixed", arm.fixed_angle_rad);
  for (int i = 0; i < stops; ++i) add("stop", "fixed", -M_PI + 2.0 * M_PI * i / stops);
  double circle = 0.0;
  for (int i = 0; i < stops; ++i) circle += rows[2 + i].c.union_tag_s / stops;

  std::string csv =
      "config,phi_rad,union_tag_s,port1_tag_s,port2_tag_s,port3_tag_s,port4_tag_s,"
      "duration_s\n";
  for (const Row& r : rows) {
    char buf[256];
    const auto& p = r.c.port_tag_s;
    std::snprintf(buf, sizeof(buf), "%s,%.6f,%.1f,%.1f,%.1f,%.1f,%.1f,%.3f\n", r.config.c_str(),
                  r.phi_rad, r.c.union_tag_s, p[0], p[1], p[2], p[3], r.c.duration_s);
    csv += buf;
    std::string label = r.config;
    if (!std::isnan(r.phi_rad)) {
      std::snprintf(buf, sizeof(buf), " %+.3f rad (%+.0f deg)", r.phi_rad, r.phi_rad * 180 / M_PI);
      label += buf;
    }
    std::snprintf(buf, sizeof(buf),
                  "; %.1f tags powered on average; ports 1-4 %.0f / %.0f / %.0f / %.0f tag-s",
                  r.c.union_tag_s / r.c.duration_s, p[0], p[1], p[2], p[3]);
    std::printf("%-30s union %.0f tag-s%s", label.c_str(), r.c.union_tag_s, buf);
    if (stops > 0) std::printf(" (%.3f of the circle mean)", r.c.union_tag_s / circle);
    std::printf("\n");
  }
  if (args.Has("--out")) monitor_common::WriteFileAtomically(args.Get("--out"), csv);
  std::printf("sim_coverage: %s, %.1f s every %g s; rotating / fixed union coverage = %.3f",
              scenario.name.c_str(), rows[0].c.duration_s, step,
              rows[0].c.union_tag_s / rows[1].c.union_tag_s);
  if (stops > 0) {
    std::printf("; rotating / circle mean = %.3f, fixed / circle mean = %.3f",
                rows[0].c.union_tag_s / circle, rows[1].c.union_tag_s / circle);
  }
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "sim_coverage: " << e.what() << "\n" << kUsage << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sim_coverage: " << e.what() << "\n";
    return 1;
  }
}
