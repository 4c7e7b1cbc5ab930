#include "monitor_slam/graph_io.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <Eigen/Cholesky>

#include "monitor_common/atomic_file.h"
#include "monitor_common/csv.h"

namespace monitor_slam {

using monitor_common::InputError;

namespace {

class LineParser {
 public:
  LineParser(const std::string& name, int line_number, std::vector<std::string> tokens)
      : name_(name), line_(line_number), tokens_(std::move(tokens)) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(name_ + ":" + std::to_string(line_) + ": " + what);
  }
  void ExpectCount(size_t n) const {
    if (tokens_.size() != n + 1) {
      Fail(tokens_[0] + " needs " + std::to_string(n) + " values, found " +
           std::to_string(tokens_.size() - 1));
    }
  }
  int Id(size_t i) const {
    const std::string& s = tokens_.at(i);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno != 0 || v < 0 || v > 2147483647L) {
      Fail("bad node id '" + s + "' (a non-negative integer)");
    }
    return static_cast<int>(v);
  }
  double Num(size_t i) const {
    const std::string& s = tokens_.at(i);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0') Fail("bad number '" + s + "' (value " + std::to_string(i) + ")");
    if (!std::isfinite(v)) Fail("non-finite value '" + s + "' (value " + std::to_string(i) + ")");
    return v;
  }
  size_t size() const { return tokens_.size(); }
  const std::string& tag() const { return tokens_[0]; }

 private:
  const std::string& name_;
  int line_;
  std::vector<std::string> tokens_;
};

std::vector<std::string> Tokenize(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  std::string token;
  while (s >> token) out.push_back(token);
  return out;
}

template <int N>
Eigen::Matrix<double, N, N> UpperToSymmetric(const double* upper) {
  Eigen::Matrix<double, N, N> m;
  int k = 0;
  for (int r = 0; r < N; ++r) {
    for (int c = r; c < N; ++c) {
      m(r, c) = m(c, r) = upper[k++];
    }
  }
  return m;
}

template <class Matrix>
void CheckInfo(const LineParser& p, const Matrix& info) {
  Eigen::LDLT<Matrix> ldlt(info);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      (ldlt.vectorD().array() <= 0.0).any()) {
    p.Fail("information matrix is not positive definite");
  }
}

Eigen::Quaterniond ReadQuat(const LineParser& p, size_t first) {
  Eigen::Quaterniond q(p.Num(first + 3), p.Num(first), p.Num(first + 1), p.Num(first + 2));
  const double n = q.norm();
  if (std::abs(n - 1.0) > 1e-3) {
    p.Fail("quaternion is not unit (norm " + std::to_string(n) + ")");
  }
  q.normalize();
  return q;
}

}  // namespace

