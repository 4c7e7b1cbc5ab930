#include "monitor_nav/footprint.h"

#include <algorithm>
#include <cmath>

namespace monitor_nav {

std::string FootprintOptions::Validate() const {
  return monitor_common::Check()
      .Positive("length_m", length_m)
      .Positive("width_m", width_m)
      .InRange("center_offset_x_m", center_offset_x_m, -length_m / 2, length_m / 2)
      .NonNegative("padding_m", padding_m)
      .error();
}

Footprint::Footprint(const FootprintOptions& o)
    : half_length_m_(o.length_m / 2 + o.padding_m),
      half_width_m_(o.width_m / 2 + o.padding_m),
      center_x_m_(o.center_offset_x_m) {
  inscribed_radius_m_ = std::min(half_width_m_, half_length_m_ - std::fabs(center_x_m_));
  circumscribed_radius_m_ = std::hypot(half_length_m_ + std::fabs(center_x_m_), half_width_m_);
}

double Footprint::SignedDistance(const Eigen::Vector2d& p) const {
  const double dx = std::fabs(p.x() - center_x_m_) - half_length_m_;
  const double dy = std::fabs(p.y()) - half_width_m_;
  const double outside = std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  const double inside = std::min(std::max(dx, dy), 0.0);
  return outside + inside;
}

std::vector<Eigen::Vector2d> Footprint::Corners() const {
  return {{center_x_m_ + half_length_m_, half_width_m_},
          {center_x_m_ - half_length_m_, half_width_m_},
          {center_x_m_ - half_length_m_, -half_width_m_},
          {center_x_m_ + half_length_m_, -half_width_m_}};
}

std::vector<Eigen::Vector2d> Footprint::Perimeter(double spacing_m) const {
  const std::vector<Eigen::Vector2d> corners = Corners();
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d& a = corners[i];
    const Eigen::Vector2d& b = corners[(i + 1) % corners.size()];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
    for (int k = 0; k < n; ++k) points.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return points;
}

}  // namespace monitor_nav
