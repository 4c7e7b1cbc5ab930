// Runs the built grid_from_poses and carmen_noisy_odom on a small generated log.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "monitor_map/carmen_log.h"
#include "monitor_map/map_io.h"
#include "test_util.h"

namespace monitor_map {
namespace {

int RunTool(const std::string& command) {
  const int rc = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ErrOf(const std::string& command, const std::string& dir) {
  std::system((command + " >/dev/null 2>" + dir + "/err.txt").c_str());
  return ReadAll(dir + "/err.txt");
}

struct Streams {
  int code = -1;
  std::string out, err;
};

Streams StreamsOf(const std::string& command, const std::string& dir) {
  Streams r;
  const int rc = std::system((command + " >" + dir + "/out.txt 2>" + dir + "/err.txt").c_str());
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = ReadAll(dir + "/out.txt");
  r.err = ReadAll(dir + "/err.txt");
  return r;
}

std::string RoomLog() {
  std::string text = "# generated\n";
  for (int k = 0; k < 10; ++k) {
    const double x = -1.0 + 0.2 * k, th = 0.2 * k;
    text += "ODOM 0 0 0 0 0 0 " + std::to_string(k) + " h " + std::to_string(k) + "\n";
    text += "FLASER 180";
    for (int i = 0; i < 180; ++i) {
      const double a = th - M_PI / 2 + i * M_PI / 180;
      const double c = std::cos(a), s = std::sin(a);
      const double tx = c > 1e-9 ? (3 - x) / c : (c < -1e-9 ? (-3 - x) / c : 1e9);
      const double ty = s > 1e-9 ? 3 / s : (s < -1e-9 ? -3 / s : 1e9);
      text += " " + std::to_string(std::min(tx, ty));
    }
    char tail[200];
    std::snprintf(tail, sizeof(tail), " %f 0 %f %f 0 %f %d.5 h %d.5\n", x, th, x, th, k, k);
    text += tail;
  }
  return text;
}

class ToolsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir();
    WriteText(dir_ + "/room.log", RoomLog());
  }
  std::string Tool(const std::string& name) { return std::string(MONITOR_TOOL_DIR) + "/" + name; }
  std::string dir_;
};

TEST_F(ToolsTest, GridFromPoses) {
  ASSERT_EQ(RunTool(Tool("grid_from_poses") + " --carmen " + dir_ +
                    "/room.log --resolution 0.05 --out " + dir_ + "/room.yaml"),
            0);
  const OccupancyGrid g = LoadMap(dir_ + "/room.yaml");
  int cx, cy;
  ASSERT_TRUE(g.WorldToCell({3.01, 0.5}, &cx, &cy));
  EXPECT_EQ(g.At(cx, cy), 100);
  ASSERT_TRUE(g.WorldToCell({0.0, 1.0}, &cx, &cy));
  EXPECT_EQ(g.At(cx, cy), 0);
  EXPECT_EQ(RunTool(Tool("grid_from_poses") + " --carmen " + dir_ + "/room.log"), 2);
  EXPECT_EQ(RunTool(Tool("grid_from_poses") + " --carmen x --out y --resolution -1"), 2);
  // The shared command-line parser: unknown, repeated, value-less options are usage errors.
  EXPECT_EQ(RunTool(Tool("grid_from_poses") + " --carmen x --out y --bogus 1"), 2);
  EXPECT_EQ(RunTool(Tool("grid_from_poses") + " --carmen x --carmen z --out y"), 2);
  EXPECT_EQ(RunTool(Tool("grid_from_poses") + " --carmen x --out"), 2);
  const std::string usage = ErrOf(Tool("grid_from_poses") + " --carmen x --out y --bogus 1", dir_);
  EXPECT_EQ(usage.rfind("grid_from_poses: unknown", 0), 0u) << usage;
  WriteText(dir_ + "/bad.log", "FLASER 3 1 2\n");
  const std::string err = ErrOf(Tool("grid_from_poses") + " --carmen " + dir_ +
                                    "/bad.log --resolution 0.05 --out " + dir_ + "/b.yaml",
                                dir_);
  EXPECT_EQ(err.rfind("grid_from_poses: " + dir_ + "/bad.log:1: FLASER", 0), 0u) << err;
}

TEST_F(ToolsTest, CarmenNoisyOdom) {
  const std::string cmd = Tool("carmen_noisy_odom") + " --in " + dir_ + "/room.log --seed 3 --out ";
  ASSERT_EQ(RunTool(cmd + dir_ + "/n1.log"), 0);
  ASSERT_EQ(RunTool(cmd + dir_ + "/n2.log.gz --level harsh"), 0);
  EXPECT_EQ(RunTool(cmd + dir_ + "/n3.log --level nope"), 2);
  EXPECT_EQ(RunTool(Tool("carmen_noisy_odom") + " --in " + dir_ + "/room.log --out x"), 2);
  EXPECT_EQ(RunTool(Tool("carmen_noisy_odom") + " --in " + dir_ + "/none.log --out x --seed 1"), 1);
  EXPECT_EQ(RunTool(cmd + dir_ + "/n4.log --seed 4"), 2);  // --seed given twice
  EXPECT_EQ(RunTool(cmd + dir_ + "/n4.log --nope"), 2);
  EXPECT_EQ(RunTool(Tool("carmen_noisy_odom") + " --in " + dir_ + "/room.log --out " + dir_ +
                    "/n4.log --seed -1"),
            2);
  EXPECT_EQ(RunTool(Tool("carmen_noisy_odom") + " --in " + dir_ + "/room.log --out " + dir_ +
                    "/n4.log --seed 1x"),
            2);
  const auto truth = ReadCarmenScans(dir_ + "/room.log");
  const auto noisy = ReadCarmenScans(dir_ + "/n1.log");
  const auto harsh = ReadCarmenScans(dir_ + "/n2.log.gz");
  ASSERT_EQ(noisy.size(), truth.size());
  ASSERT_EQ(harsh.size(), truth.size());
  double moved = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_EQ(noisy[i].ranges_m, truth[i].ranges_m);
    EXPECT_DOUBLE_EQ(noisy[i].t_s, truth[i].t_s);
    EXPECT_TRUE(noisy[i].pose.isApprox(noisy[i].odom));
    moved += (noisy[i].odom - truth[i].odom).norm();
  }
  EXPECT_GT(moved, 1e-3);
  EXPECT_TRUE(noisy[0].odom.isApprox(truth[0].odom, 1e-5));
  // The other lines are copied.
  std::ifstream in(dir_ + "/n1.log");
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(first, "# generated");
  EXPECT_EQ(second.rfind("ODOM 0 0 0", 0), 0u);
}

