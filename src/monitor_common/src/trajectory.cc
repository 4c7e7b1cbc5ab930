#include "monitor_common/trajectory.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "monitor_common/atomic_file.h"
#include "monitor_common/csv.h"

namespace monitor_common {

Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double s) {
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = qa.slerp(s, qb).normalized().toRotationMatrix();
  out.translation() = (1.0 - s) * a.translation() + s * b.translation();
  return out;
}

Trajectory Trajectory::LoadTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  Trajectory traj;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!(fields >> v[i])) {
        throw InputError(path + ":" + std::to_string(line_number) +
                         ": expected 8 numbers 't tx ty tz qx qy qz qw'");
      }
      if (!std::isfinite(v[i])) {
        throw InputError(path + ":" + std::to_string(line_number) + ": non-finite value");
      }
    }
    std::string extra;
    if (fields >> extra) {
      throw InputError(path + ":" + std::to_string(line_number) +
                       ": more than 8 fields on the line");
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::fabs(q.norm() - 1.0) > 1e-3) {
      throw InputError(path + ":" + std::to_string(line_number) +
                       ": quaternion is not unit (norm " + std::to_string(q.norm()) + ")");
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() << v[1], v[2], v[3];
    if (!traj.Add(v[0], T)) {
      throw InputError(path + ":" + std::to_string(line_number) + ": time does not increase (" +
                       std::to_string(v[0]) + ")");
    }
  }
  return traj;
}

void Trajectory::SaveTum(const std::string& path) const {
  WriteFileAtomically(path, [this](std::ofstream& out) {
    out << "# t tx ty tz qx qy qz qw\n";
    for (const auto& p : poses_) {
      const Eigen::Quaterniond q(p.T_world_body.linear());
      const Eigen::Vector3d t = p.T_world_body.translation();
      out << std::fixed << std::setprecision(9) << p.t_s << std::setprecision(6) << ' ' << t.x()
          << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' '
          << q.w() << '\n';
    }
  });
}

bool Trajectory::Add(double t_s, const Eigen::Isometry3d& T_world_body) {
  if (!poses_.empty() && !(t_s > poses_.back().t_s)) return false;
  poses_.push_back({t_s, T_world_body});
  return true;
}

bool Trajectory::Interpolate(double t_s, Eigen::Isometry3d* T_world_body,
                             double max_extrapolation_s) const {
  if (poses_.empty()) return false;
  if (t_s <= poses_.front().t_s) {
    *T_world_body = poses_.front().T_world_body;
    return poses_.front().t_s - t_s <= max_extrapolation_s;
  }
  if (t_s >= poses_.back().t_s) {
    *T_world_body = poses_.back().T_world_body;
    return t_s - poses_.back().t_s <= max_extrapolation_s;
  }
  auto it = std::upper_bound(poses_.begin(), poses_.end(), t_s,
                             [](double t, const StampedPose& p) { return t < p.t_s; });
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
  *T_world_body = InterpolatePose(a.T_world_body, b.T_world_body, s);
  return true;
}

}  // namespace monitor_common
