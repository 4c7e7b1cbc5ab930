#include "monitor_amcl/kld.h"

#include <algorithm>
#include <cmath>

namespace monitor_amcl {

int KldSampleCount(int k, double kld_err, double kld_z, int min_particles, int max_particles) {
  if (k <= 1) return max_particles;
  const double b = 2.0 / (9.0 * (k - 1));
  const double c = 1.0 - b + std::sqrt(b) * kld_z;
  const double n = std::ceil((k - 1) / (2.0 * kld_err) * c * c * c);
  if (!(n < max_particles)) return max_particles;
  return std::max(min_particles, static_cast<int>(n));
}

uint64_t PoseBin(double x_m, double y_m, double theta_rad, double bin_xy_m, double bin_a_rad) {
  const int64_t ix = static_cast<int64_t>(std::floor(x_m / bin_xy_m));
  const int64_t iy = static_cast<int64_t>(std::floor(y_m / bin_xy_m));
  const int64_t ia = static_cast<int64_t>(std::floor(theta_rad / bin_a_rad));
  return (static_cast<uint64_t>(ix & 0x1FFFFF) << 42) |
         (static_cast<uint64_t>(iy & 0x1FFFFF) << 21) | static_cast<uint64_t>(ia & 0x1FFFFF);
}

}  // namespace monitor_amcl
