// bench_vo [--tum DIR] [--open3d DIR] [--params F.yaml] [--camera cam.yaml] [--sim DIR]
//          [--fusion F.yaml] [--fusion-modes]: our RGB-D
// odometry and OpenCV contrib's cv::rgbd::RgbdOdometry (frame to frame, default parameters) side by
// side in one process on the same frames, on one thread (cv::setNumThreads(1)). Prints ATE / RPE
// (TUM definitions) on the TUM sequence, per-pair relative errors on the Open3D frames, and the
// median time per frame of both with their ratio. Defaults: $MONITOR_DATA/tum_fr1_rpy_first100 and
// $MONITOR_DATA/open3d_rgbd (MONITOR_DATA defaults to ../shared/data). --sim DIR --fusion-modes:
// only our odometry with the T265 prior (frames streamed, not preloaded), then the EKF rows in
// planar and full (6-DoF) mode side by side.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include "monitor_common/options.h"
#include "monitor_common/tool_main.h"
#include "monitor_common/trajectory.h"
#include "monitor_vo/odometry_fusion.h"
#include "monitor_vo/rgbd_odometry.h"
#include "monitor_vo/trajectory_metrics.h"
#include "monitor_vo/tum_dataset.h"

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the calling thread [ms]: unlike the wall clock, not inflated when other processes
// share the core (the machine is shared), so comparable between runs.
double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * ts.tv_sec + 1e-6 * ts.tv_nsec;
}
std::vector<double> g_cpu_ms;  // per-frame thread CPU times of the last RunOurs / RunOpenCv

monitor_vo::RgbdOdometryOptions g_options;  // --params, else the defaults
monitor_vo::CameraOptions g_camera;         // --camera (TUM sequence only), else TUM fr1
bool g_odometry_only = false;               // --odometry-only: the --sim rows without vision
bool g_fusion_modes = false;                // --fusion-modes: EKF planar vs full on --sim
std::string g_visual_traj;  // --visual-traj F: --fusion-modes takes ours + prior from F (TUM)
monitor_vo::OdometryFusionOptions g_fusion;  // --fusion F.yaml (its fusion/ section), else defaults

// --out-dir DIR: each printed trajectory is also written to DIR/<slug>.txt (TUM), for monitor_eval.
std::string g_out_dir;
void SaveIfAsked(const std::string& name, const monitor_common::Trajectory& est) {
  if (g_out_dir.empty()) return;
  std::string slug;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      slug += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!slug.empty() && slug.back() != '_') {
      slug += '_';
    }
  }
  while (!slug.empty() && slug.back() == '_') slug.pop_back();
  est.SaveTum(g_out_dir + "/" + slug + ".txt");
}