// Both tools answer as every RunTool tool: --help / -h print the usage on stdout and exit 0; a
// usage error prints "<tool>: <what>" then the usage on the next line on stderr and exits 2.
TEST_F(ToolsTest, HelpAndUsageErrors) {
  for (const std::string name : {"grid_from_poses", "carmen_noisy_odom"}) {
    const Streams help = StreamsOf(Tool(name) + " --help", dir_);
    EXPECT_EQ(help.code, 0) << name;
    EXPECT_EQ(help.out.rfind("usage: " + name + " --", 0), 0u) << help.out;
    EXPECT_EQ(std::count(help.out.begin(), help.out.end(), '\n'), 1) << help.out;
    EXPECT_EQ(help.err, "") << name;
    const Streams h = StreamsOf(Tool(name) + " -h", dir_);
    EXPECT_EQ(h.code, 0) << name;
    EXPECT_EQ(h.out, help.out) << name;
    const Streams bogus = StreamsOf(Tool(name) + " --bogus", dir_);
    EXPECT_EQ(bogus.code, 2) << name;
    EXPECT_EQ(bogus.out, "") << name;
    EXPECT_EQ(bogus.err, name + ": unknown argument '--bogus'\n" + help.out);
    const Streams none = StreamsOf(Tool(name), dir_);
    EXPECT_EQ(none.code, 2) << name;
    EXPECT_EQ(none.out, "") << name;
    EXPECT_EQ(none.err, name + ": " + (name == "grid_from_poses" ? "--carmen" : "--in") +
                            " is required\n" + help.out);
  }
}

}  // namespace
}  // namespace monitor_map
