#include "monitor_rfid_reader_ros/msg_conversion.h"

namespace monitor_rfid_reader_ros {

monitor_msgs::RfidRead ToMsg(const monitor_rfid_reader::TagRead& r) {
  monitor_msgs::RfidRead m;
  m.header.stamp.fromSec(r.stamp_s);
  m.header.frame_id = r.frame_id;
  m.epc = r.epc;
  m.antenna_port = static_cast<uint8_t>(r.antenna_port);
  m.frequency_hz = r.frequency_hz;
  m.phase_rad = r.phase_rad;
  m.rssi_dbm = static_cast<float>(r.rssi_dbm);
  m.doppler_hz = static_cast<float>(r.doppler_hz);
  m.reader_timestamp_us = r.reader_time_us;
  return m;
}

monitor_rfid_reader::TagRead FromMsg(const monitor_msgs::RfidRead& m) {
  monitor_rfid_reader::TagRead r;
  r.stamp_s = m.header.stamp.toSec();
  r.frame_id = m.header.frame_id;
  r.epc = m.epc;
  r.antenna_port = m.antenna_port;
  r.frequency_hz = m.frequency_hz;
  r.phase_rad = m.phase_rad;
  r.rssi_dbm = m.rssi_dbm;
  r.doppler_hz = m.doppler_hz;
  r.reader_time_us = m.reader_timestamp_us;
  return r;
}

monitor_msgs::RfidReadArray ToMsg(const std::vector<monitor_rfid_reader::TagRead>& reads,
                                  const ros::Time& batch_stamp) {
  monitor_msgs::RfidReadArray msg;
  msg.header.stamp = batch_stamp;
  msg.reads.reserve(reads.size());
  for (const auto& r : reads) msg.reads.push_back(ToMsg(r));
  return msg;
}

}  // namespace monitor_rfid_reader_ros