struct Frame {
  double t_s;
  cv::Mat bgr, grey, depth16, depth_m;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double AngleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

// OpenCV's reference odometry chained frame to frame; returns camera poses in the first frame.
// OpenCV contrib's frame-to-frame odometry, default parameters: RgbdOdometry (photometric) or,
// with icp, RgbdICPOdometry (point-to-plane ICP on the depth).
std::vector<Eigen::Isometry3d> RunOpenCv(const std::vector<Frame>& frames,
                                         const monitor_vo::CameraOptions& camera,
                                         std::vector<double>* times_ms, int* failures,
                                         bool icp = false) {
  const cv::Mat K =
      (cv::Mat_<float>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Ptr<cv::rgbd::Odometry> odometry;
  if (icp) {
    odometry = cv::rgbd::RgbdICPOdometry::create(K);
  } else {
    odometry = cv::rgbd::RgbdOdometry::create(K);
  }
  std::vector<Eigen::Isometry3d> poses{Eigen::Isometry3d::Identity()};
  *failures = 0;
  g_cpu_ms.clear();
  for (size_t i = 1; i < frames.size(); ++i) {
    cv::Mat Rt;
    const auto start = Clock::now();
    const double cpu0 = ThreadCpuMs();
    const bool ok = odometry->compute(frames[i - 1].grey, frames[i - 1].depth_m, cv::Mat(),
                                      frames[i].grey, frames[i].depth_m, cv::Mat(), Rt);
    g_cpu_ms.push_back(ThreadCpuMs() - cpu0);
    times_ms->push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    Eigen::Isometry3d T_cur_prev = Eigen::Isometry3d::Identity();
    if (ok) {
      Eigen::Matrix4d M;
      cv::cv2eigen(Rt, M);
      T_cur_prev.matrix() = M;
    } else {
      ++*failures;
    }
    poses.push_back(poses.back() * T_cur_prev.inverse());
  }
  return poses;
}

int g_photometric_frames = 0;

void PrintCpu(const std::vector<double>& ours, const std::vector<double>& cv,
              const std::vector<double>& icp) {
  std::printf(
      "  median thread CPU ms/frame: ours %.2f, OpenCV %.2f (ratio %.2f), ICP %.2f (ratio %.2f)\n",
      Median(ours), Median(cv), Median(cv) / Median(ours), Median(icp), Median(icp) / Median(ours));
}  // frames of the last RunOurs whose pose the photometric step refined

// Ours; invalid poses (lost frames) are left out of *valid.
std::vector<Eigen::Isometry3d> RunOurs(const std::vector<Frame>& frames,
                                       const monitor_vo::CameraOptions& camera,
                                       std::vector<double>* times_ms, std::vector<bool>* valid,
                                       int* lost) {
  monitor_vo::RgbdOdometry odometry(camera, g_options);
  std::vector<Eigen::Isometry3d> poses;
  *lost = 0;
  g_photometric_frames = 0;
  g_cpu_ms.clear();
  for (const Frame& f : frames) {
    const auto start = Clock::now();
    const double cpu0 = ThreadCpuMs();
    const monitor_vo::OdometryResult r = odometry.Process(f.t_s, f.bgr, f.depth16);
    g_cpu_ms.push_back(ThreadCpuMs() - cpu0);
    if (r.photometric) ++g_photometric_frames;
    times_ms->push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    poses.push_back(r.T_world_cam);
    valid->push_back(r.pose_valid());
    if (!r.pose_valid()) ++*lost;
  }
  return poses;
}

monitor_common::Trajectory ToTrajectory(const std::vector<Frame>& frames,
                                        const std::vector<Eigen::Isometry3d>& poses,
                                        const std::vector<bool>* valid) {
  monitor_common::Trajectory traj;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!valid || (*valid)[i]) traj.Add(frames[i].t_s, poses[i]);
  }
  return traj;
}

