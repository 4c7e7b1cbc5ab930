#include "monitor_sarfid/offline.h"

#include <cctype>
#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>

#include "monitor_common/atomic_file.h"
#include "monitor_common/csv.h"

namespace monitor_sarfid {

using monitor_common::CsvReader;
using monitor_common::InputError;

std::string IncrementalOptions::Validate() const {
  return monitor_common::Check()
      .Positive("burst_gap_s", burst_gap_s)
      .NonNegative("resolve_aperture_gain_m", resolve_aperture_gain_m)
      .InRange("max_queue", max_queue, 1, 1e6)
      .InRange("max_reads_per_tag", max_reads_per_tag, 10, 1e9)
      .error();
}

std::string SarfidOptions::Validate() const {
  return monitor_common::Check()
      .Nested("solver", solver.Validate())
      .Nested("incremental", incremental.Validate())
      .error();
}

std::string ReadCounts::Summary() const {
  std::ostringstream out;
  out << total << " reads, " << used << " used";
  const std::pair<const char*, long long> items[] = {{"bad time", bad_time},
                                                     {"bad EPC", bad_epc},
                                                     {"bad phase", bad_phase},
                                                     {"bad RSSI", bad_rssi},
                                                     {"bad frequency", bad_frequency},
                                                     {"unknown antenna", unknown_antenna},
                                                     {"no pose", no_pose},
                                                     {"duplicated", duplicated},
                                                     {"out of order (kept)", out_of_order}};
  bool any = false;
  for (const auto& [name, count] : items) {
    if (count == 0) continue;
    out << (any ? ", " : " (") << name << " " << count;
    any = true;
  }
  if (any) out << ")";
  return out.str();
}

std::map<int, monitor_common::Trajectory> LoadAntennaPoses(const std::string& path) {
  CsvReader csv(path, {"t", "antenna", "x", "y", "z", "qx", "qy", "qz", "qw"});
  const int ct = csv.Column("t"), ca = csv.Column("antenna"), cx = csv.Column("x"),
            cy = csv.Column("y"), cz = csv.Column("z"), cqx = csv.Column("qx"),
            cqy = csv.Column("qy"), cqz = csv.Column("qz"), cqw = csv.Column("qw");
  std::map<int, monitor_common::Trajectory> poses;
  while (csv.Next()) {
    const double t = csv.Double(ct);
    const long long antenna = csv.Int(ca);
    const Eigen::Vector3d p(csv.Double(cx), csv.Double(cy), csv.Double(cz));
    Eigen::Quaterniond q(csv.Double(cqw), csv.Double(cqx), csv.Double(cqy), csv.Double(cqz));
    if (!std::isfinite(t) || !p.allFinite() || !q.coeffs().allFinite())
      throw InputError(csv.Where("non-finite value"));
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw InputError(
          csv.Where("quaternion is not unit (|q| = " + std::to_string(q.norm()) + ")"));
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = p;
    if (!poses[static_cast<int>(antenna)].Add(t, T))
      throw InputError(csv.Where("time does not increase for antenna " + std::to_string(antenna)));
  }
  if (poses.empty()) throw InputError(path + ": no poses");
  return poses;
}

namespace {
bool IsHexEpc(const std::string& epc) {
  if (epc.empty()) return false;
  for (const char c : epc)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  return true;
}
}  // namespace

std::map<std::string, std::vector<TagRead>> LoadReads(
    const std::string& path, const std::map<int, monitor_common::Trajectory>& poses,
    ReadCounts* counts) {
  CsvReader csv(path, {"t", "epc", "antenna", "frequency_hz", "phase_rad", "rssi_dbm"});
  const int ct = csv.Column("t"), ce = csv.Column("epc"), ca = csv.Column("antenna"),
            cf = csv.Column("frequency_hz"), cp = csv.Column("phase_rad"),
            cr = csv.Column("rssi_dbm");
  std::map<std::string, std::vector<TagRead>> out;
  std::set<std::tuple<std::string, double, long long, double, double>> seen;
  double last_t = -std::numeric_limits<double>::infinity();
  while (csv.Next()) {
    ++counts->total;
    TagRead r;
    r.t_s = csv.Double(ct);
    std::string epc = csv.Str(ce);
    const long long antenna = csv.Int(ca);
    r.frequency_hz = csv.Double(cf);
    r.phase_rad = csv.Double(cp);
    r.rssi_dbm = csv.Double(cr);
    if (!std::isfinite(r.t_s)) {
      ++counts->bad_time;
      continue;
    }
    if (!IsHexEpc(epc)) {
      ++counts->bad_epc;
      continue;
    }
    for (char& c : epc) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (!std::isfinite(r.phase_rad) || r.phase_rad < 0.0 || r.phase_rad >= 2.0 * M_PI) {
      ++counts->bad_phase;
      continue;
    }
    if (!std::isfinite(r.rssi_dbm)) {
      ++counts->bad_rssi;
      continue;
    }
    if (!std::isfinite(r.frequency_hz) || r.frequency_hz <= 0.0) {
      ++counts->bad_frequency;
      continue;
    }
    const auto pose = poses.find(static_cast<int>(antenna));
    if (pose == poses.end()) {
      ++counts->unknown_antenna;
      continue;
    }
    if (!seen.emplace(epc, r.t_s, antenna, r.frequency_hz, r.phase_rad).second) {
      ++counts->duplicated;
      continue;
    }
    if (r.t_s < last_t) ++counts->out_of_order;
    last_t = std::max(last_t, r.t_s);
    Eigen::Isometry3d T;
    if (!pose->second.Interpolate(r.t_s, &T)) {
      ++counts->no_pose;
      continue;
    }
    r.antenna = static_cast<int>(antenna);
    r.p_world_antenna = T.translation();
    r.boresight_world = T.linear().col(0);
    out[epc].push_back(r);
    ++counts->used;
  }
  return out;
}

bool ParseVolume(const std::string& text, Volume* volume) {
  std::vector<std::string> parts = monitor_common::SplitCsvLine(text);
  if (parts.size() != 6) return false;
  double v[6];
  for (int i = 0; i < 6; ++i) {
    try {
      size_t used = 0;
      v[i] = std::stod(parts[i], &used);
      if (used != parts[i].size() || !std::isfinite(v[i])) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (v[2 * axis] > v[2 * axis + 1]) return false;
    volume->min[axis] = v[2 * axis];
    volume->max[axis] = v[2 * axis + 1];
  }
  return true;
}

void WriteTagsCsv(const std::string& path, const std::vector<TagEstimate>& tags) {
  monitor_common::WriteFileAtomically(path, [&](std::ofstream& out) {
    out << "epc,x,y,z,quality,n_reads,n_antennas,aperture_x,aperture_y,aperture_z,sigma_x,sigma_y,"
           "sigma_z,status\n";
    out << std::fixed;
    for (const TagEstimate& t : tags) {
      const bool solved = t.status != TagStatus::kInsufficient;
      auto num = [&](double v, int digits) {
        std::ostringstream s;
        if (!solved || !std::isfinite(v)) return std::string("nan");
        s << std::fixed << std::setprecision(digits) << v;
        return s.str();
      };
      out << t.epc << ',' << num(t.p_world.x(), 4) << ',' << num(t.p_world.y(), 4) << ','
          << num(t.p_world.z(), 4) << ',' << num(t.quality, 4) << ',' << t.n_reads << ','
          << t.n_antennas << ',' << std::setprecision(4) << t.aperture.x() << ',' << t.aperture.y()
          << ',' << t.aperture.z() << ',' << num(t.sigma.x(), 4) << ',' << num(t.sigma.y(), 4)
          << ',' << num(t.sigma.z(), 4) << ',' << StatusName(t.status) << '\n';
    }
  });
}

}  // namespace monitor_sarfid
