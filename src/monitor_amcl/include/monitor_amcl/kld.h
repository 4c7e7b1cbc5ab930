// KLD-sampling (Fox, IJRR 2003): particles needed so that, with probability 1 - delta, the K-L
// divergence between the sampled and the true (binned) posterior is below err, for k occupied
// bins: n = (k - 1) / (2 err) * (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z)^3, clamped to
// [min_particles, max_particles] (max_particles when k <= 1), z the upper standard normal
// quantile of 1 - delta (ROS amcl's kld_z, 0.99 by default, is used as z directly).
#ifndef MONITOR_AMCL_KLD_H_
#define MONITOR_AMCL_KLD_H_

#include <cstdint>

namespace monitor_amcl {

int KldSampleCount(int occupied_bins, double kld_err, double kld_z, int min_particles,
                   int max_particles);

// Histogram bin of a pose (bins of bin_xy_m x bin_xy_m x bin_a_rad), packed in 64 bits.
uint64_t PoseBin(double x_m, double y_m, double theta_rad, double bin_xy_m, double bin_a_rad);

}  // namespace monitor_amcl

#endif  // MONITOR_AMCL_KLD_H_
