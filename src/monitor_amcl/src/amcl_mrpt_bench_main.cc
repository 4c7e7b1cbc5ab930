// amcl_mrpt_bench --map M.yaml --carmen NOISY.log --truth TRUTH.log [--particles N] [--seed S]
//                 [--params F.yaml]
// (--params: this package's AMCL options, e.g. params/amcl_offline.yaml; the particle count,
// update thresholds, beam count and seed are then set as without it.)
// Side by side on the same log, in one process: this package's AMCL and MRPT's
// CMonteCarloLocalization2D (the reference), both with N fixed particles, all beams, the same
// likelihood-field parameters and comparable motion noise. Prints per-update CPU time (median,
// thread clock) and accuracy against the ground-truth poses of TRUTH.log, and the speed ratio.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CMonteCarloLocalization2D.h>

#include "monitor_amcl/amcl.h"
#include "monitor_amcl/carmen_localization.h"
#include "monitor_common/options.h"
#include "monitor_common/robot_geometry.h"
#include "monitor_common/tool_main.h"
#include "monitor_map/carmen_log.h"
#include "monitor_map/map_io.h"

namespace {

double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct Accuracy {
  double rmse_m = 0, rmse_deg = 0, max_m = 0, median_ms = 0;
  int n = 0;
};

Accuracy Evaluate(const std::vector<Eigen::Vector3d>& est, const std::vector<double>& ms,
                  const std::vector<monitor_map::CarmenScan>& truth, size_t skip) {
  Accuracy a;
  double s2 = 0, a2 = 0;
  for (size_t i = skip; i < est.size(); ++i) {
    const double e = (est[i].head<2>() - truth[i].pose.head<2>()).norm();
    const double da = monitor_common::WrapAngle(est[i].z() - truth[i].pose.z());
    s2 += e * e;
    a2 += da * da;
    a.max_m = std::max(a.max_m, e);
    ++a.n;
  }
  a.rmse_m = std::sqrt(s2 / std::max(1, a.n));
  a.rmse_deg = std::sqrt(a2 / std::max(1, a.n)) * 180.0 / M_PI;
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  a.median_ms = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  return a;
}

constexpr char kUsage[] =
    "usage: amcl_mrpt_bench --map M.yaml --carmen NOISY.log --truth TRUTH.log "
    "[--particles N] [--seed S] [--params F.yaml]";

int Run(const monitor_common::ParsedArgs& args) {
  const std::string map_path = args.Get("--map"), carmen = args.Get("--carmen"),
                    truth_path = args.Get("--truth");
  const int particles = std::atoi(args.Get("--particles", "2000").c_str());
  const int seed = std::atoi(args.Get("--seed", "1").c_str());
  if (particles < 1) throw monitor_common::UsageError("--particles must be >= 1");
  const monitor_map::OccupancyGrid grid = monitor_map::LoadMap(map_path);
  const auto scans = monitor_map::ReadCarmenScans(carmen);
  const auto truth = monitor_map::ReadCarmenScans(truth_path);
  if (scans.size() != truth.size() || scans.empty()) {
    throw std::runtime_error("the noisy and the truth logs must have the same laser lines");
  }
  const Eigen::Vector3d start = truth[0].pose;
  const double init_std_m = 0.1, init_std_rad = 0.05;

  // --- This package's AMCL: fixed particle count, every scan, all beams.
  monitor_amcl::AmclOptions o;
  if (!args.Get("--params").empty()) {
    o = monitor_common::OptionsFromYamlFile<monitor_amcl::AmclOptions>(args.Get("--params"));
  }
  o.min_particles = o.max_particles = particles;
  o.update_min_d = o.update_min_a = 0.0;
  o.laser_max_beams = 180;
  o.seed = seed;
  monitor_amcl::Amcl amcl(o);
  amcl.SetMap(grid);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << init_std_m * init_std_m, init_std_m * init_std_m, init_std_rad * init_std_rad;
  amcl.InitializePose(start, cov);
  std::vector<Eigen::Vector3d> ours;
  std::vector<double> ours_ms;
  for (const auto& scan : scans) {
    const monitor_amcl::LaserScan2D laser = monitor_amcl::ScanFromCarmen(scan, o, nullptr);
    const double t0 = ThreadCpuMs();
    const bool updated = amcl.ProcessScan(scan.odom, laser);
    const double dt = ThreadCpuMs() - t0;
    if (updated) ours_ms.push_back(dt);
    ours.push_back(amcl.MapPose(scan.odom));
  }

  // --- MRPT CMonteCarloLocalization2D on the same grid (cell value = probability of free).
  auto mrpt_map = mrpt::maps::COccupancyGridMap2D::Create(
      grid.origin_x_m, grid.origin_x_m + grid.width * grid.resolution_m, grid.origin_y_m,
      grid.origin_y_m + grid.height * grid.resolution_m, grid.resolution_m);
  for (int cy = 0; cy < grid.height; ++cy) {
    for (int cx = 0; cx < grid.width; ++cx) {
      const int v = grid.At(cx, cy);
      const Eigen::Vector2d c = grid.CellCenter(cx, cy);
      mrpt_map->setPos(c.x(), c.y(), v < 0 ? 0.5f : (v >= 65 ? 0.0f : 1.0f));
    }
  }
  auto& lo = mrpt_map->likelihoodOptions;
  lo.likelihoodMethod = mrpt::maps::COccupancyGridMap2D::lmLikelihoodField_Thrun;
  lo.LF_stdHit = static_cast<float>(o.laser_sigma_hit);
  lo.LF_zHit = static_cast<float>(o.laser_z_hit);
  lo.LF_zRandom = static_cast<float>(o.laser_z_rand);
  lo.LF_maxRange = static_cast<float>(monitor_amcl::kCarmenDefaultMaxRange);
  lo.LF_decimation = 1;
  lo.LF_maxCorrsDistance = static_cast<float>(o.laser_likelihood_max_dist);
  mrpt::random::getRandomGenerator().randomize(seed);
  mrpt::slam::CMonteCarloLocalization2D pdf(particles);
  pdf.options.metricMap = mrpt_map;
  pdf.options.KLD_params.KLD_minSampleSize = particles;
  pdf.options.KLD_params.KLD_maxSampleSize = particles;
  pdf.resetAroundSetOfPoses({mrpt::math::TPose2D(start.x(), start.y(), start.z())}, particles,
                            2 * init_std_m, 2 * init_std_m, 2 * init_std_rad);
  mrpt::bayes::CParticleFilter pf;
  pf.m_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
  pf.m_options.resamplingMethod = mrpt::bayes::CParticleFilter::prSystematic;
  pf.m_options.adaptiveSampleSize = false;
  pf.m_options.BETA = 0.5;
  // MRPT's Gaussian odometry model: std_xy = a1 d + a2 |dphi|, std_phi = a3 d + a4 |dphi|
  // (standard deviations), set from our variances. (Its Thrun model lost track on this log in
  // our runs even with exact odometry, so it is not used.)
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions mm;
  mm.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
  mm.gaussianModel.a1 = std::sqrt(o.odom_alpha3);
  mm.gaussianModel.a2 = std::sqrt(o.odom_alpha4);
  mm.gaussianModel.a3 = std::sqrt(o.odom_alpha2);
  mm.gaussianModel.a4 = std::sqrt(o.odom_alpha1);
  std::vector<Eigen::Vector3d> ref;
  std::vector<double> ref_ms;
  Eigen::Vector3d last_odom = scans[0].odom;
  for (size_t k = 0; k < scans.size(); ++k) {
    const auto& scan = scans[k];
    const Eigen::Vector3d d = monitor_map::RelativePose2(last_odom, scan.odom);
    last_odom = scan.odom;
    mrpt::obs::CActionRobotMovement2D move;
    move.computeFromOdometry(mrpt::poses::CPose2D(d.x(), d.y(), d.z()), mm);
    mrpt::obs::CActionCollection actions;
    actions.insert(move);
    auto obs = mrpt::obs::CObservation2DRangeScan::Create();
    const size_t n = scan.ranges_m.size();
    obs->resizeScan(n);
    // FLASER beam i at -90 deg + i * inc: a symmetric aperture around yaw -inc/2 ... as MRPT
    // spreads beams over [-aperture/2, aperture/2].
    obs->aperture = static_cast<float>(scan.angle_increment_rad * (n - 1));
    obs->rightToLeft = true;
    obs->maxRange = static_cast<float>(monitor_amcl::kCarmenDefaultMaxRange);
    const double mid = scan.angle_min_rad + 0.5 * scan.angle_increment_rad * (n - 1);
    obs->sensorPose = mrpt::poses::CPose3D(0, 0, 0, mid, 0, 0);
    for (size_t i = 0; i < n; ++i) {
      const float r = scan.ranges_m[i];
      const bool valid = std::isfinite(r) && r > 0.0f && r < obs->maxRange;
      obs->setScanRange(i, valid ? r : obs->maxRange);
      obs->setScanRangeValidity(i, valid);
    }
    mrpt::obs::CSensoryFrame sf;
    sf.insert(obs);
    const double t0 = ThreadCpuMs();
    pf.executeOn(pdf, &actions, &sf);
    ref_ms.push_back(ThreadCpuMs() - t0);
    mrpt::poses::CPose2D mean;
    pdf.getMean(mean);
    ref.emplace_back(mean.x(), mean.y(), mean.phi());
    if (std::getenv("BENCH_DEBUG") && k < 15)
      std::fprintf(stderr, "%zu mrpt %.3f %.3f %.3f truth %.3f %.3f %.3f particles %zu\n", k,
                   mean.x(), mean.y(), mean.phi(), truth[k].pose.x(), truth[k].pose.y(),
                   truth[k].pose.z(), pdf.size());
  }

  const size_t skip = 10;
  const Accuracy a = Evaluate(ours, ours_ms, truth, skip);
  const Accuracy b = Evaluate(ref, ref_ms, truth, skip);
  std::printf(
      "amcl_mrpt_bench: %zu scans, %d particles, 180 beams, seed %d (errors from scan %zu)\n",
      scans.size(), particles, seed, skip);
  std::printf(
      "  monitor_amcl : median %.3f ms/update (thread CPU), RMSE %.4f m %.3f deg, max %.4f m\n",
      a.median_ms, a.rmse_m, a.rmse_deg, a.max_m);
  std::printf(
      "  MRPT MCL2D   : median %.3f ms/update (thread CPU), RMSE %.4f m %.3f deg, max %.4f m\n",
      b.median_ms, b.rmse_m, b.rmse_deg, b.max_m);
  std::printf("  speed ratio MRPT/ours: %.2f\n", b.median_ms / std::max(1e-9, a.median_ms));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool(
      "amcl_mrpt_bench", kUsage,
      {"--map", "--carmen", "--truth", "--particles", "--seed", "--params"}, {},
      {"--map", "--carmen", "--truth"});
  return monitor_common::RunTool(tool, argc, argv, Run);
}
