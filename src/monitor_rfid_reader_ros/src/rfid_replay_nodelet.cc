// Replays a reads CSV (params/rfid_replay.yaml) on rfid/reads with the driver's message layout,
// paced on the wall clock (scaled by rate). Stamps: the CSV time (use_csv_time) or shifted so the
// first read is at the start of the replay. A malformed CSV stops the node with one line naming
// the file and line. The replay runs on its own thread, joined in the destructor.
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "monitor_common/csv.h"
#include "monitor_rfid_reader/reads_csv.h"
#include "monitor_rfid_reader/replay_source.h"
#include "monitor_rfid_reader_ros/msg_conversion.h"
#include "monitor_ros_common/ros_params.h"

namespace monitor_rfid_reader_ros {

class RfidReplayNodelet : public nodelet::Nodelet {
 public:
  ~RfidReplayNodelet() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    if (!monitor_ros_common::LoadOptionsOrShutdown(pnh, getName(), &options_)) return;
    std::vector<monitor_rfid_reader::TagRead> reads;
    try {
      reads = monitor_rfid_reader::LoadReadsCsv(options_.reads_csv, options_.antennas);
    } catch (const std::exception& e) {
      monitor_ros_common::ReportFatalParamError(getName(), e.what());
      return;
    }
    source_ = std::make_unique<monitor_rfid_reader::ReplaySource>(std::move(reads), options_);
    publisher_ = nh.advertise<monitor_msgs::RfidReadArray>("rfid/reads", 100);
    NODELET_INFO("rfid replay: %zu reads from %s at %.2fx%s", source_->size(),
                 options_.reads_csv.c_str(), options_.rate, options_.loop ? ", looping" : "");
    thread_ = std::thread([this] { Run(); });
  }

  bool SleepUntil(const ros::WallTime& t) {
    std::unique_lock<std::mutex> lock(mutex_);
    const double wait = (t - ros::WallTime::now()).toSec();
    if (wait > 0) cv_.wait_for(lock, std::chrono::duration<double>(wait), [this] { return stop_; });
    return !stop_;
  }

  void Run() {
    const ros::WallTime wall_start =
        ros::WallTime::now() + ros::WallDuration(options_.start_delay_s);
    if (!SleepUntil(wall_start)) return;
    // Due times are on the stamp clock: ROS now at the start, or the CSV time.
    std::vector<monitor_rfid_reader::TagRead> batch;
    double due = 0.0;
    double clock_start = ros::Time::now().toSec();
    if (options_.use_csv_time && source_->size() > 0) {
      source_->Begin(0.0);
      if (!source_->NextBatch(&batch, &due)) return;
      clock_start = batch.front().stamp_s;
      source_->Begin(clock_start);
    } else {
      source_->Begin(clock_start);
    }
    while (source_->NextBatch(&batch, &due)) {
      if (!SleepUntil(wall_start + ros::WallDuration(due - clock_start))) return;
      publisher_.publish(ToMsg(batch, ros::Time::now()));
    }
    NODELET_INFO("rfid replay: done, %llu reads published",
                 static_cast<unsigned long long>(source_->published()));
  }

  monitor_rfid_reader::ReplayOptions options_;
  std::unique_ptr<monitor_rfid_reader::ReplaySource> source_;
  ros::Publisher publisher_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace monitor_rfid_reader_ros

PLUGINLIB_EXPORT_CLASS(monitor_rfid_reader_ros::RfidReplayNodelet, nodelet::Nodelet)