int BenchTum(const std::string& dir) {
  const auto pairs =
      monitor_vo::AssociateRgbd(monitor_vo::ReadTumList(dir + "/rgb.txt", dir),
                                monitor_vo::ReadTumList(dir + "/depth.txt", dir), 0.02);
  const monitor_vo::CameraOptions camera = g_camera;  // default: TUM fr1, 5000 per metre
  std::vector<Frame> frames;
  for (const auto& p : pairs) {
    Frame f;
    f.t_s = p.t_s;
    f.bgr = monitor_vo::ReadColourImage(p.rgb_path);
    cv::cvtColor(f.bgr, f.grey, cv::COLOR_BGR2GRAY);
    f.depth16 = monitor_vo::ReadDepthImage(p.depth_path);
    f.depth16.convertTo(f.depth_m, CV_32F, 1.0 / camera.depth_scale);
    f.depth_m.setTo(std::numeric_limits<float>::quiet_NaN(), f.depth16 == 0);
    frames.push_back(f);
  }
  const auto gt = monitor_common::Trajectory::LoadTum(dir + "/groundtruth.txt");
  std::vector<double> t_ours, t_cv;
  std::vector<bool> valid;
  int lost = 0, failures = 0;
  const auto ours = RunOurs(frames, camera, &t_ours, &valid, &lost);
  const std::vector<double> cpu_ours = g_cpu_ms;
  const auto ref = RunOpenCv(frames, camera, &t_cv, &failures);
  const std::vector<double> cpu_cv = g_cpu_ms;
  std::vector<double> t_icp;
  int failures_icp = 0;
  const auto ref_icp = RunOpenCv(frames, camera, &t_icp, &failures_icp, true);
  const std::vector<double> cpu_icp = g_cpu_ms;
  const auto traj_ours = ToTrajectory(frames, ours, &valid);
  const auto traj_cv = ToTrajectory(frames, ref, nullptr);
  const auto traj_icp = ToTrajectory(frames, ref_icp, nullptr);
  const auto ate_i = monitor_vo::ComputeAte(traj_icp, gt);
  const auto rpe_i = monitor_vo::ComputeRpe(traj_icp, gt);
  SaveIfAsked("tum_ours", traj_ours);
  SaveIfAsked("tum_rgbd_odometry", traj_cv);
  SaveIfAsked("tum_rgbd_icp_odometry", traj_icp);
  const auto ate_o = monitor_vo::ComputeAte(traj_ours, gt);
  const auto ate_c = monitor_vo::ComputeAte(traj_cv, gt);
  const auto rpe_o = monitor_vo::ComputeRpe(traj_ours, gt);
  const auto rpe_c = monitor_vo::ComputeRpe(traj_cv, gt);
  std::printf("TUM %s: %zu frames %dx%d\n", dir.c_str(), frames.size(), camera.width,
              camera.height);
  std::printf(
      "  %-26s ATE RMSE %.4f m (%d pairs)  RPE(1 s) %.4f m / %.3f deg (%d pairs)  "
      "median %.2f ms/frame  lost %d  photometric step applied %d\n",
      "ours (F2M, ORB, PnP+GN)", ate_o.rmse_m, ate_o.pairs, rpe_o.trans_rmse_m, rpe_o.rot_rmse_deg,
      rpe_o.pairs, Median(t_ours), lost, g_photometric_frames);
  std::printf(
      "  %-26s ATE RMSE %.4f m (%d pairs)  RPE(1 s) %.4f m / %.3f deg (%d pairs)  "
      "median %.2f ms/frame  failed %d\n",
      "cv::rgbd::RgbdOdometry", ate_c.rmse_m, ate_c.pairs, rpe_c.trans_rmse_m, rpe_c.rot_rmse_deg,
      rpe_c.pairs, Median(t_cv), failures);
  std::printf(
      "  %-26s ATE RMSE %.4f m (%d pairs)  RPE(1 s) %.4f m / %.3f deg (%d pairs)  "
      "median %.2f ms/frame  failed %d\n",
      "cv::rgbd::RgbdICPOdometry", ate_i.rmse_m, ate_i.pairs, rpe_i.trans_rmse_m,
      rpe_i.rot_rmse_deg, rpe_i.pairs, Median(t_icp), failures_icp);
  std::printf(
      "  time ratio OpenCV / ours: %.2f (ICP %.2f)  ATE ratio ours / OpenCV: %.2f (ICP %.2f)\n",
      Median(t_cv) / Median(t_ours), Median(t_icp) / Median(t_ours), ate_o.rmse_m / ate_c.rmse_m,
      ate_o.rmse_m / ate_i.rmse_m);
  PrintCpu(cpu_ours, cpu_cv, cpu_icp);
  return 0;
}

// Open3D's .log: "id id n" then a 4x4 matrix, per frame.
std::vector<Eigen::Isometry3d> ReadOpen3dLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::vector<Eigen::Isometry3d> poses;
  int a, b, n;
  while (in >> a >> b >> n) {
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) in >> M(r, c);
    if (!in) throw std::runtime_error(path + ": truncated matrix");
    Eigen::Isometry3d T;
    T.matrix() = M;
    poses.push_back(T);
  }
  return poses;
}

