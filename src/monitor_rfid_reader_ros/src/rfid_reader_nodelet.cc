// The R700 driver nodelet: params (params/rfid_reader.yaml) -> monitor_rfid_reader::ReaderDriver
// -> monitor_msgs/RfidReadArray on rfid/reads (each read: header.stamp = read time on the ROS
// clock, frame_id = its antenna frame). Diagnostics: connection state, clock offset / drift /
// residual, and the counters (reads, malformed, unknown ports, duplicates, gaps, reconnections).
// The driver's thread publishes; onInit returns at once; the destructor stops the inventory.
#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "monitor_rfid_reader/reader_driver.h"
#include "monitor_rfid_reader_ros/msg_conversion.h"
#include "monitor_ros_common/ros_params.h"

namespace monitor_rfid_reader_ros {

using monitor_rfid_reader::DriverState;
using monitor_rfid_reader::LogLevel;

class RfidReaderNodelet : public nodelet::Nodelet {
 public:
  ~RfidReaderNodelet() override {
    timer_.stop();  // no diagnostics callback on a stopping driver
    if (driver_) driver_->Stop();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    if (!monitor_ros_common::LoadOptionsOrShutdown(pnh, getName(), &options_)) return;
    publisher_ = nh.advertise<monitor_msgs::RfidReadArray>("rfid/reads", 100);
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh);
    diagnostics_->setHardwareID("impinj_r700 " + options_.base_url);
    diagnostics_->add("rfid reader", this, &RfidReaderNodelet::Diagnose);
    driver_ = std::make_unique<monitor_rfid_reader::ReaderDriver>(
        options_,
        [this](std::vector<monitor_rfid_reader::TagRead>&& batch) {
          publisher_.publish(ToMsg(batch, ros::Time::now()));
        },
        [this](LogLevel level, const std::string& message) {
          // The driver logs at most once per connection attempt or per 5 s of bad events.
          if (level == LogLevel::kError) {
            NODELET_ERROR("%s", message.c_str());
          } else if (level == LogLevel::kWarn) {
            NODELET_WARN("%s", message.c_str());
          } else {
            NODELET_INFO("%s", message.c_str());
          }
        },
        [] { return ros::Time::now().toSec(); });
    timer_ = nh.createWallTimer(ros::WallDuration(1.0),
                                [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    driver_->Start();
    NODELET_INFO("rfid reader: %s, preset '%s', %zu antenna ports", options_.base_url.c_str(),
                 options_.preset_id.c_str(), options_.antennas.ports.size());
  }

  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    const monitor_rfid_reader::DriverStatus s = driver_->status();
    if (s.state == DriverState::kStreaming) {
      status.summary(diagnostic_msgs::DiagnosticStatus::OK, "streaming");
    } else if (s.auth_failures > 0 && s.streams_opened == 0) {
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, s.last_error);
    } else {
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     std::string(ToString(s.state)) + ": " + s.last_error);
    }
    status.add("state", ToString(s.state));
    status.add("reads", s.counters.reads);
    status.add("malformed events", s.counters.malformed);
    status.add("unknown antenna port", s.counters.unknown_port);
    status.add("duplicates", s.counters.duplicates);
    status.add("gaps", s.counters.gaps);
    status.add("gap time [s]", s.counters.gap_time_s);
    status.add("truncated lines", s.counters.truncated);
    status.add("streams opened", s.streams_opened);
    status.add("failures", s.failures);
    status.add("largest batch", s.max_batch);
    status.add("clock offset [s]", s.clock.offset_s);
    status.add("clock drift [ppm]", s.clock.drift_ppm);
    status.add("clock residual [s]", s.clock.residual_s);
    status.add("clock buckets", s.clock.buckets);
    status.add("clock resets", s.clock.resets);
    status.add("last error", s.last_error);
  }

  monitor_rfid_reader::ReaderOptions options_;
  ros::Publisher publisher_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer timer_;
  std::unique_ptr<monitor_rfid_reader::ReaderDriver> driver_;
};

}  // namespace monitor_rfid_reader_ros

PLUGINLIB_EXPORT_CLASS(monitor_rfid_reader_ros::RfidReaderNodelet, nodelet::Nodelet)
