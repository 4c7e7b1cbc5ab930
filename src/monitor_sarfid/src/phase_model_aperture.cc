#include "monitor_sarfid/phase_model_aperture.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Eigenvalues>

#include "monitor_common/options.h"
#include "monitor_sarfid/sarfid.h"

namespace monitor_sarfid {
namespace {

// mask[i]: whether observation i is inside its antenna's balanced window about p_tag.
std::vector<bool> BalancedMask(const std::vector<Observation>& observations,
                               const Eigen::Vector3d& p_tag,
                               const BalancedApertureOptions& options) {
  std::map<int, std::vector<int>> by_antenna;
  for (int i = 0; i < static_cast<int>(observations.size()); ++i) {
    by_antenna[observations[i].antenna].push_back(i);
  }
  std::vector<bool> mask(observations.size(), true);
  for (const auto& [antenna, indices] : by_antenna) {
    (void)antenna;
    if (static_cast<int>(indices.size()) < options.min_antenna_reads) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i : indices) mean += observations[i].p_world_antenna;
    mean /= static_cast<double>(indices.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (int i : indices) {
      const Eigen::Vector3d d = observations[i].p_world_antenna - mean;
      scatter += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
    const Eigen::Vector3d u = eig.eigenvectors().col(2);  // largest eigenvalue: along track
    double s_min = 1e300, s_max = -1e300;
    for (int i : indices) {
      const double s = u.dot(observations[i].p_world_antenna - mean);
      s_min = std::min(s_min, s);
      s_max = std::max(s_max, s);
    }
    if (s_max - s_min < options.min_extent_m) continue;
    const double s_tag = u.dot(p_tag - mean);
    const double half = std::min(s_tag - s_min, s_max - s_tag);
    if (half < options.min_half_width_m) continue;  // no usable symmetric part: keep every read
    for (int i : indices) {
      const double s = u.dot(observations[i].p_world_antenna - mean);
      mask[i] = std::abs(s - s_tag) <= half + 1e-9;
    }
  }
  return mask;
}

std::vector<Observation> Select(const std::vector<Observation>& observations,
                                const std::vector<bool>& mask) {
  std::vector<Observation> out;
  for (size_t i = 0; i < observations.size(); ++i) {
    if (mask[i]) out.push_back(observations[i]);
  }
  return out;
}

// The search box of a pass: search_radius_m around p on the free axes of the volume (all axes
// without a volume), inside the volume.
Box PassBox(const Eigen::Vector3d& p, double radius, const std::optional<Box>& volume) {
  Box box;
  box.min = p - Eigen::Vector3d::Constant(radius);
  box.max = p + Eigen::Vector3d::Constant(radius);
  if (volume) {
    for (int a = 0; a < 3; ++a) {
      if (volume->max[a] - volume->min[a] <= 1e-9) {
        box.min[a] = volume->min[a];
        box.max[a] = volume->max[a];
      } else {
        box.min[a] = std::clamp(box.min[a], volume->min[a], volume->max[a]);
        box.max[a] = std::clamp(box.max[a], volume->min[a], volume->max[a]);
      }
    }
  }
  return box;
}

}  // namespace

std::string BalancedApertureOptions::Validate() const {
  using monitor_common::Check;
  return Check()
      .That(iterations >= 1, "iterations", "must be >= 1")
      .Positive("search_radius_m", search_radius_m)
      .NonNegative("min_half_width_m", min_half_width_m)
      .NonNegative("min_extent_m", min_extent_m)
      .That(min_antenna_reads >= 0, "min_antenna_reads", "must be >= 0")
      .error();
}

std::vector<Observation> BalancedObservations(const std::vector<Observation>& observations,
                                              const Eigen::Vector3d& p_tag,
                                              const BalancedApertureOptions& options) {
  return Select(observations, BalancedMask(observations, p_tag, options));
}

TagEstimate SolveOnBalancedAperture(const std::vector<Observation>& observations,
                                    const SolverOptions& options, const std::optional<Box>& volume,
                                    const TagEstimate& first) {
  if (first.status == TagStatus::kInsufficient) return first;
  SolverOptions pass_options = options;
  pass_options.balanced_aperture.enabled = false;
  // A pass searches a small box around a good estimate, where only the main peak and its
  // half-wavelength neighbours compete: fewer kept cells and swarms than the first search.
  pass_options.level_keep = std::min(options.level_keep, 32);
  pass_options.pso_seeds = std::min(options.pso_seeds, 4);
  const BalancedApertureOptions& b = options.balanced_aperture;
  TagEstimate best = first;
  std::vector<bool> last_mask(observations.size(), true);
  int evaluations = first.evaluations;
  for (int it = 0; it < b.iterations; ++it) {
    const std::vector<bool> mask = BalancedMask(observations, best.p_world, b);
    if (mask == last_mask) break;  // the read set is stable: the estimate is a fixed point
    // Started from the previous estimate too (SolveTag's start): the pass keeps few cells.
    const TagEstimate next =
        SolveTag(Select(observations, mask), pass_options,
                 PassBox(best.p_world, b.search_radius_m, volume), best.p_world);
    evaluations += next.evaluations;
    if (next.status == TagStatus::kInsufficient) break;
    best = next;
    last_mask = mask;
  }
  // Passes that end ambiguous (a flat direction or a second peak on the balanced reads) are not
  // taken: the first estimate stands (they walked along the flat direction of a synthetic tag,
  // 0.25 m a pass, to 47 cm from a first estimate 1 cm off).
  if (best.status == TagStatus::kAmbiguous) best = first;
  // The description of the tag's reads stays that of every read given (T.csv's n_reads and
  // apertures); position, uncertainty, quality and status come from the balanced pass.
  best.epc = first.epc;
  best.n_reads = first.n_reads;
  best.n_antennas = first.n_antennas;
  best.aperture = first.aperture;
  best.first_read_s = first.first_read_s;
  best.last_read_s = first.last_read_s;
  best.evaluations = evaluations;
  return best;
}

}  // namespace monitor_sarfid
