#include "monitor_vo/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include <Eigen/SVD>

namespace monitor_vo {

namespace {

std::vector<double> Stamps(const monitor_common::Trajectory& traj) {
  std::vector<double> out;
  for (const auto& p : traj.poses()) out.push_back(p.t_s);
  return out;
}

// Index of the stamp closest to t (stamps sorted, non-empty).
int Closest(const std::vector<double>& stamps, double t) {
  auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  if (it == stamps.begin()) return 0;
  if (it == stamps.end()) return static_cast<int>(stamps.size()) - 1;
  const int i = static_cast<int>(it - stamps.begin());
  return (stamps[i] - t) < (t - stamps[i - 1]) ? i : i - 1;
}

}  // namespace

std::vector<std::pair<int, int>> AssociateStamps(const std::vector<double>& est,
                                                 const std::vector<double>& gt,
                                                 double max_difference_s) {
  std::vector<std::tuple<double, int, int>> candidates;
  size_t lo = 0;
  for (int i = 0; i < static_cast<int>(est.size()); ++i) {
    while (lo < gt.size() && gt[lo] <= est[i] - max_difference_s) ++lo;
    for (size_t j = lo; j < gt.size() && gt[j] < est[i] + max_difference_s; ++j) {
      candidates.emplace_back(std::fabs(est[i] - gt[j]), i, static_cast<int>(j));
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> est_used(est.size(), false), gt_used(gt.size(), false);
  std::vector<std::pair<int, int>> out;
  for (const auto& [d, i, j] : candidates) {
    if (est_used[i] || gt_used[j]) continue;
    est_used[i] = gt_used[j] = true;
    out.emplace_back(i, j);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::Isometry3d AlignHorn(const std::vector<Eigen::Vector3d>& est,
                            const std::vector<Eigen::Vector3d>& gt) {
  const size_t n = est.size();
  Eigen::Vector3d mean_e = Eigen::Vector3d::Zero(), mean_g = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    mean_e += est[k];
    mean_g += gt[k];
  }
  mean_e /= double(n);
  mean_g /= double(n);
  Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < n; ++k) W += (gt[k] - mean_g) * (est[k] - mean_e).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(W, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) S(2, 2) = -1;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * S * svd.matrixV().transpose();
  T.translation() = mean_g - T.linear() * mean_e;
  return T;
}

AteResult ComputeAte(const monitor_common::Trajectory& estimate,
                     const monitor_common::Trajectory& ground_truth, double max_difference_s) {
  const auto pairs = AssociateStamps(Stamps(estimate), Stamps(ground_truth), max_difference_s);
  if (pairs.size() < 3) throw std::invalid_argument("fewer than 3 associated poses");
  std::vector<Eigen::Vector3d> e, g;
  for (const auto& [i, j] : pairs) {
    e.push_back(estimate.poses()[i].T_world_body.translation());
    g.push_back(ground_truth.poses()[j].T_world_body.translation());
  }
  AteResult r;
  r.pairs = static_cast<int>(pairs.size());
  r.T_gt_est = AlignHorn(e, g);
  std::vector<double> err;
  double sum2 = 0.0, sum = 0.0;
  for (size_t k = 0; k < e.size(); ++k) {
    const double d = (r.T_gt_est * e[k] - g[k]).norm();
    err.push_back(d);
    sum += d;
    sum2 += d * d;
  }
  r.rmse_m = std::sqrt(sum2 / err.size());
  r.mean_m = sum / err.size();
  std::sort(err.begin(), err.end());
  const size_t n = err.size();
  r.median_m = n % 2 ? err[n / 2] : 0.5 * (err[n / 2 - 1] + err[n / 2]);
  r.max_m = err.back();
  return r;
}

RpeResult ComputeRpe(const monitor_common::Trajectory& estimate,
                     const monitor_common::Trajectory& ground_truth, double delta_s) {
  const std::vector<double> se = Stamps(estimate), sg = Stamps(ground_truth);
  if (se.size() < 2 || sg.size() < 2) throw std::invalid_argument("too few poses for the RPE");
  std::vector<double> periods;
  for (size_t k = 1; k < sg.size(); ++k) periods.push_back(sg[k] - sg[k - 1]);
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
  const double max_gt_dt = 2.0 * periods[periods.size() / 2];
  double sum_t = 0.0, sum_r = 0.0;
  int n = 0;
  for (int i = 0; i < static_cast<int>(se.size()); ++i) {
    const int j = Closest(se, se[i] + delta_s);
    if (j == static_cast<int>(se.size()) - 1) continue;
    const int g0 = Closest(sg, se[i]), g1 = Closest(sg, se[j]);
    if (std::fabs(sg[g0] - se[i]) > max_gt_dt || std::fabs(sg[g1] - se[j]) > max_gt_dt) continue;
    const Eigen::Isometry3d d_est =
        estimate.poses()[i].T_world_body.inverse() * estimate.poses()[j].T_world_body;
    const Eigen::Isometry3d d_gt =
        ground_truth.poses()[g0].T_world_body.inverse() * ground_truth.poses()[g1].T_world_body;
    // As the TUM tool: ominus(ominus(est_j, est_i), ominus(gt_j, gt_i)) = d_est * d_gt^-1.
    const Eigen::Isometry3d err = d_est * d_gt.inverse();
    const double t = err.translation().norm();
    const double c = std::clamp((err.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
    const double r = std::acos(c);
    sum_t += t * t;
    sum_r += r * r;
    ++n;
  }
  if (n == 0) throw std::invalid_argument("no RPE pairs");
  RpeResult r;
  r.pairs = n;
  r.trans_rmse_m = std::sqrt(sum_t / n);
  r.rot_rmse_deg = std::sqrt(sum_r / n) * 180.0 / M_PI;
  return r;
}

}  // namespace monitor_vo
