#include "monitor_slam/synthetic_images.h"

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

namespace monitor_slam {

cv::Mat CorridorFrame(const CorridorOptions& o, int offset_px) {
  cv::Mat image(o.height_px, o.width_px, CV_8U, cv::Scalar(128));
  const int first = static_cast<int>(std::floor(static_cast<double>(offset_px) / o.cell_px)) - 1;
  const int last = (offset_px + o.width_px) / o.cell_px + 1;
  for (int cell = first; cell <= last; ++cell) {
    int key = cell;
    if (o.repeat_period > 0) key = ((cell % o.repeat_period) + o.repeat_period) % o.repeat_period;
    std::mt19937 rng(o.world_seed * 2654435761u ^ static_cast<uint32_t>(key) * 40503u);
    std::uniform_int_distribution<int> grey(0, 255), kind(0, 2);
    std::uniform_real_distribution<double> ux(0, o.cell_px), uy(0, o.height_px), size(4, 40);
    const double x0 = cell * o.cell_px - offset_px;
    // A blocky background texture (distinctive corners), then shapes on top.
    const int block = 10;
    for (int by = 0; by < o.height_px; by += block) {
      for (int bx = 0; bx < o.cell_px; bx += block) {
        const int g = 60 + grey(rng) * 140 / 255;
        if (g % 3 == 0) continue;  // leave some flat background
        cv::rectangle(image, cv::Point2d(x0 + bx, by),
                      cv::Point2d(x0 + bx + block - 1, by + block - 1), cv::Scalar(g), cv::FILLED);
      }
    }
    // With unique_products, the shapes ("products") differ per cell even when the background
    // ("shelf") repeats.
    std::mt19937 product_rng(o.world_seed * 2246822519u ^ static_cast<uint32_t>(cell) * 69069u);
    std::mt19937& shape_rng = (o.repeat_period > 0 && o.unique_products) ? product_rng : rng;
    for (int s = 0; s < o.shapes_per_cell; ++s) {
      const cv::Scalar colour(grey(shape_rng));
      const cv::Point2d c(x0 + ux(shape_rng), uy(shape_rng));
      const double a = size(shape_rng), b = size(shape_rng);
      switch (kind(shape_rng)) {
        case 0:
          cv::rectangle(image, cv::Point2d(c.x - a / 2, c.y - b / 2),
                        cv::Point2d(c.x + a / 2, c.y + b / 2), colour, cv::FILLED, cv::LINE_AA);
          break;
        case 1:
          cv::ellipse(image, cv::Point(static_cast<int>(c.x), static_cast<int>(c.y)),
                      cv::Size(static_cast<int>(a / 2), static_cast<int>(b / 2)), a * 7, 0, 360,
                      colour, cv::FILLED, cv::LINE_AA);
          break;
        default:
          cv::line(image, c, cv::Point2d(c.x + a, c.y + b - 20), colour, 2, cv::LINE_AA);
      }
    }
  }
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

cv::Mat Revisit(const cv::Mat& image, uint32_t seed, double max_shift_px, double gain,
                double noise_std) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> shift(-max_shift_px, max_shift_px), g(1 - gain, 1 + gain);
  const float w = static_cast<float>(image.cols), h = static_cast<float>(image.rows);
  const cv::Point2f src[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  cv::Point2f dst[4];
  for (int i = 0; i < 4; ++i) {
    dst[i] = src[i] + cv::Point2f(static_cast<float>(shift(rng)), static_cast<float>(shift(rng)));
  }
  cv::Mat warped;
  cv::warpPerspective(image, warped, cv::getPerspectiveTransform(src, dst), image.size(),
                      cv::INTER_LINEAR, cv::BORDER_REFLECT);
  cv::Mat noise(image.size(), CV_32F);
  cv::theRNG().state = seed + 1;
  cv::randn(noise, 0.0, noise_std);
  cv::Mat out;
  warped.convertTo(out, CV_32F, g(rng));
  out += noise;
  out.convertTo(out, CV_8U);
  return out;
}

}  // namespace monitor_slam