PoseGraph ParsePoseGraph(const std::string& text, const std::string& name) {
  PoseGraph graph;
  bool seen_2d = false, seen_3d = false;
  struct PendingEdge {
    int line;
    int from, to;
  };
  std::vector<PendingEdge> edge_lines;
  std::vector<std::pair<int, int>> fix_lines;  // (line, id)
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  auto set_dim = [&](const LineParser& p, bool is_3d) {
    if (is_3d ? seen_2d : seen_3d) p.Fail("file mixes 2D and 3D elements");
    (is_3d ? seen_3d : seen_2d) = true;
    graph.is_3d = is_3d;
  };
  while (std::getline(in, line)) {
    ++line_number;
    std::vector<std::string> tokens = Tokenize(line);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const LineParser p(name, line_number, tokens);
    const std::string& tag = p.tag();
    if (tag == "VERTEX_SE2" || tag == "VERTEX2" || tag == "VERTEX") {
      p.ExpectCount(4);
      set_dim(p, false);
      const int id = p.Id(1);
      if (!graph.g2.nodes.emplace(id, Pose2{p.Num(2), p.Num(3), p.Num(4)}).second) {
        p.Fail("duplicate vertex " + std::to_string(id));
      }
    } else if (tag == "EDGE_SE2" || tag == "EDGE2" || tag == "EDGE") {
      p.ExpectCount(11);
      set_dim(p, false);
      Edge2 edge;
      edge.from = p.Id(1);
      edge.to = p.Id(2);
      if (edge.from == edge.to)
        p.Fail("edge links node " + std::to_string(edge.from) + " to itself");
      edge.measurement = Pose2{p.Num(3), p.Num(4), p.Num(5)};
      double u[6];
      if (tag == "EDGE_SE2") {
        for (int k = 0; k < 6; ++k) u[k] = p.Num(6 + k);
      } else {
        // TORO: I11 I12 I22 I33 I13 I23 -> g2o order I11 I12 I13 I22 I23 I33.
        u[0] = p.Num(6);
        u[1] = p.Num(7);
        u[3] = p.Num(8);
        u[5] = p.Num(9);
        u[2] = p.Num(10);
        u[4] = p.Num(11);
      }
      edge.information = UpperToSymmetric<3>(u);
      CheckInfo(p, edge.information);
      graph.g2.edges.push_back(edge);
      edge_lines.push_back({line_number, edge.from, edge.to});
    } else if (tag == "VERTEX_SE3:QUAT") {
      p.ExpectCount(8);
      set_dim(p, true);
      const int id = p.Id(1);
      Pose3 pose;
      pose.t = Eigen::Vector3d(p.Num(2), p.Num(3), p.Num(4));
      pose.q = ReadQuat(p, 5);
      if (!graph.g3.nodes.emplace(id, pose).second) {
        p.Fail("duplicate vertex " + std::to_string(id));
      }
    } else if (tag == "EDGE_SE3:QUAT") {
      p.ExpectCount(30);
      set_dim(p, true);
      Edge3 edge;
      edge.from = p.Id(1);
      edge.to = p.Id(2);
      if (edge.from == edge.to)
        p.Fail("edge links node " + std::to_string(edge.from) + " to itself");
      edge.measurement.t = Eigen::Vector3d(p.Num(3), p.Num(4), p.Num(5));
      edge.measurement.q = ReadQuat(p, 6);
      double u[21];
      for (int k = 0; k < 21; ++k) u[k] = p.Num(10 + k);
      edge.information = UpperToSymmetric<6>(u);
      CheckInfo(p, edge.information);
      graph.g3.edges.push_back(edge);
      edge_lines.push_back({line_number, edge.from, edge.to});
    } else if (tag == "FIX") {
      if (p.size() < 2) p.Fail("FIX needs at least one node id");
      for (size_t k = 1; k < p.size(); ++k) fix_lines.emplace_back(line_number, p.Id(k));
    } else {
      p.Fail(
          "unsupported element '" + tag +
          "' (expected VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX, VERTEX2, EDGE2)");
    }
  }
  if (graph.num_nodes() == 0) throw InputError(name + ": empty graph (no vertices)");
  auto has_node = [&](int id) {
    return graph.is_3d ? graph.g3.nodes.count(id) > 0 : graph.g2.nodes.count(id) > 0;
  };
  for (const auto& e : edge_lines) {
    for (int id : {e.from, e.to}) {
      if (!has_node(id)) {
        throw InputError(name + ":" + std::to_string(e.line) + ": edge " + std::to_string(e.from) +
                         " -> " + std::to_string(e.to) + " links to missing vertex " +
                         std::to_string(id));
      }
    }
  }
  for (const auto& [fix_line, id] : fix_lines) {
    if (!has_node(id)) {
      throw InputError(name + ":" + std::to_string(fix_line) + ": FIX of missing vertex " +
                       std::to_string(id));
    }
    (graph.is_3d ? graph.g3.fixed : graph.g2.fixed).insert(id);
  }
  return graph;
}

PoseGraph ReadPoseGraph(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return ParsePoseGraph(text.str(), path);
}

std::string FormatG2o(const PoseGraph& graph) {
  std::ostringstream out;
  out << std::setprecision(9);
  if (graph.is_3d) {
    for (const auto& [id, p] : graph.g3.nodes) {
      out << "VERTEX_SE3:QUAT " << id << ' ' << p.t.x() << ' ' << p.t.y() << ' ' << p.t.z() << ' '
          << p.q.x() << ' ' << p.q.y() << ' ' << p.q.z() << ' ' << p.q.w() << '\n';
    }
    for (const auto& e : graph.g3.edges) {
      const auto& m = e.measurement;
      out << "EDGE_SE3:QUAT " << e.from << ' ' << e.to << ' ' << m.t.x() << ' ' << m.t.y() << ' '
          << m.t.z() << ' ' << m.q.x() << ' ' << m.q.y() << ' ' << m.q.z() << ' ' << m.q.w();
      for (int r = 0; r < 6; ++r) {
        for (int c = r; c < 6; ++c) out << ' ' << e.information(r, c);
      }
      out << '\n';
    }
  } else {
    for (const auto& [id, p] : graph.g2.nodes) {
      out << "VERTEX_SE2 " << id << ' ' << p.x << ' ' << p.y << ' ' << p.theta << '\n';
    }
    for (const auto& e : graph.g2.edges) {
      const auto& m = e.measurement;
      out << "EDGE_SE2 " << e.from << ' ' << e.to << ' ' << m.x << ' ' << m.y << ' ' << m.theta;
      for (int r = 0; r < 3; ++r) {
        for (int c = r; c < 3; ++c) out << ' ' << e.information(r, c);
      }
      out << '\n';
    }
  }
  const std::set<int>& fixed = graph.is_3d ? graph.g3.fixed : graph.g2.fixed;
  if (!fixed.empty()) {
    out << "FIX";
    for (int id : fixed) out << ' ' << id;
    out << '\n';
  }
  return out.str();
}

void WriteG2o(const PoseGraph& graph, const std::string& path) {
  monitor_common::WriteFileAtomically(path, FormatG2o(graph));
}

}  // namespace monitor_slam