int BenchOpen3d(const std::string& dir) {
  monitor_vo::CameraOptions camera;
  camera.fx = camera.fy = 525.0;
  camera.cx = 319.5;
  camera.cy = 239.5;
  camera.depth_scale = 1000.0;
  const auto gt = ReadOpen3dLog(dir + "/RGBD/trajectory.log");
  std::vector<Frame> frames;
  for (int i = 0; i < 5; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%05d", i);
    Frame f;
    f.t_s = i / 30.0;
    f.bgr = monitor_vo::ReadColourImage(dir + "/RGBD/color/" + name + ".jpg");
    cv::cvtColor(f.bgr, f.grey, cv::COLOR_BGR2GRAY);
    f.depth16 = monitor_vo::ReadDepthImage(dir + "/RGBD/depth/" + name + ".png");
    f.depth16.convertTo(f.depth_m, CV_32F, 1.0 / camera.depth_scale);
    f.depth_m.setTo(std::numeric_limits<float>::quiet_NaN(), f.depth16 == 0);
    frames.push_back(f);
  }
  std::vector<double> t_ours, t_cv;
  std::vector<bool> valid;
  int lost = 0, failures = 0;
  const auto ours = RunOurs(frames, camera, &t_ours, &valid, &lost);
  const std::vector<double> cpu_ours = g_cpu_ms;
  const auto ref = RunOpenCv(frames, camera, &t_cv, &failures);
  const std::vector<double> cpu_cv = g_cpu_ms;
  std::vector<double> t_icp;
  int failures_icp = 0;
  const auto icp = RunOpenCv(frames, camera, &t_icp, &failures_icp, true);
  const std::vector<double> cpu_icp = g_cpu_ms;
  std::printf("Open3D %s: %zu frames, per-pair relative pose error (translation, rotation)\n",
              dir.c_str(), frames.size());
  double worst_t = 0, worst_r = 0, worst_tc = 0, worst_rc = 0;
  for (size_t i = 1; i < frames.size(); ++i) {
    const Eigen::Isometry3d d_gt = gt[i - 1].inverse() * gt[i];
    const Eigen::Isometry3d e_o = d_gt.inverse() * (ours[i - 1].inverse() * ours[i]);
    const Eigen::Isometry3d e_c = d_gt.inverse() * (ref[i - 1].inverse() * ref[i]);
    const Eigen::Isometry3d e_i = d_gt.inverse() * (icp[i - 1].inverse() * icp[i]);
    std::printf(
        "  pair %zu-%zu: ours %.2f mm %.3f deg%s | OpenCV %.2f mm %.3f deg | ICP %.2f mm %.3f "
        "deg\n",
        i - 1, i, 1e3 * e_o.translation().norm(), AngleDeg(e_o.linear()),
        valid[i] && valid[i - 1] ? "" : " (lost)", 1e3 * e_c.translation().norm(),
        AngleDeg(e_c.linear()), 1e3 * e_i.translation().norm(), AngleDeg(e_i.linear()));
    worst_t = std::max(worst_t, e_o.translation().norm());
    worst_r = std::max(worst_r, AngleDeg(e_o.linear()));
    worst_tc = std::max(worst_tc, e_c.translation().norm());
    worst_rc = std::max(worst_rc, AngleDeg(e_c.linear()));
  }
  std::printf(
      "  worst pair: ours %.2f mm %.3f deg (target < 10 mm, < 0.5 deg: %s) | OpenCV %.2f mm "
      "%.3f deg  (ours: photometric step applied on %d frames)\n",
      1e3 * worst_t, worst_r, worst_t < 0.01 && worst_r < 0.5 && lost == 0 ? "met" : "MISSED",
      1e3 * worst_tc, worst_rc, g_photometric_frames);
  std::printf(
      "  median ms/frame: ours %.2f, OpenCV %.2f (ratio OpenCV / ours %.2f), ICP %.2f (ratio "
      "%.2f)\n",
      Median(t_ours), Median(t_cv), Median(t_cv) / Median(t_ours), Median(t_icp),
      Median(t_icp) / Median(t_ours));
  PrintCpu(cpu_ours, cpu_cv, cpu_icp);
  return 0;
}

// Distance along the positions of a trajectory [m].
double PathLength(const monitor_common::Trajectory& traj) {
  double length = 0.0;
  for (size_t i = 1; i < traj.size(); ++i) {
    length += (traj.poses()[i].T_world_body.translation() -
               traj.poses()[i - 1].T_world_body.translation())
                  .norm();
  }
  return length;
}

// The part of a trajectory within [t0, t1].
monitor_common::Trajectory Clip(const monitor_common::Trajectory& traj, double t0, double t1) {
  monitor_common::Trajectory out;
  for (const auto& p : traj.poses()) {
    if (p.t_s >= t0 && p.t_s <= t1) out.Add(p.t_s, p.T_world_body);
  }
  return out;
}

// End-point drift: the estimate's motion from its first to its last pose against the ground
// truth's over the same times, as a fraction of the ground-truth path length.
double EndDrift(const monitor_common::Trajectory& est, const monitor_common::Trajectory& gt,
                double* path_m) {
  Eigen::Isometry3d g0, g1;
  gt.Interpolate(est.start_time(), &g0);
  gt.Interpolate(est.end_time(), &g1);
  const Eigen::Isometry3d d_gt = g0.inverse() * g1;
  const Eigen::Isometry3d d_est =
      est.poses().front().T_world_body.inverse() * est.poses().back().T_world_body;
  *path_m = PathLength(Clip(gt, est.start_time(), est.end_time()));
  return (d_gt.translation() - d_est.translation()).norm() / *path_m;
}

