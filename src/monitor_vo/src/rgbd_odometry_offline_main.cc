// rgbd_odometry_offline --dataset DIR --out traj.txt [--prior prior.txt] [--camera cam.yaml]
//                       [--params F.yaml]
// Runs the RGB-D odometry on a TUM-layout sequence and writes the camera trajectory (TUM format,
// camera poses in the first camera's frame) for the frames with a valid pose.
#include <algorithm>
#include <iostream>
#include <map>
#include <string>

#include "monitor_common/csv.h"
#include "monitor_common/options.h"
#include "monitor_common/tool_main.h"
#include "monitor_common/trajectory.h"
#include "monitor_vo/camera.h"
#include "monitor_vo/rgbd_odometry.h"
#include "monitor_vo/tum_dataset.h"

namespace {

constexpr char kTool[] = "rgbd_odometry_offline";
constexpr double kAssociationMaxDifferenceS = 0.02;

constexpr char kUsage[] =
    "usage: rgbd_odometry_offline --dataset DIR --out traj.txt [--prior prior.txt]"
    " [--camera cam.yaml] [--params F.yaml]";

int Run(const monitor_common::ParsedArgs& args) {
  using monitor_common::InputError;
  const std::string dir = args.Get("--dataset");
  monitor_vo::CameraOptions camera;
  if (args.Has("--camera")) camera = monitor_vo::LoadCameraYaml(args.Get("--camera"));
  monitor_vo::RgbdOdometryOptions options;
  if (args.Has("--params")) {
    options =
        monitor_common::OptionsFromYamlFile<monitor_vo::RgbdOdometryOptions>(args.Get("--params"));
  }
  monitor_common::Trajectory prior;
  const bool have_prior = args.Has("--prior");
  if (have_prior) {
    prior = monitor_common::Trajectory::LoadTum(args.Get("--prior"));
    if (prior.size() < 2) throw InputError(args.Get("--prior") + ": fewer than 2 poses");
  }
  const auto rgb = monitor_vo::ReadTumList(dir + "/rgb.txt", dir);
  const auto depth = monitor_vo::ReadTumList(dir + "/depth.txt", dir);
  int skipped = 0;
  const auto pairs = monitor_vo::AssociateRgbd(rgb, depth, kAssociationMaxDifferenceS, &skipped);
  if (pairs.empty()) {
    throw InputError(dir + "/rgb.txt: no colour frame has a depth frame within 0.02 s");
  }

  monitor_vo::RgbdOdometry odometry(camera, options);
  monitor_common::Trajectory out;
  std::map<monitor_vo::TrackingState, int> states;
  std::vector<double> times_ms;
  int no_prior = 0, segments = 0;
  bool have_prev_prior = false;
  Eigen::Isometry3d prev_prior = Eigen::Isometry3d::Identity();
  for (const auto& pair : pairs) {
    cv::Mat image, depth_image;
    try {
      image = monitor_vo::ReadColourImage(pair.rgb_path);
    } catch (const InputError& e) {
      throw InputError(pair.rgb_where + ": " + e.what());
    }
    try {
      depth_image = monitor_vo::ReadDepthImage(pair.depth_path);
    } catch (const InputError& e) {
      throw InputError(pair.depth_where + ": " + e.what());
    }
    Eigen::Isometry3d motion;
    const Eigen::Isometry3d* motion_ptr = nullptr;
    if (have_prior) {
      Eigen::Isometry3d T_prior;
      if (prior.Interpolate(pair.t_s, &T_prior)) {
        if (have_prev_prior) {
          motion = prev_prior.inverse() * T_prior;
          motion_ptr = &motion;
        }
        prev_prior = T_prior;
        have_prev_prior = true;
      } else {
        ++no_prior;
        have_prev_prior = false;
      }
    }
    const monitor_vo::OdometryResult r = odometry.Process(pair.t_s, image, depth_image, motion_ptr);
    if (r.state == monitor_vo::TrackingState::kInvalidInput) {
      throw InputError(pair.rgb_where + ": " + r.message);
    }
    ++states[r.state];
    times_ms.push_back(r.time_ms);
    if (r.state == monitor_vo::TrackingState::kInitializing) ++segments;
    if (r.pose_valid()) out.Add(r.t_s, r.T_world_cam);
  }
  if (out.empty()) throw InputError(dir + ": no frame could be tracked");
  out.SaveTum(args.Get("--out"));
  std::sort(times_ms.begin(), times_ms.end());
  std::cout << kTool << ": " << pairs.size() << " frames (" << skipped
            << " colour frames without depth skipped), " << states[monitor_vo::TrackingState::kOk]
            << " ok, " << states[monitor_vo::TrackingState::kLost] << " lost, " << segments
            << " map starts, median " << times_ms[times_ms.size() / 2] << " ms/frame";
  if (have_prior) std::cout << ", " << no_prior << " frames outside the prior";
  std::cout << " -> " << args.Get("--out") << " (" << out.size() << " poses)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool(kTool, kUsage,
                                {"--dataset", "--out", "--prior", "--camera", "--params"}, {},
                                {"--dataset", "--out"});
  return monitor_common::RunTool(tool, argc, argv, Run);
}
