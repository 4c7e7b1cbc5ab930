#include "monitor_map/carmen_log.h"

#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "monitor_common/csv.h"
#include "monitor_common/robot_geometry.h"

namespace monitor_map {
namespace {

using monitor_common::InputError;

std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string token;
  while (in >> token) out.push_back(token);
  return out;
}

class Fields {
 public:
  Fields(const std::vector<std::string>& tokens, const std::string& file, int line)
      : tokens_(tokens), file_(file), line_(line) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(file_ + ":" + std::to_string(line_) + ": " + tokens_[0] + ": " + what);
  }
  void Need(size_t count, const char* what) const {
    if (tokens_.size() < count) {
      Fail(std::string("truncated line (") + std::to_string(tokens_.size()) + " fields, " + what +
           " needs " + std::to_string(count) + ")");
    }
  }
  double Number(size_t i, const char* name) const {
    Need(i + 1, name);
    const char* s = tokens_[i].c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0') {
      Fail(std::string("field ") + std::to_string(i + 1) + " (" + name + ") is not a number: '" +
           tokens_[i] + "'");
    }
    return v;
  }
  double Finite(size_t i, const char* name) const {
    const double v = Number(i, name);
    if (!std::isfinite(v)) {
      Fail(std::string("field ") + std::to_string(i + 1) + " (" + name + ") is not finite");
    }
    return v;
  }
  int Count(size_t i, const char* name, int max_count) const {
    const double v = Finite(i, name);
    if (v < 0 || v > max_count || v != std::floor(v)) {
      Fail(std::string("field ") + std::to_string(i + 1) + " (" + name + ") is not a count in 0.." +
           std::to_string(max_count) + ": '" + tokens_[i] + "'");
    }
    return static_cast<int>(v);
  }

 private:
  const std::vector<std::string>& tokens_;
  const std::string& file_;
  int line_;
};

constexpr int kMaxBeams = 100000;

// Parses the tokens; fills *scan and the indices of the pose fields (first, second triplet).
bool Parse(const std::vector<std::string>& t, const std::string& file, int line_number,
           CarmenScan* scan, size_t* pose_index, size_t* odom_index) {
  if (t.empty()) return false;
  const Fields f(t, file, line_number);
  scan->line = line_number;
  scan->ranges_m.clear();
  if (t[0] == "FLASER") {
    scan->type = CarmenScanType::kFlaser;
    const int n = f.Count(1, "num_readings", kMaxBeams);
    if (n == 0) f.Fail("no readings");
    f.Need(2 + n + 7, "FLASER with num_readings beams");
    scan->ranges_m.resize(n);
    for (int i = 0; i < n; ++i) scan->ranges_m[i] = static_cast<float>(f.Number(2 + i, "range"));
    const size_t p = 2 + n;
    scan->pose = {f.Finite(p, "x"), f.Finite(p + 1, "y"), f.Finite(p + 2, "theta")};
    scan->odom = {f.Finite(p + 3, "odom_x"), f.Finite(p + 4, "odom_y"),
                  f.Finite(p + 5, "odom_theta")};
    scan->t_s = f.Finite(p + 6, "ipc_timestamp");
    const long blocks = std::lround(n / 180.0);
    scan->angle_increment_rad = blocks > 0 ? M_PI / (180.0 * blocks) : M_PI / std::max(1, n - 1);
    scan->angle_min_rad = -M_PI / 2.0;
    scan->max_range_m = 0.0;
    scan->laser_in_base.setZero();
    *pose_index = p;
    *odom_index = p + 3;
    return true;
  }
  if (t[0] == "ROBOTLASER1") {
    scan->type = CarmenScanType::kRobotLaser1;
    scan->angle_min_rad = f.Finite(2, "start_angle");
    f.Finite(3, "field_of_view");
    scan->angle_increment_rad = f.Finite(4, "angular_resolution");
    scan->max_range_m = f.Finite(5, "maximum_range");
    const int n = f.Count(8, "num_readings", kMaxBeams);
    if (n == 0) f.Fail("no readings");
    f.Need(9 + n + 1, "ROBOTLASER1 with num_readings beams");
    scan->ranges_m.resize(n);
    for (int i = 0; i < n; ++i) scan->ranges_m[i] = static_cast<float>(f.Number(9 + i, "range"));
    const int n_rem = f.Count(9 + n, "num_remissions", kMaxBeams);
    const size_t p = 10 + n + n_rem;
    f.Need(p + 12, "ROBOTLASER1 with its remissions");
    const Eigen::Vector3d laser(f.Finite(p, "laser_pose_x"), f.Finite(p + 1, "laser_pose_y"),
                                f.Finite(p + 2, "laser_pose_theta"));
    scan->pose = {f.Finite(p + 3, "robot_pose_x"), f.Finite(p + 4, "robot_pose_y"),
                  f.Finite(p + 5, "robot_pose_theta")};
    scan->odom = scan->pose;
    scan->laser_in_base = RelativePose2(scan->pose, laser);
    scan->t_s = f.Finite(p + 11, "ipc_timestamp");
    if (scan->angle_increment_rad <= 0.0) f.Fail("angular_resolution must be > 0");
    *pose_index = p;  // laser pose, then robot pose
    *odom_index = p + 3;
    return true;
  }
  return false;
}

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  return buf;
}

}  // namespace

