#include "monitor_map/carmen_log.h"

#include <gtest/gtest.h>

#include <cmath>

#include "monitor_common/csv.h"
#include "test_util.h"

namespace monitor_map {
namespace {

std::string Flaser(int n, double range, double x, double y, double th, double t) {
  std::string s = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) s += " " + std::to_string(range);
  char tail[256];
  std::snprintf(tail, sizeof(tail), " %g %g %g %g %g %g %.3f host %.3f", x, y, th, x + 1, y + 1, th,
                t, t);
  return s + tail;
}

TEST(CarmenLogTest, FlaserFieldsAndAngles) {
  CarmenScan scan;
  ASSERT_TRUE(ParseCarmenLine(Flaser(180, 2.5, 1, 2, 0.3, 10.5), "f.log", 7, &scan));
  EXPECT_EQ(scan.type, CarmenScanType::kFlaser);
  EXPECT_EQ(scan.line, 7);
  ASSERT_EQ(scan.ranges_m.size(), 180u);
  EXPECT_FLOAT_EQ(scan.ranges_m[5], 2.5f);
  EXPECT_TRUE(scan.pose.isApprox(Eigen::Vector3d(1, 2, 0.3)));
  EXPECT_TRUE(scan.odom.isApprox(Eigen::Vector3d(2, 3, 0.3)));
  EXPECT_DOUBLE_EQ(scan.t_s, 10.5);
  EXPECT_DOUBLE_EQ(scan.angle_min_rad, -M_PI / 2);
  EXPECT_NEAR(scan.angle_increment_rad, M_PI / 180, 1e-12);
  ASSERT_TRUE(ParseCarmenLine(Flaser(361, 1, 0, 0, 0, 1), "f.log", 1, &scan));
  EXPECT_NEAR(scan.angle_increment_rad, M_PI / 360, 1e-12);
  ASSERT_TRUE(ParseCarmenLine(Flaser(181, 1, 0, 0, 0, 1), "f.log", 1, &scan));
  EXPECT_NEAR(scan.angle_increment_rad, M_PI / 180, 1e-12);
  EXPECT_FALSE(ParseCarmenLine("ODOM 0 0 0 0 0 0 1 host 1", "f.log", 1, &scan));
  EXPECT_FALSE(ParseCarmenLine("# comment", "f.log", 1, &scan));
  EXPECT_FALSE(ParseCarmenLine("", "f.log", 1, &scan));
}

TEST(CarmenLogTest, RobotLaser1) {
  // 3 beams from -0.1 rad step 0.1, two remissions, laser 0.2 m ahead of the robot at (1, 0, pi/2).
  const std::string line =
      "ROBOTLASER1 0 -0.1 0.2 0.1 30 0.01 0 3 1 2 3 2 0.5 0.5 1 0.2 1.5707963 1 0 1.5707963 0 0 "
      "0.5 0.5 0 123.25 host 123.3";
  CarmenScan scan;
  ASSERT_TRUE(ParseCarmenLine(line, "r.log", 3, &scan));
  EXPECT_EQ(scan.type, CarmenScanType::kRobotLaser1);
  EXPECT_EQ(scan.ranges_m.size(), 3u);
  EXPECT_DOUBLE_EQ(scan.angle_min_rad, -0.1);
  EXPECT_DOUBLE_EQ(scan.angle_increment_rad, 0.1);
  EXPECT_DOUBLE_EQ(scan.max_range_m, 30);
  EXPECT_DOUBLE_EQ(scan.t_s, 123.25);
  EXPECT_NEAR(scan.laser_in_base.x(), 0.2, 1e-6);
  EXPECT_NEAR(scan.laser_in_base.y(), 0.0, 1e-6);
  const std::string rewritten =
      ReplaceCarmenPoses(line, "r.log", 3, Eigen::Vector3d(5, 6, 0), Eigen::Vector3d(5, 6, 0));
  ASSERT_TRUE(ParseCarmenLine(rewritten, "r.log", 3, &scan));
  EXPECT_NEAR(scan.pose.x(), 5, 1e-6);
  EXPECT_NEAR(scan.laser_in_base.x(), 0.2, 1e-5);
}

void ExpectError(const std::string& line, const std::string& needle) {
  CarmenScan scan;
  try {
    ParseCarmenLine(line, "bad.log", 42, &scan);
    ADD_FAILURE() << "no error: " << line.substr(0, 60);
  } catch (const monitor_common::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.log:42: ", 0), 0u) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(CarmenLogTest, MalformedLines) {
  ExpectError("FLASER", "truncated");
  ExpectError("FLASER abc 1 2", "num_readings");
  ExpectError("FLASER -3 1 2", "num_readings");
  ExpectError("FLASER 0 1 2 3 4 5 6 7", "no readings");
  ExpectError("FLASER 3 1 2 3 0 0 0 0 0", "truncated");
  ExpectError("FLASER 3 1 x 3 0 0 0 0 0 0 5 h 5", "range");
  ExpectError("FLASER 3 1 2 3 0 nan 0 0 0 0 5 h 5", "not finite");
  ExpectError("FLASER 3 1 2 3 0 0 0 0 0 0 t h 5", "ipc_timestamp");
  ExpectError("ROBOTLASER1 0 -0.1 0.2 0.1 30 0.01 0 3 1 2", "truncated");
  ExpectError("ROBOTLASER1 0 -0.1 0.2 0.1 30 0.01 0 3 1 2 3 0 0 0 0 0 0 0 0 0", "truncated");
}

TEST(CarmenLogTest, ReaderCountsLinesAndReadsGzip) {
  const std::string dir = MakeTempDir();
  WriteText(dir + "/a.log", "# header\nODOM 0 0 0 0 0 0 1 h 1\n" + Flaser(180, 1, 0, 0, 0, 1) +
                                "\n" + Flaser(180, 1, 1, 0, 0, 2) + "\nFLASER 2 1\n");
  CarmenLogReader reader(dir + "/a.log");
  CarmenScan scan;
  ASSERT_TRUE(reader.NextScan(&scan));
  EXPECT_EQ(scan.line, 3);
  ASSERT_TRUE(reader.NextScan(&scan));
  EXPECT_EQ(scan.line, 4);
  try {
    reader.NextScan(&scan);
    ADD_FAILURE() << "no error";
  } catch (const monitor_common::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dir + "/a.log:5: FLASER", 0), 0u) << e.what();
  }
  ASSERT_EQ(std::system(("gzip -k " + dir + "/a.log").c_str()), 0);
  CarmenLogReader gz(dir + "/a.log.gz");
  ASSERT_TRUE(gz.NextScan(&scan));
  EXPECT_EQ(scan.line, 3);
  EXPECT_THROW(CarmenLogReader(dir + "/none.log"), monitor_common::InputError);
}

TEST(CarmenLogRealData, IntelLog) {
  const std::string log = DataDir() + "/carmen_laser/intel-corrected.log.gz";
  if (!FileExists(log)) GTEST_SKIP() << "no shared data at " << log << " (set MONITOR_DATA)";
  const std::vector<CarmenScan> scans = ReadCarmenScans(log);
  ASSERT_EQ(scans.size(), 910u);
  EXPECT_EQ(scans[0].ranges_m.size(), 180u);
  // The log's own stamps go back by up to 0.9 s at four places; they are kept as they are.
  int backwards = 0;
  for (size_t i = 1; i < scans.size(); ++i) backwards += scans[i].t_s < scans[i - 1].t_s;
  EXPECT_EQ(backwards, 4);
}

TEST(Pose2Test, ComposeAndRelativeAreInverse) {
  const Eigen::Vector3d a(1, -2, 2.5), b(0.3, 0.4, 1.2);
  const Eigen::Vector3d ab = ComposePose2(a, b);
  EXPECT_TRUE(RelativePose2(a, ab).isApprox(b, 1e-12));
}

}  // namespace
}  // namespace monitor_map