void PrintRow(const char* name, const monitor_common::Trajectory& est,
              const monitor_common::Trajectory& gt, double ms) {
  const auto ate = monitor_vo::ComputeAte(est, gt);
  const auto rpe = monitor_vo::ComputeRpe(est, gt);
  SaveIfAsked(name, est);
  double path = 0.0;
  const double drift = EndDrift(est, gt, &path);
  std::printf("  %-28s ATE RMSE %.4f m  RPE(1 s) %.4f m / %.3f deg  end drift %.2f %% of %.2f m",
              name, ate.rmse_m, rpe.trans_rmse_m, rpe.rot_rmse_deg, 100.0 * drift, path);
  if (ms > 0) std::printf("  median %.2f ms/frame", ms);
  std::printf("\n");
}

Eigen::Isometry3d Planar(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << x, y, 0.0;
  return T;
}

// Runs the EKF over the simulated T265 and wheel odometry poses (each in its own frame, at its
// own rate, as the fusion takes them) and (when given) the visual poses of base_link; returns the
// fused base_link trajectory, one pose per visual frame time.
monitor_common::Trajectory RunFusion(const monitor_common::Trajectory& t265,
                                     const monitor_common::Trajectory& wheels,
                                     const std::vector<double>& frame_t,
                                     const std::vector<Eigen::Isometry3d>* T_v_base,
                                     const std::vector<bool>* valid,
                                     const std::vector<bool>* new_segment) {
  struct Event {
    double t;
    int kind, index;  // 0 T265, 1 wheels, 2 frame
    bool operator<(const Event& o) const { return t < o.t || (t == o.t && kind < o.kind); }
  };
  std::vector<Event> events;
  for (size_t i = 0; i < t265.size(); ++i) events.push_back({t265.poses()[i].t_s, 0, int(i)});
  for (size_t i = 0; i < wheels.size(); ++i) events.push_back({wheels.poses()[i].t_s, 1, int(i)});
  for (size_t i = 0; i < frame_t.size(); ++i) events.push_back({frame_t[i], 2, int(i)});
  std::sort(events.begin(), events.end());
  monitor_vo::OdometryFusion fusion{g_fusion};
  monitor_common::Trajectory out;
  auto yaw_of = [](const Eigen::Isometry3d& T) {
    return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
  };
  for (const Event& e : events) {
    if (e.t < frame_t.front()) continue;
    if (e.kind == 0) {
      // Planar mode uses its x, y, yaw only (the same as AddT265Pose).
      fusion.AddT265Pose3D(e.t, t265.poses()[e.index].T_world_body, 3);
    } else if (e.kind == 1) {
      const Eigen::Isometry3d& T = wheels.poses()[e.index].T_world_body;
      fusion.AddWheelPose(e.t, T.translation().x(), T.translation().y(), yaw_of(T));
    } else {
      if (T_v_base && (*valid)[e.index]) {
        fusion.AddVisualPose3D(e.t, (*T_v_base)[e.index], (*new_segment)[e.index]);
      }
      const auto x = fusion.PredictedState(e.t);
      Eigen::Isometry3d T = Planar(x(0), x(1), x(2));
      if (fusion.full()) {
        const Eigen::Vector3d oop = fusion.OutOfPlane();  // z, roll, pitch
        T.linear() = (Eigen::AngleAxisd(x(2), Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(oop(2), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(oop(1), Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
        T.translation().z() = oop(0);
      }
      out.Add(e.t, T);
    }
  }
  const auto& c = fusion.counters();
  std::printf(
      "  (EKF counters: T265 steps %d gated %d, wheel steps %d gated %d, visual used %d "
      "gated %d segments %d; T265 scale %.4f, wheel scale %.4f, yaw scale %.4f, "
      "yaw per m %.4f)\n",
      c.t265_used, c.t265_gated, c.wheel_used, c.wheel_gated, c.visual_used, c.visual_gated,
      c.visual_segments, fusion.state()(5), fusion.state()(7), fusion.state()(8),
      fusion.state()(9));
  return out;
}

// A sim_export --rgbd run: ours (with and without the T265 prior) and OpenCV against the camera
// ground truth; the simulated T265 and wheels alone against the base ground truth, same span.
// --odometry-only: the simulated T265, wheels and their fusion over the whole run (no images).
int BenchSimOdometry(const std::string& dir) {
  const auto gt_base = monitor_common::Trajectory::LoadTum(dir + "/groundtruth.txt");
  const auto t265 = monitor_common::Trajectory::LoadTum(dir + "/t265.txt");
  const auto wheels = monitor_common::Trajectory::LoadTum(dir + "/wheel_odom.txt");
  std::vector<double> frame_t;
  for (size_t i = 0; i < gt_base.size(); i += 10) frame_t.push_back(gt_base.poses()[i].t_s);
  const double t0 = frame_t.front(), t1 = frame_t.back();
  std::printf("Simulated %s (odometry only): %.1f s\n", dir.c_str(), t1 - t0);
  PrintRow("T265 alone (base_link)", Clip(t265, t0, t1), gt_base, 0);
  PrintRow("wheels alone (base_link)", Clip(wheels, t0, t1), gt_base, 0);
  PrintRow("EKF: T265 + wheels", RunFusion(t265, wheels, frame_t, nullptr, nullptr, nullptr),
           gt_base, 0);
  return 0;
}

// --fusion-modes: ours with the T265 prior (frames streamed), then the EKF in both modes.
int BenchSimFusionModes(const std::string& dir) {
  const std::string rgbd = dir + "/rgbd";
  const monitor_vo::CameraOptions camera = monitor_vo::LoadCameraYaml(rgbd + "/camera.yaml");
  const auto pairs =
      monitor_vo::AssociateRgbd(monitor_vo::ReadTumList(rgbd + "/rgb.txt", rgbd),
                                monitor_vo::ReadTumList(rgbd + "/depth.txt", rgbd), 0.02);
  const auto gt_cam = monitor_common::Trajectory::LoadTum(rgbd + "/groundtruth.txt");
  const auto gt_base = monitor_common::Trajectory::LoadTum(dir + "/groundtruth.txt");
  const auto prior = monitor_common::Trajectory::LoadTum(rgbd + "/t265_prior.txt");
  monitor_vo::RgbdOdometry odometry(camera, g_options);
  std::vector<double> frame_t, t_ms;
  std::vector<Eigen::Isometry3d> with_prior;
  std::vector<bool> valid, segment;
  Eigen::Isometry3d previous;
  bool have_previous = false;
  int lost = 0;
  if (!g_visual_traj.empty()) {
    // A saved run of ours + prior (camera poses of the valid frames; one segment assumed).
    const auto saved = monitor_common::Trajectory::LoadTum(g_visual_traj);
    for (const auto& p : saved.poses()) {
      frame_t.push_back(p.t_s);
      with_prior.push_back(p.T_world_body);
      valid.push_back(true);
      segment.push_back(frame_t.size() == 1);
    }
  }
  for (const auto& p : pairs) {
    if (!g_visual_traj.empty()) break;
    const cv::Mat bgr = monitor_vo::ReadColourImage(p.rgb_path);
    const cv::Mat depth16 = monitor_vo::ReadDepthImage(p.depth_path);
    Eigen::Isometry3d T, motion;
    const bool have = prior.Interpolate(p.t_s, &T);
    if (have && have_previous) motion = previous.inverse() * T;
    const auto start = Clock::now();
    const auto r = odometry.Process(p.t_s, bgr, depth16, have && have_previous ? &motion : nullptr);
    t_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    frame_t.push_back(p.t_s);
    with_prior.push_back(r.T_world_cam);
    valid.push_back(r.pose_valid());
    segment.push_back(r.state == monitor_vo::TrackingState::kInitializing);
    if (!r.pose_valid()) ++lost;
    previous = T;
    have_previous = have;
  }
  if (frame_t.empty()) throw std::runtime_error(rgbd + ": no frames");
  std::printf("Simulated %s: %zu frames, %.1f s; fusion modes planar vs full\n", dir.c_str(),
              frame_t.size(), frame_t.back() - frame_t.front());
  monitor_common::Trajectory ours;
  for (size_t i = 0; i < frame_t.size(); ++i) {
    if (valid[i]) ours.Add(frame_t[i], with_prior[i]);
  }
  PrintRow("ours + T265 prior", ours, gt_cam, Median(t_ms));
  std::printf("  lost frames: %d\n", lost);
  Eigen::Isometry3d gb, gc;
  gt_base.Interpolate(frame_t.front(), &gb);
  gt_cam.Interpolate(frame_t.front(), &gc);
  const Eigen::Isometry3d T_base_cam = gb.inverse() * gc;
  std::vector<Eigen::Isometry3d> T_v_base;
  for (const auto& T : with_prior) T_v_base.push_back(T_base_cam * T * T_base_cam.inverse());
  const auto t265 = monitor_common::Trajectory::LoadTum(dir + "/t265.txt");
  const auto wheels = monitor_common::Trajectory::LoadTum(dir + "/wheel_odom.txt");
  const monitor_vo::OdometryFusionOptions base = g_fusion;
  for (const char* mode : {"planar", "full"}) {
    g_fusion = base;
    g_fusion.mode = mode;
    const std::string a = std::string("EKF ") + mode + ": T265 + wheels";
    const std::string b = std::string("EKF ") + mode + ": T265 + wheels + ours";
    PrintRow(a.c_str(), RunFusion(t265, wheels, frame_t, nullptr, nullptr, nullptr), gt_base, 0);
    PrintRow(b.c_str(), RunFusion(t265, wheels, frame_t, &T_v_base, &valid, &segment), gt_base, 0);
  }
  g_fusion = base;
  return 0;
}

int BenchSim(const std::string& dir) {
  if (g_odometry_only) return BenchSimOdometry(dir);
  if (g_fusion_modes) return BenchSimFusionModes(dir);
  const std::string rgbd = dir + "/rgbd";
  const monitor_vo::CameraOptions camera = monitor_vo::LoadCameraYaml(rgbd + "/camera.yaml");
  const auto pairs =
      monitor_vo::AssociateRgbd(monitor_vo::ReadTumList(rgbd + "/rgb.txt", rgbd),
                                monitor_vo::ReadTumList(rgbd + "/depth.txt", rgbd), 0.02);
  std::vector<Frame> frames;
  for (const auto& p : pairs) {
    Frame f;
    f.t_s = p.t_s;
    f.bgr = monitor_vo::ReadColourImage(p.rgb_path);
    cv::cvtColor(f.bgr, f.grey, cv::COLOR_BGR2GRAY);
    f.depth16 = monitor_vo::ReadDepthImage(p.depth_path);
    f.depth16.convertTo(f.depth_m, CV_32F, 1.0 / camera.depth_scale);
    f.depth_m.setTo(std::numeric_limits<float>::quiet_NaN(), f.depth16 == 0);
    frames.push_back(f);
  }
  const auto gt_cam = monitor_common::Trajectory::LoadTum(rgbd + "/groundtruth.txt");
  const auto prior = monitor_common::Trajectory::LoadTum(rgbd + "/t265_prior.txt");
  std::vector<double> t_ours, t_prior, t_cv;
  std::vector<bool> valid, valid_prior, segment_prior;
  int lost = 0, lost_prior = 0, failures = 0;
  const auto ours = RunOurs(frames, camera, &t_ours, &valid, &lost);
  // With the prior: the offline tool's use of it (relative motion between frame times).
  std::vector<Eigen::Isometry3d> with_prior;
  {
    monitor_vo::RgbdOdometry odometry(camera, g_options);
    Eigen::Isometry3d previous;
    bool have_previous = false;
    for (const Frame& f : frames) {
      Eigen::Isometry3d T, motion;
      const bool have = prior.Interpolate(f.t_s, &T);
      if (have && have_previous) motion = previous.inverse() * T;
      const auto start = Clock::now();
      const auto r =
          odometry.Process(f.t_s, f.bgr, f.depth16, have && have_previous ? &motion : nullptr);
      t_prior.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
      with_prior.push_back(r.T_world_cam);
      valid_prior.push_back(r.pose_valid());
      segment_prior.push_back(r.state == monitor_vo::TrackingState::kInitializing);
      if (!r.pose_valid()) ++lost_prior;
      previous = T;
      have_previous = have;
    }
  }
  const auto ref = RunOpenCv(frames, camera, &t_cv, &failures);
  std::vector<double> t_icp;
  int failures_icp = 0;
  const auto ref_icp = RunOpenCv(frames, camera, &t_icp, &failures_icp, true);
  std::printf("Simulated %s: %zu frames %dx%d, %.1f s\n", dir.c_str(), frames.size(), camera.width,
              camera.height, frames.back().t_s - frames.front().t_s);
  PrintRow("ours", ToTrajectory(frames, ours, &valid), gt_cam, Median(t_ours));
  PrintRow("ours + T265 prior", ToTrajectory(frames, with_prior, &valid_prior), gt_cam,
           Median(t_prior));
  PrintRow("cv::rgbd::RgbdOdometry", ToTrajectory(frames, ref, nullptr), gt_cam, Median(t_cv));
  PrintRow("cv::rgbd::RgbdICPOdometry", ToTrajectory(frames, ref_icp, nullptr), gt_cam,
           Median(t_icp));
  std::printf(
      "  lost frames: ours %d, ours + prior %d; OpenCV failures %d, ICP %d; time ratio OpenCV / "
      "ours %.2f, ICP / ours %.2f\n",
      lost, lost_prior, failures, failures_icp, Median(t_cv) / Median(t_ours),
      Median(t_icp) / Median(t_ours));
  const auto gt_base = monitor_common::Trajectory::LoadTum(dir + "/groundtruth.txt");
  const double t0 = frames.front().t_s, t1 = frames.back().t_s;
  PrintRow("T265 alone (base_link)",
           Clip(monitor_common::Trajectory::LoadTum(dir + "/t265.txt"), t0, t1), gt_base, 0);
  PrintRow("wheels alone (base_link)",
           Clip(monitor_common::Trajectory::LoadTum(dir + "/wheel_odom.txt"), t0, t1), gt_base, 0);
  // Fusion (planar EKF) of T265 + wheels, and of T265 + wheels + ours with the prior. The camera
  // mount comes from the two ground truths (a known calibration).
  Eigen::Isometry3d gb, gc;
  gt_base.Interpolate(t0, &gb);
  gt_cam.Interpolate(t0, &gc);
  const Eigen::Isometry3d T_base_cam = gb.inverse() * gc;
  std::vector<double> frame_t;
  std::vector<Eigen::Isometry3d> T_v_base;
  for (size_t i = 0; i < frames.size(); ++i) {
    frame_t.push_back(frames[i].t_s);
    T_v_base.push_back(T_base_cam * with_prior[i] * T_base_cam.inverse());
  }
  const auto t265 = monitor_common::Trajectory::LoadTum(dir + "/t265.txt");
  const auto wheels = monitor_common::Trajectory::LoadTum(dir + "/wheel_odom.txt");
  PrintRow("EKF: T265 + wheels", RunFusion(t265, wheels, frame_t, nullptr, nullptr, nullptr),
           gt_base, 0);
  PrintRow("EKF: T265 + wheels + ours",
           RunFusion(t265, wheels, frame_t, &T_v_base, &valid_prior, &segment_prior), gt_base, 0);
  return 0;
}

constexpr char kUsage[] =
    "usage: bench_vo [--tum DIR] [--open3d DIR] [--params F.yaml] [--camera cam.yaml] "
    "[--sim DIR [--odometry-only | --fusion-modes [--visual-traj F]]] [--fusion F.yaml] "
    "[--out-dir DIR]";

int Run(const monitor_common::ParsedArgs& args) {
  const char* env = std::getenv("MONITOR_DATA");
  const std::string data = env ? env : "../shared/data";
  const std::string tum = args.Get("--tum", data + "/tum_fr1_rpy_first100"),
                    open3d = args.Get("--open3d", data + "/open3d_rgbd"),
                    params = args.Get("--params"), camera = args.Get("--camera"),
                    sim = args.Get("--sim"), fusion = args.Get("--fusion");
  g_odometry_only = args.Has("--odometry-only");
  g_fusion_modes = args.Has("--fusion-modes");
  g_visual_traj = args.Get("--visual-traj");
  g_out_dir = args.Get("--out-dir");
  cv::setNumThreads(1);
  if (!camera.empty()) g_camera = monitor_vo::LoadCameraYaml(camera);
  if (!fusion.empty()) {
    g_fusion =
        monitor_common::OptionsFromYamlFile<monitor_vo::OdometryFusionOptions>(fusion, "fusion");
  }
  if (!params.empty()) {
    g_options = monitor_common::OptionsFromYamlFile<monitor_vo::RgbdOdometryOptions>(params);
  }
  if (!sim.empty()) return BenchSim(sim);
  BenchTum(tum);
  BenchOpen3d(open3d);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool("bench_vo", kUsage,
                                {"--tum", "--open3d", "--params", "--camera", "--sim", "--fusion",
                                 "--out-dir", "--visual-traj"},
                                {"--odometry-only", "--fusion-modes"});
  return monitor_common::RunTool(tool, argc, argv, Run);
}
