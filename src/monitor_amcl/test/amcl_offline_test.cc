// Runs the built amcl_offline on a generated map and CARMEN log.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "monitor_map/map_io.h"
#include "test_util.h"

namespace monitor_amcl {
namespace {

int RunTool(const std::string& args, std::string* err = nullptr) {
  const std::string err_file = "/tmp/amcl_offline_test_err_" + std::to_string(getpid());
  const int rc = std::system(
      (std::string(MONITOR_TOOL_DIR) + "/amcl_offline " + args + " >/dev/null 2>" + err_file)
          .c_str());
  if (err) {
    std::ifstream in(err_file);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  std::remove(err_file.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class AmclOfflineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/amcl_offline_test_XXXXXX";
    dir_ = mkdtemp(tmpl);
    const monitor_map::OccupancyGrid g = TestMap();
    monitor_map::SaveMap(g, dir_ + "/room.yaml");
    std::ofstream log(dir_ + "/room.log");
    log << "# generated\n";
    for (int k = 0; k < 40; ++k) {
      truth_.emplace_back(1.0 + 0.15 * k, 1.0 + 0.05 * k, 0.1);
      const LaserScan2D s = CastScan(g, truth_.back(), 180, M_PI * 179.0 / 180.0);
      // Odometry: 3 % long, in its own frame.
      const Eigen::Vector3d odom(0.15 * k * 1.03, 0.05 * k * 1.03, 0.1);
      log << "FLASER 180";
      for (float r : s.ranges_m) log << " " << (r >= 20.0f ? 81.83f : r);
      log << " " << odom.x() << " " << odom.y() << " " << odom.z() << " " << odom.x() << " "
          << odom.y() << " " << odom.z() << " " << 100 + k << ".25 host " << 100 + k << ".25\n";
    }
  }
  std::string dir_;
  std::vector<Eigen::Vector3d> truth_;
};

TEST_F(AmclOfflineTest, LocalizesAndWritesTum) {
  std::string err;
  ASSERT_EQ(RunTool("--map " + dir_ + "/room.yaml --carmen " + dir_ + "/room.log --out " + dir_ +
                        "/traj.txt --initial 1.05,0.95,0.12",
                    &err),
            0)
      << err;
  std::ifstream in(dir_ + "/traj.txt");
  std::string line;
  size_t k = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double t, x, y, z, qx, qy, qz, qw;
    ASSERT_TRUE(ss >> t >> x >> y >> z >> qx >> qy >> qz >> qw) << line;
    ASSERT_LT(k, truth_.size());
    EXPECT_DOUBLE_EQ(t, 100 + k + 0.25);
    EXPECT_EQ(z, 0.0);
    if (k >= 10) {
      EXPECT_LT(std::hypot(x - truth_[k].x(), y - truth_[k].y()), 0.1) << k;
      EXPECT_NEAR(2 * std::atan2(qz, qw), 0.1, 0.05) << k;
    }
    ++k;
  }
  EXPECT_EQ(k, truth_.size());
}

TEST_F(AmclOfflineTest, UsageAndInputErrors) {
  std::string err;
  const std::string base = "--map " + dir_ + "/room.yaml --carmen " + dir_ + "/room.log ";
  EXPECT_EQ(RunTool(base), 2);
  EXPECT_EQ(RunTool(base + "--out x --initial 1,2"), 2);
  EXPECT_EQ(RunTool(base + "--out x --initial 1,2,3 --global"), 2);
  EXPECT_EQ(RunTool(base + "--out x --bogus"), 2);
  EXPECT_EQ(RunTool("--map " + dir_ + "/none.yaml --carmen " + dir_ + "/room.log --out x", &err),
            1);
  EXPECT_EQ(err.rfind("amcl_offline: " + dir_ + "/none.yaml", 0), 0u) << err;
  std::ofstream(dir_ + "/bad.log") << "FLASER 2 1\n";
  EXPECT_EQ(RunTool("--map " + dir_ + "/room.yaml --carmen " + dir_ + "/bad.log --out x", &err), 1);
  EXPECT_EQ(err.rfind("amcl_offline: " + dir_ + "/bad.log:1:", 0), 0u) << err;
  std::ofstream(dir_ + "/p.yaml") << "max_particles: 10\nmin_particles: 100\n";
  EXPECT_EQ(RunTool(base + "--out x --params " + dir_ + "/p.yaml", &err), 1);
  EXPECT_NE(err.find("max_particles"), std::string::npos) << err;
  std::ofstream(dir_ + "/typo.yaml") << "max_particle: 10\n";
  EXPECT_EQ(RunTool(base + "--out x --params " + dir_ + "/typo.yaml", &err), 1);
  EXPECT_NE(err.find("max_particle"), std::string::npos) << err;
}

}  // namespace
}  // namespace monitor_amcl
