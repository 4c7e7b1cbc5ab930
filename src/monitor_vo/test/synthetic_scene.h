// Ray-cast renderer of a textured box room for the tests: the camera's optical frame looks along
// +z of the world at the identity; the room spans x in [-2.5, 2.5], y in [-1.5, 1.5],
// z in [-2, 3.5] m; each wall carries random grey blocks (fixed seed per block), so FAST corners
// are plentiful and the depth is exact.
#ifndef MONITOR_VO_TEST_SYNTHETIC_SCENE_H_
#define MONITOR_VO_TEST_SYNTHETIC_SCENE_H_

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "monitor_vo/camera.h"

namespace monitor_vo {
namespace testing {

struct RenderedFrame {
  cv::Mat bgr;      // CV_8UC3
  cv::Mat depth16;  // CV_16UC1, camera.depth_scale per metre
};

RenderedFrame RenderRoom(const CameraOptions& camera, const Eigen::Isometry3d& T_world_cam);

// Camera poses of a smooth motion: translation (0.015, 0.005, 0.01) m and rotation 0.8 deg about y
// and 0.3 deg about x per frame.
std::vector<Eigen::Isometry3d> SmoothMotion(int frames);

// Writes a TUM-layout sequence (rgb.txt, depth.txt, rgb/, depth/) at 30 Hz from t0.
void WriteTumSequence(const std::string& dir, const CameraOptions& camera,
                      const std::vector<Eigen::Isometry3d>& T_world_cam, double t0_s = 100.0);

}  // namespace testing
}  // namespace monitor_vo

#endif  // MONITOR_VO_TEST_SYNTHETIC_SCENE_H_
