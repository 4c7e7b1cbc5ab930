// Options of the simulated RealSense D435 (colour + depth aligned to colour), part of SimOptions.
// The renderer itself (rgbd_renderer.h) needs MRPT and OpenCV; these options do not.
#ifndef MONITOR_SIM_RGBD_OPTIONS_H_
#define MONITOR_SIM_RGBD_OPTIONS_H_

#include <string>

#include "monitor_common/options.h"

namespace monitor_sim {

struct RgbdOptions {
  double rate_hz = 15.0;              // frame rate [Hz]
  int width = 640;                    // [px]; the fast mode is 320 x 240 with halved intrinsics
  int height = 480;                   // [px]
  double fx = 615.0;                  // colour intrinsics [px] (D435 at 640 x 480)
  double fy = 615.0;                  // [px]
  double cx = 319.5;                  // [px]
  double cy = 239.5;                  // [px]
  double depth_min_m = 0.28;          // closer: no depth (0) [m]
  double depth_max_m = 6.0;           // farther: no depth (0) [m]
  double depth_noise_per_m2 = 0.004;  // depth noise std = this * z^2 [1/m]
  double hole_probability = 0.01;     // random invalid pixels
  double edge_hole_jump_m = 0.10;     // pixels at a depth jump larger than this are invalid [m]
  double colour_noise = 2.0;          // colour noise std [grey levels]
  double texture_px_per_m = 256.0;    // texture resolution of the world [px/m]
  double depth_scale = 5000.0;        // depth PNG units per metre (TUM)

  template <class V>
  void Visit(V& v) {
    v("rate_hz", rate_hz);
    v("width", width);
    v("height", height);
    v("fx", fx);
    v("fy", fy);
    v("cx", cx);
    v("cy", cy);
    v("depth_min_m", depth_min_m);
    v("depth_max_m", depth_max_m);
    v("depth_noise_per_m2", depth_noise_per_m2);
    v("hole_probability", hole_probability);
    v("edge_hole_jump_m", edge_hole_jump_m);
    v("colour_noise", colour_noise);
    v("texture_px_per_m", texture_px_per_m);
    v("depth_scale", depth_scale);
  }
  std::string Validate() const {
    return monitor_common::Check()
        .InRange("rate_hz", rate_hz, 0.1, 60.0)
        .InRange("width", width, 16, 4096)
        .InRange("height", height, 16, 4096)
        .Positive("fx", fx)
        .Positive("fy", fy)
        .InRange("cx", cx, 0.0, width)
        .InRange("cy", cy, 0.0, height)
        .Positive("depth_min_m", depth_min_m)
        .That(depth_max_m > depth_min_m && depth_max_m <= 13.0, "depth_max_m",
              "must be > depth_min_m and <= 13 (the 16-bit PNG range at scale 5000)")
        .NonNegative("depth_noise_per_m2", depth_noise_per_m2)
        .InRange("hole_probability", hole_probability, 0.0, 1.0)
        .Positive("edge_hole_jump_m", edge_hole_jump_m)
        .NonNegative("colour_noise", colour_noise)
        .InRange("texture_px_per_m", texture_px_per_m, 16.0, 2048.0)
        .Positive("depth_scale", depth_scale)
        .error();
  }
};

}  // namespace monitor_sim

#endif  // MONITOR_SIM_RGBD_OPTIONS_H_
