#include "synthetic_scene.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include <sys/stat.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace monitor_vo {
namespace testing {

namespace {

uint8_t BlockValue(int wall, long a, long b) {
  uint64_t h = 1469598103934665603ull ^ static_cast<uint64_t>(wall);
  for (long v : {a, b}) {
    h ^= static_cast<uint64_t>(v + 100000);
    h *= 1099511628211ull;
    h ^= h >> 29;
  }
  return static_cast<uint8_t>(30 + (h % 200));
}

}  // namespace

RenderedFrame RenderRoom(const CameraOptions& camera, const Eigen::Isometry3d& T_world_cam) {
  const Eigen::Vector3d lo(-2.5, -1.5, -2.0), hi(2.5, 1.5, 3.5);
  const double block_m = 0.06;
  RenderedFrame f;
  f.bgr.create(camera.height, camera.width, CV_8UC3);
  f.depth16.create(camera.height, camera.width, CV_16UC1);
  const Eigen::Matrix3d R = T_world_cam.linear();
  const Eigen::Vector3d o = T_world_cam.translation();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray_cam((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
      const Eigen::Vector3d d = R * ray_cam;
      double best_t = std::numeric_limits<double>::infinity();
      int wall = -1;
      for (int axis = 0; axis < 3; ++axis) {
        if (std::fabs(d[axis]) < 1e-12) continue;
        const double bound = d[axis] > 0 ? hi[axis] : lo[axis];
        const double t = (bound - o[axis]) / d[axis];
        if (t > 0 && t < best_t) {
          best_t = t;
          wall = axis * 2 + (d[axis] > 0 ? 1 : 0);
        }
      }
      const Eigen::Vector3d p = o + best_t * d;
      const int axis = wall / 2;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const uint8_t g = BlockValue(wall, static_cast<long>(std::floor(p[a1] / block_m)),
                                   static_cast<long>(std::floor(p[a2] / block_m)));
      f.bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(g, g, g);
      const double z = best_t;  // ray_cam has unit z: t is the depth along the optical axis
      f.depth16.at<uint16_t>(v, u) =
          static_cast<uint16_t>(std::min(65535.0, std::round(z * camera.depth_scale)));
    }
  }
  cv::GaussianBlur(f.bgr, f.bgr, cv::Size(3, 3), 0.7);
  return f;
}

std::vector<Eigen::Isometry3d> SmoothMotion(int frames) {
  std::vector<Eigen::Isometry3d> poses;
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.linear() = (Eigen::AngleAxisd(0.8 * M_PI / 180, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.3 * M_PI / 180, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  step.translation() << 0.015, 0.005, 0.01;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < frames; ++i) {
    poses.push_back(T);
    T = T * step;
  }
  return poses;
}

void WriteTumSequence(const std::string& dir, const CameraOptions& camera,
                      const std::vector<Eigen::Isometry3d>& T_world_cam, double t0_s) {
  ::mkdir(dir.c_str(), 0755);
  ::mkdir((dir + "/rgb").c_str(), 0755);
  ::mkdir((dir + "/depth").c_str(), 0755);
  std::ofstream rgb(dir + "/rgb.txt"), depth(dir + "/depth.txt");
  rgb << "# color images\n# timestamp filename\n";
  depth << "# depth maps\n# timestamp filename\n";
  for (size_t i = 0; i < T_world_cam.size(); ++i) {
    const double t = t0_s + i / 30.0;
    std::ostringstream name;
    name << std::fixed << std::setprecision(6) << t << ".png";
    const RenderedFrame f = RenderRoom(camera, T_world_cam[i]);
    cv::imwrite(dir + "/rgb/" + name.str(), f.bgr);
    cv::imwrite(dir + "/depth/" + name.str(), f.depth16);
    rgb << std::fixed << std::setprecision(6) << t << " rgb/" << name.str() << "\n";
    depth << std::fixed << std::setprecision(6) << t + 0.001 << " depth/" << name.str() << "\n";
  }
}

}  // namespace testing
}  // namespace monitor_vo