Eigen::Vector3d ComposePose2(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return {a.x() + c * b.x() - s * b.y(), a.y() + s * b.x() + c * b.y(),
          monitor_common::WrapAngle(a.z() + b.z())};
}

Eigen::Vector3d RelativePose2(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  return {c * dx + s * dy, -s * dx + c * dy, monitor_common::WrapAngle(b.z() - a.z())};
}

bool ParseCarmenLine(const std::string& line, const std::string& file, int line_number,
                     CarmenScan* scan) {
  size_t p, o;
  return Parse(Tokens(line), file, line_number, scan, &p, &o);
}

std::string ReplaceCarmenPoses(const std::string& line, const std::string& file, int line_number,
                               const Eigen::Vector3d& pose, const Eigen::Vector3d& odom) {
  std::vector<std::string> t = Tokens(line);
  CarmenScan scan;
  size_t p = 0, o = 0;
  if (!Parse(t, file, line_number, &scan, &p, &o)) return line;
  const Eigen::Vector3d first =
      scan.type == CarmenScanType::kFlaser ? pose : ComposePose2(odom, scan.laser_in_base);
  const Eigen::Vector3d second = scan.type == CarmenScanType::kFlaser ? odom : odom;
  for (int i = 0; i < 3; ++i) {
    t[p + i] = Num(first[i]);
    t[o + i] = Num(second[i]);
  }
  std::string out;
  for (size_t i = 0; i < t.size(); ++i) {
    if (i) out += ' ';
    out += t[i];
  }
  return out;
}

struct CarmenLogReader::Impl {
  gzFile file = nullptr;
  std::vector<char> buffer = std::vector<char>(1 << 16);
};

CarmenLogReader::CarmenLogReader(const std::string& path) : impl_(new Impl), path_(path) {
  // zlib reads uncompressed files transparently, so plain and .gz logs share one path.
  impl_->file = gzopen(path.c_str(), "rb");
  if (!impl_->file) throw InputError(path + ": cannot open the CARMEN log");
}

CarmenLogReader::~CarmenLogReader() {
  if (impl_->file) gzclose(impl_->file);
}

bool CarmenLogReader::NextLine(std::string* line) {
  line->clear();
  bool got = false;
  while (gzgets(impl_->file, impl_->buffer.data(), static_cast<int>(impl_->buffer.size()))) {
    got = true;
    line->append(impl_->buffer.data());
    if (!line->empty() && line->back() == '\n') break;
  }
  int err = 0;
  const char* msg = gzerror(impl_->file, &err);
  if (err != Z_OK && err != Z_STREAM_END) {
    throw InputError(path_ + ":" + std::to_string(line_number_ + 1) + ": read error: " + msg);
  }
  if (!got) return false;
  ++line_number_;
  while (!line->empty() && (line->back() == '\n' || line->back() == '\r')) line->pop_back();
  return true;
}

bool CarmenLogReader::NextScan(CarmenScan* scan) {
  std::string line;
  while (NextLine(&line)) {
    if (ParseCarmenLine(line, path_, line_number_, scan)) return true;
  }
  return false;
}

std::vector<CarmenScan> ReadCarmenScans(const std::string& path) {
  CarmenLogReader reader(path);
  std::vector<CarmenScan> scans;
  CarmenScan scan;
  while (reader.NextScan(&scan)) scans.push_back(scan);
  return scans;
}

}  // namespace monitor_map
