#include "monitor_slam/graph_io.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "monitor_common/csv.h"

namespace monitor_slam {
namespace {

using monitor_common::InputError;

std::string ErrorOf(const std::string& text) {
  try {
    ParsePoseGraph(text, "g.g2o");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GraphIoTest, ReadsG2oSe2WithInformationOrderAndFix) {
  const PoseGraph g = ParsePoseGraph(
      "# comment\n"
      "VERTEX_SE2 0 0 0 0\n"
      "VERTEX_SE2 5 1 2 0.5\n"
      "\n"
      "EDGE_SE2 0 5 1 2 0.5 10 1 2 20 3 30\n"
      "FIX 5\n",
      "g.g2o");
  ASSERT_FALSE(g.is_3d);
  ASSERT_EQ(g.g2.nodes.size(), 2u);
  EXPECT_DOUBLE_EQ(g.g2.nodes.at(5).theta, 0.5);
  ASSERT_EQ(g.g2.edges.size(), 1u);
  const Eigen::Matrix3d& I = g.g2.edges[0].information;
  EXPECT_EQ(I(0, 0), 10);
  EXPECT_EQ(I(0, 1), 1);
  EXPECT_EQ(I(0, 2), 2);
  EXPECT_EQ(I(1, 1), 20);
  EXPECT_EQ(I(1, 2), 3);
  EXPECT_EQ(I(2, 2), 30);
  EXPECT_EQ(I(2, 0), 2);
  EXPECT_EQ(g.g2.fixed, std::set<int>{5});
}

TEST(GraphIoTest, ReadsToroInformationInToroOrder) {
  // TORO: I11 I12 I22 I33 I13 I23.
  const PoseGraph g = ParsePoseGraph(
      "VERTEX2 0 0 0 0\nVERTEX2 1 1 0 0\nEDGE2 0 1 1 0 0 10 1 20 30 2 3\n", "g.graph");
  const Eigen::Matrix3d& I = g.g2.edges[0].information;
  EXPECT_EQ(I(0, 0), 10);
  EXPECT_EQ(I(0, 1), 1);
  EXPECT_EQ(I(1, 1), 20);
  EXPECT_EQ(I(2, 2), 30);
  EXPECT_EQ(I(0, 2), 2);
  EXPECT_EQ(I(1, 2), 3);
}

TEST(GraphIoTest, Se3RoundTrip) {
  PoseGraph g;
  g.is_3d = true;
  Pose3 a, b;
  b.t = Eigen::Vector3d(1, 2, 3);
  b.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  g.g3.nodes[0] = a;
  g.g3.nodes[1] = b;
  Edge3 e;
  e.from = 0;
  e.to = 1;
  e.measurement = b;
  e.information.setIdentity();
  e.information(0, 5) = e.information(5, 0) = 0.25;
  g.g3.edges.push_back(e);
  g.g3.fixed.insert(0);
  const PoseGraph r = ParsePoseGraph(FormatG2o(g), "rt");
  ASSERT_TRUE(r.is_3d);
  EXPECT_TRUE(r.g3.nodes.at(1).t.isApprox(b.t, 1e-9));
  EXPECT_NEAR(r.g3.nodes.at(1).q.angularDistance(b.q), 0.0, 1e-8);
  EXPECT_TRUE(r.g3.edges[0].information.isApprox(e.information, 1e-9));
  EXPECT_EQ(r.g3.fixed, std::set<int>{0});
  EXPECT_NEAR(Chi2(r), 0.0, 1e-12);
}

TEST(GraphIoTest, MalformedLinesNameFileAndLine) {
  const std::string v = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";
  const std::string info = " 1 0 0 1 0 1\n";
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {v + "EDGE_SE2 0 1 1 0\n", "g.g2o:3: EDGE_SE2 needs 11 values, found 4"},
      {v + "EDGE_SE2 0 1 1 x 0" + info, "g.g2o:3: bad number 'x'"},
      {v + "EDGE_SE2 0 1 1 nan 0" + info, "g.g2o:3: non-finite value 'nan'"},
      {"VERTEX_SE2 0 0 inf 0\n", "g.g2o:1: non-finite value 'inf'"},
      {v + "EDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1\n", "g.g2o:3: information matrix is not positive"},
      {v + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 nan\n", "g.g2o:3: non-finite value"},
      {v + "VERTEX_SE2 1 0 0 0\n", "g.g2o:3: duplicate vertex 1"},
      {v + "\nEDGE_SE2 0 7 1 0 0" + info, "g.g2o:4: edge 0 -> 7 links to missing vertex 7"},
      {v + "EDGE_SE2 1 1 1 0 0" + info, "g.g2o:3: edge links node 1 to itself"},
      {v + "VERTEX_SE3:QUAT 2 0 0 0 0 0 0 1\n", "g.g2o:3: file mixes 2D and 3D"},
      {"VERTEX_SE3:QUAT 2 0 0 0 0 0 0 2\n", "g.g2o:1: quaternion is not unit"},
      {"VERTEX_SE3:QUAT 2 0 0 0 0 0 1\n", "g.g2o:1: VERTEX_SE3:QUAT needs 8 values, found 7"},
      {v + "PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n", "g.g2o:3: unsupported element 'PARAMS_SE3OFFSET'"},
      {"VERTEX_SE2 -1 0 0 0\n", "g.g2o:1: bad node id '-1'"},
      {"VERTEX_SE2 1.5 0 0 0\n", "g.g2o:1: bad node id '1.5'"},
      {v + "FIX 9\n", "g.g2o:3: FIX of missing vertex 9"},
      {v + "FIX\n", "g.g2o:3: FIX needs at least one node id"},
      {"# only a comment\n\n", "g.g2o: empty graph (no vertices)"},
      {"", "g.g2o: empty graph (no vertices)"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(c.text);
    EXPECT_EQ(error.rfind(c.expect, 0), 0u) << "input:\n" << c.text << "error: " << error;
  }
}

TEST(GraphIoTest, ValidCaseParses) {
  EXPECT_EQ(ErrorOf("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"),
            "");
}

TEST(GraphIoTest, MissingFileAndAtomicWrite) {
  EXPECT_THROW(ReadPoseGraph("/nonexistent/graph.g2o"), InputError);
  const PoseGraph g = ParsePoseGraph("VERTEX_SE2 0 0 0 0\n", "g");
  EXPECT_THROW(WriteG2o(g, "/nonexistent_dir/out.g2o"), std::runtime_error);
  const std::string path = testing::TempDir() + "/graph_io_test.g2o";
  WriteG2o(g, path);
  EXPECT_EQ(ReadPoseGraph(path).g2.nodes.size(), 1u);
  std::remove(path.c_str());
}

TEST(GraphIoTest, ValidateGraphCatchesNanAndMissingNodes) {
  PoseGraph g = ParsePoseGraph("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n", "g");
  EXPECT_EQ(ValidateGraph(g), "");
  g.g2.nodes[1].x = std::nan("");
  EXPECT_EQ(ValidateGraph(g), "node 1: non-finite pose");
  g.g2.nodes[1].x = 0;
  Edge2 e;
  e.from = 0;
  e.to = 3;
  g.g2.edges.push_back(e);
  EXPECT_EQ(ValidateGraph(g), "edge 0 (0 -> 3): missing node 3");
  g.g2.edges[0].to = 1;
  g.g2.edges[0].information(1, 1) = std::nan("");
  EXPECT_EQ(ValidateGraph(g), "edge 0 (0 -> 1): information matrix has a non-finite entry");
  PoseGraph empty;
  EXPECT_EQ(ValidateGraph(empty), "empty graph (no nodes)");
}

TEST(GraphIoTest, IntelFilesIfPresent) {
  const char* env = std::getenv("MONITOR_DATA");
  const std::string data = env ? env : std::string(MONITOR_PARAMS_DIR) + "/../../shared/data";
  std::ifstream probe(data + "/pose_graphs/input_INTEL_g2o.graph");
  if (!probe) GTEST_SKIP() << "no pose graphs under " << data << " (set MONITOR_DATA)";
  const PoseGraph g2o = ReadPoseGraph(data + "/pose_graphs/input_INTEL_g2o.graph");
  const PoseGraph toro = ReadPoseGraph(data + "/pose_graphs/INTEL_P_toro.graph");
  EXPECT_EQ(g2o.num_nodes(), 1228u);
  EXPECT_EQ(toro.num_nodes(), 1228u);
  EXPECT_EQ(g2o.num_edges(), 1483u);
  EXPECT_EQ(toro.num_edges(), 1505u);
  // Same measurements; the rotation weight (I33) is the same in both files' conventions.
  EXPECT_DOUBLE_EQ(g2o.g2.edges[2].information(2, 2), toro.g2.edges[2].information(2, 2));
  EXPECT_DOUBLE_EQ(g2o.g2.edges[2].measurement.x, toro.g2.edges[2].measurement.x);
}

}  // namespace
}  // namespace monitor_slam
