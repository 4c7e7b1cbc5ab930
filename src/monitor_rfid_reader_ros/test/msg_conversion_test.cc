#include "monitor_rfid_reader_ros/msg_conversion.h"

#include <gtest/gtest.h>

namespace monitor_rfid_reader_ros {
namespace {

TEST(MsgConversionTest, RoundTrip) {
  monitor_rfid_reader::TagRead r;
  r.stamp_s = 1700000000.123456;
  r.frame_id = "antenna_3";
  r.epc = "E2801170000000000000000A";
  r.antenna_port = 3;
  r.frequency_hz = 866.9e6;
  r.phase_rad = 4.5;
  r.rssi_dbm = -57.5;
  r.doppler_hz = 1.25;
  r.reader_time_us = 1699999997123456ULL;
  const monitor_msgs::RfidReadArray array = ToMsg({r, r}, ros::Time(1700000001.0));
  ASSERT_EQ(array.reads.size(), 2u);
  EXPECT_EQ(array.header.stamp, ros::Time(1700000001.0));
  const monitor_msgs::RfidRead& m = array.reads[1];
  EXPECT_EQ(m.header.frame_id, "antenna_3");
  EXPECT_EQ(m.header.stamp.sec, 1700000000u);
  EXPECT_NEAR(m.header.stamp.nsec, 123456000u, 1000);
  const monitor_rfid_reader::TagRead back = FromMsg(m);
  EXPECT_NEAR(back.stamp_s, r.stamp_s, 1e-6);
  EXPECT_EQ(back.frame_id, r.frame_id);
  EXPECT_EQ(back.epc, r.epc);
  EXPECT_EQ(back.antenna_port, r.antenna_port);
  EXPECT_DOUBLE_EQ(back.frequency_hz, r.frequency_hz);
  EXPECT_DOUBLE_EQ(back.phase_rad, r.phase_rad);
  EXPECT_FLOAT_EQ(back.rssi_dbm, r.rssi_dbm);
  EXPECT_FLOAT_EQ(back.doppler_hz, r.doppler_hz);
  EXPECT_EQ(back.reader_time_us, r.reader_time_us);
}

}  // namespace
}  // namespace monitor_rfid_reader_ros
