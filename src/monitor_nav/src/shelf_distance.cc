#include "monitor_nav/shelf_distance.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace monitor_nav {

std::string ShelfDistanceOptions::Validate() const {
  return monitor_common::Check()
      .NonNegative("window_back_m", window_back_m)
      .Positive("window_front_m", window_front_m)
      .NonNegative("min_distance_m", min_distance_m)
      .That(max_distance_m > min_distance_m, "max_distance_m", "must be > min_distance_m")
      .Positive("inlier_distance_m", inlier_distance_m)
      .That(min_points >= 3, "min_points", "must be >= 3")
      .NonNegative("min_extent_m", min_extent_m)
      .InRange("max_angle_rad", max_angle_rad, 0.0, M_PI / 2)
      .error();
}

namespace {

// Total least squares: centroid and unit direction of the points.
void FitLine(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d* centroid,
             Eigen::Vector2d* direction) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  *centroid = c;
  *direction = es.eigenvectors().col(1);  // largest eigenvalue
}

}  // namespace

ShelfFit FitShelfLine(const std::vector<Eigen::Vector2d>& points, ShelfSide side,
                      const ShelfDistanceOptions& o) {
  ShelfFit fit;
  if (side == ShelfSide::kNone) {
    fit.reason = "no shelf side";
    return fit;
  }
  const double sign = side == ShelfSide::kLeft ? 1.0 : -1.0;
  std::vector<Eigen::Vector2d> cand;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const double lateral = sign * p.y();
    if (p.x() < -o.window_back_m || p.x() > o.window_front_m) continue;
    if (lateral < o.min_distance_m || lateral > o.max_distance_m) continue;
    cand.push_back(p);
  }
  if (static_cast<int>(cand.size()) < o.min_points) {
    fit.reason = "too few points on the shelf side (" + std::to_string(cand.size()) + ")";
    return fit;
  }
  // Robust start: the points nearest to the robot laterally belong to the nearest face (the shelf)
  // unless something stands in front of it; take the median lateral band, then refit twice.
  std::vector<double> lat;
  for (const auto& p : cand) lat.push_back(sign * p.y());
  std::nth_element(lat.begin(), lat.begin() + lat.size() / 2, lat.end());
  const double median = lat[lat.size() / 2];
  Eigen::Vector2d c(0.0, sign * median), d(1.0, 0.0);
  std::vector<Eigen::Vector2d> in;
  for (int iter = 0; iter < 3; ++iter) {
    const Eigen::Vector2d n(-d.y(), d.x());
    const double tol = iter == 0 ? 3.0 * o.inlier_distance_m : o.inlier_distance_m;
    in.clear();
    for (const auto& p : cand) {
      if (std::fabs((p - c).dot(n)) <= tol) in.push_back(p);
    }
    if (static_cast<int>(in.size()) < o.min_points) break;
    FitLine(in, &c, &d);
  }
  fit.inliers = static_cast<int>(in.size());
  if (fit.inliers < o.min_points) {
    fit.reason = "too few inliers (" + std::to_string(fit.inliers) + ")";
    return fit;
  }
  double xmin = in[0].x(), xmax = in[0].x();
  for (const auto& p : in) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
  }
  if (xmax - xmin < o.min_extent_m) {
    fit.reason = "shelf seen over " + std::to_string(xmax - xmin) + " m only";
    return fit;
  }
  if (d.x() < 0.0) d = -d;
  fit.angle_rad = std::atan2(d.y(), d.x());
  if (std::fabs(fit.angle_rad) > o.max_angle_rad) {
    fit.reason = "shelf line at " + std::to_string(fit.angle_rad) + " rad to the robot axis";
    return fit;
  }
  const Eigen::Vector2d n(-d.y(), d.x());
  fit.distance_m = std::fabs(c.dot(n));
  if (fit.distance_m < o.min_distance_m || fit.distance_m > o.max_distance_m) {
    fit.reason = "shelf distance out of range";
    return fit;
  }
  fit.valid = true;
  return fit;
}

}  // namespace monitor_nav
