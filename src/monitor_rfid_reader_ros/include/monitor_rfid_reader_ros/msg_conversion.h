// monitor_rfid_reader::TagRead <-> monitor_msgs::RfidRead (same units; stamp on the ROS clock).
#ifndef MONITOR_RFID_READER_ROS_MSG_CONVERSION_H_
#define MONITOR_RFID_READER_ROS_MSG_CONVERSION_H_

#include <vector>

#include <monitor_msgs/RfidRead.h>
#include <monitor_msgs/RfidReadArray.h>

#include "monitor_rfid_reader/tag_read.h"

namespace monitor_rfid_reader_ros {

monitor_msgs::RfidRead ToMsg(const monitor_rfid_reader::TagRead& read);
monitor_rfid_reader::TagRead FromMsg(const monitor_msgs::RfidRead& msg);
// header.stamp = batch_stamp, reads in the given (time) order.
monitor_msgs::RfidReadArray ToMsg(const std::vector<monitor_rfid_reader::TagRead>& reads,
                                  const ros::Time& batch_stamp);

}  // namespace monitor_rfid_reader_ros

#endif  // MONITOR_RFID_READER_ROS_MSG_CONVERSION_H_
