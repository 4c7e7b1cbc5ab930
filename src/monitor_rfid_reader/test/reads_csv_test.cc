#include "monitor_rfid_reader/reads_csv.h"

#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>

#include "monitor_common/csv.h"

namespace monitor_rfid_reader {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/rfid_reads_test_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ReadsCsvTest, LoadsSortsAndMapsFrames) {
  const std::string path = WriteTemp("ok.csv",
                                     "t,epc,antenna,frequency_hz,phase_rad,rssi_dbm\n"
                                     "2.0,ab01,3,866300000,1.5,-60.5\n"
                                     "1.0,AB02,1,865700000,6.283185307179586,-55\n");
  const auto reads = LoadReadsCsv(path, PortFrameOptions());
  ASSERT_EQ(reads.size(), 2u);
  EXPECT_EQ(reads[0].epc, "AB02");
  EXPECT_EQ(reads[0].frame_id, "antenna_1");
  EXPECT_EQ(reads[0].phase_rad, 0.0);
  EXPECT_EQ(reads[0].reader_time_us, 1000000u);
  EXPECT_EQ(reads[1].epc, "AB01");
  EXPECT_EQ(reads[1].frame_id, "antenna_3");
  EXPECT_DOUBLE_EQ(reads[1].frequency_hz, 866.3e6);
  EXPECT_DOUBLE_EQ(reads[1].rssi_dbm, -60.5);
  ::unlink(path.c_str());
}

TEST(ReadsCsvTest, BadRecordsNameFileAndLine) {
  const std::string header = "t,epc,antenna,frequency_hz,phase_rad,rssi_dbm\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1.0,XYZ1,1,865700000,1.0,-50\n", "epc"},
      {"1.0,AB01,7,865700000,1.0,-50\n", "antenna"},
      {"1.0,AB01,1,865700000,7.0,-50\n", "phase_rad"},
      {"1.0,AB01,1,865700000,-0.1,-50\n", "phase_rad"},
      {"1.0,AB01,1,nan,1.0,-50\n", "frequency_hz"},
  };
  for (const auto& c : cases) {
    const std::string path =
        WriteTemp("bad.csv", header + "0.5,AB00,1,865700000,1.0,-50\n" + c.first);
    try {
      LoadReadsCsv(path, PortFrameOptions());
      ADD_FAILURE() << "no error for " << c.first;
    } catch (const monitor_common::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path + ":3:"), std::string::npos) << what;
      EXPECT_NE(what.find(c.second), std::string::npos) << what;
    }
    ::unlink(path.c_str());
  }
}

}  // namespace
}  // namespace monitor_rfid_reader
