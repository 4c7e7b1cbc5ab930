// Procedural image sequences for tests and benchmarks of loop closure (no files needed).
//
// A "corridor" is an endless textured wall seen by a camera moving along it: the wall is made of
// cells `cell_px` wide, each filled with shapes (rectangles, ellipses, lines, grey levels) drawn
// from a generator seeded by (world_seed, cell index), so any frame is reproducible from its offset
// alone. With repeat_period > 0 the cells repeat with that period (identical shelves: perceptual
// aliasing); with unique_products too, only the blocky background repeats and the shapes on it
// differ per cell (the same shelves holding different products).
#ifndef MONITOR_SLAM_SYNTHETIC_IMAGES_H_
#define MONITOR_SLAM_SYNTHETIC_IMAGES_H_

#include <cstdint>

#include <opencv2/core.hpp>

namespace monitor_slam {

struct CorridorOptions {
  int width_px = 640;
  int height_px = 480;
  int cell_px = 80;
  uint32_t world_seed = 1;
  int repeat_period = 0;         // cells; 0 = no repetition
  bool unique_products = false;  // with repeat_period: shapes still differ per cell
  int shapes_per_cell = 14;
};

// Grey frame whose left edge is at wall coordinate offset_px.
cv::Mat CorridorFrame(const CorridorOptions& options, int offset_px);

// A re-visit of `image`: a random perspective warp (corners moved by up to max_shift_px), a grey
// gain in [1 - gain, 1 + gain] and Gaussian noise of noise_std grey levels, from `seed`.
cv::Mat Revisit(const cv::Mat& image, uint32_t seed, double max_shift_px = 20.0, double gain = 0.1,
                double noise_std = 4.0);

}  // namespace monitor_slam

#endif  // MONITOR_SLAM_SYNTHETIC_IMAGES_H_
