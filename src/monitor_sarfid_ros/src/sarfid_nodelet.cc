// SARFID nodelet: options -> core TagSolver -> tf2 -> publishers/services -> subscription ->
// timer. Reads wait in a bounded buffer until tf can give their antenna pose in the map frame at
// their stamp (up to tf_wait_s); the solver's worker thread solves a tag when its burst ends and
// the timer publishes the estimates. Callbacks run on the nodelet's single-threaded queue.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <monitor_msgs/RfidReadArray.h>
#include <monitor_msgs/TagEstimateArray.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <optional>

#include <pluginlib/class_list_macros.hpp>

#include "monitor_ros_common/ros_params.h"
#include "monitor_sarfid/tag_solver.h"
#include "monitor_sarfid_ros/sarfid_node_options.h"

namespace monitor_sarfid_ros {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

bool ValidEpc(std::string* epc) {
  if (epc->empty()) return false;
  for (char& c : *epc) {
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return true;
}

ros::Time ToRosTime(double t_s) { return t_s > 0.0 ? ros::Time(t_s) : ros::Time(); }

}  // namespace

class SarfidNodelet : public nodelet::Nodelet {
 public:
  ~SarfidNodelet() override {
    timer_.stop();
    reads_sub_.shutdown();
    if (!solver_) return;
    solver_->Finish();
    SaveInventory(nullptr);
    solver_.reset();
  }

 private:
  struct Pending {
    monitor_msgs::RfidRead read;
    ros::Time arrival;
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    if (!monitor_ros_common::LoadOptionsOrShutdown(pnh, getName(), &options_)) return;
    std::optional<monitor_sarfid::Volume> volume;
    if (!options_.volume.empty()) {
      monitor_sarfid::Volume box;
      monitor_sarfid::ParseVolume(options_.volume, &box);  // validated
      volume = box;
    }
    solver_ = std::make_unique<monitor_sarfid::TagSolver>(
        options_.sarfid, [this](const monitor_sarfid::TagEstimate&) { new_results_ = true; },
        volume);
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(options_.tf_cache_s));
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    tags_pub_ = nh.advertise<monitor_msgs::TagEstimateArray>("sarfid/tags", 1, true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("sarfid/markers", 1, true);
    save_srv_ = pnh.advertiseService("save_inventory", &SarfidNodelet::OnSave, this);
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID("sarfid");
    updater_->add("SARFID", this, &SarfidNodelet::Diagnose);
    reads_sub_ = nh.subscribe("rfid/reads", 100, &SarfidNodelet::OnReads, this);
    timer_ = nh.createTimer(ros::Duration(options_.tick_period_s), &SarfidNodelet::OnTimer, this);
    NODELET_INFO("%s: SARFID on rfid/reads, estimates in %s", getName().c_str(),
                 options_.map_frame.c_str());
  }

  void OnReads(const monitor_msgs::RfidReadArray::ConstPtr& msg) {
    const ros::Time now = ros::Time::now();
    for (const monitor_msgs::RfidRead& r : msg->reads) {
      ++received_;
      pending_.push_back({r, now});
      if (static_cast<int>(pending_.size()) > options_.max_pending_reads) {
        pending_.pop_front();
        ++dropped_overflow_;
      }
    }
    ResolvePending(now);
  }

  // Feeds every pending read whose pose tf can give; drops those that waited too long.
  void ResolvePending(const ros::Time& now) {
    std::deque<Pending> keep;
    for (Pending& p : pending_) {
      const monitor_msgs::RfidRead& r = p.read;
      std::string epc = r.epc;
      if (!ValidEpc(&epc) || !std::isfinite(r.phase_rad) || r.phase_rad < 0.0 ||
          r.phase_rad >= kTwoPi || !std::isfinite(r.frequency_hz) || r.frequency_hz <= 0.0 ||
          !std::isfinite(r.rssi_dbm) || r.header.stamp.isZero() || r.header.frame_id.empty()) {
        ++rejected_;
        continue;
      }
      if (!tf_buffer_->canTransform(options_.map_frame, r.header.frame_id, r.header.stamp)) {
        if ((now - p.arrival).toSec() > options_.tf_wait_s) {
          ++dropped_no_tf_;
        } else {
          keep.push_back(std::move(p));
        }
        continue;
      }
      geometry_msgs::TransformStamped T;
      try {
        T = tf_buffer_->lookupTransform(options_.map_frame, r.header.frame_id, r.header.stamp);
      } catch (const tf2::TransformException&) {
        ++dropped_no_tf_;
        continue;
      }
      const auto& t = T.transform;
      const Eigen::Quaterniond q(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
      monitor_sarfid::TagRead read;
      read.t_s = r.header.stamp.toSec();
      read.antenna = r.antenna_port;
      read.frequency_hz = r.frequency_hz;
      read.phase_rad = r.phase_rad;
      read.rssi_dbm = r.rssi_dbm;
      read.p_world_antenna = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
      read.boresight_world = q.normalized() * Eigen::Vector3d::UnitX();
      solver_->AddRead(epc, read);
      ++used_;
      if (read.t_s >= last_read_s_) {
        last_read_s_ = read.t_s;
        last_read_arrival_ = p.arrival;
      }
    }
    pending_.swap(keep);
  }

  void OnTimer(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    ResolvePending(now);
    // The reads' clock, advanced by the time elapsed since the newest read arrived.
    if (last_read_s_ > 0.0) solver_->Tick(last_read_s_ + (now - last_read_arrival_).toSec());
    if (new_results_.exchange(false) ||
        (now - last_publish_).toSec() >= options_.publish_period_s) {
      Publish(now);
      last_publish_ = now;
    }
    updater_->update();
  }

  void Publish(const ros::Time& now) {
    const auto results = solver_->Results();
    monitor_msgs::TagEstimateArray tags;
    tags.header.stamp = now;
    tags.header.frame_id = options_.map_frame;
    visualization_msgs::MarkerArray markers;
    for (const auto& [epc, e] : results) {
      monitor_msgs::TagEstimate m;
      m.epc = epc;
      m.position.x = e.p_world.x();
      m.position.y = e.p_world.y();
      m.position.z = e.p_world.z();
      for (int i = 0; i < 9; ++i) m.covariance[i] = e.covariance(i / 3, i % 3);
      m.sigma.x = e.sigma.x();
      m.sigma.y = e.sigma.y();
      m.sigma.z = e.sigma.z();
      m.quality = e.quality;
      m.n_reads = static_cast<uint32_t>(std::max(0, e.n_reads));
      m.n_antennas = static_cast<uint32_t>(std::max(0, e.n_antennas));
      m.aperture.x = e.aperture.x();
      m.aperture.y = e.aperture.y();
      m.aperture.z = e.aperture.z();
      m.status = static_cast<uint8_t>(e.status);
      m.first_read = ToRosTime(e.first_read_s);
      m.last_read = ToRosTime(e.last_read_s);
      tags.tags.push_back(m);
      if (e.status == monitor_sarfid::TagStatus::kInsufficient) continue;
      auto id = marker_ids_.emplace(epc, static_cast<int>(marker_ids_.size())).first->second;
      visualization_msgs::Marker s;
      s.header = tags.header;
      s.ns = "sarfid_tags";
      s.id = id;
      s.type = visualization_msgs::Marker::SPHERE;
      s.action = visualization_msgs::Marker::ADD;
      s.pose.position = m.position;
      s.pose.orientation.w = 1.0;
      s.scale.x = std::max(2.0 * e.sigma.x(), options_.min_marker_size_m);
      s.scale.y = std::max(2.0 * e.sigma.y(), options_.min_marker_size_m);
      s.scale.z = std::max(2.0 * e.sigma.z(), options_.min_marker_size_m);
      const double q = std::clamp(e.quality, 0.0, 1.0);
      s.color.r = static_cast<float>(1.0 - q);
      s.color.g = static_cast<float>(q);
      s.color.b = 0.0f;
      s.color.a = 0.8f;
      markers.markers.push_back(s);
      visualization_msgs::Marker text = s;
      text.ns = "sarfid_epc";
      text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      text.text = epc;
      text.pose.position.z += s.scale.z / 2.0 + 0.05;
      text.scale.x = text.scale.y = 0.0;
      text.scale.z = 0.05;
      text.color.r = text.color.g = text.color.b = 1.0f;
      text.color.a = 1.0f;
      markers.markers.push_back(text);
    }
    tags_pub_.publish(tags);
    markers_pub_.publish(markers);
  }

  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const monitor_sarfid::TagSolver::Stats s = solver_->stats();
    const long long dropped = dropped_no_tf_ + dropped_overflow_;
    if (dropped > dropped_at_last_diag_ || rejected_ > rejected_at_last_diag_) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "reads dropped or rejected");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
    }
    dropped_at_last_diag_ = dropped;
    rejected_at_last_diag_ = rejected_;
    stat.add("reads received", received_);
    stat.add("reads used", used_);
    stat.add("reads rejected (bad values)", rejected_);
    stat.add("reads dropped (no tf)", dropped_no_tf_);
    stat.add("reads dropped (buffer full)", dropped_overflow_);
    stat.add("reads waiting for tf", pending_.size());
    stat.add("reads discarded (max_reads_per_tag)", s.reads_discarded);
    stat.add("tags", s.tags);
    stat.add("solves", s.solves);
    stat.add("solve jobs dropped (retried)", s.jobs_dropped);
    stat.add("solve queue", s.queue_size);
  }

  bool OnSave(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::string message;
    res.success = SaveInventory(&message);
    res.message = message;
    return true;
  }

  // Writes the current estimates to inventory_file (atomically). false with a message on error.
  bool SaveInventory(std::string* message) {
    std::string text;
    bool ok = false;
    if (options_.inventory_file.empty()) {
      text = "no inventory_file set";
    } else {
      std::vector<monitor_sarfid::TagEstimate> tags;
      for (const auto& [epc, e] : solver_->Results()) tags.push_back(e);
      try {
        monitor_sarfid::WriteTagsCsv(options_.inventory_file, tags);
        text = std::to_string(tags.size()) + " tags written to " + options_.inventory_file;
        ok = true;
      } catch (const std::exception& e) {
        text = e.what();
      }
    }
    if (message) *message = text;
    if (ok) {
      ROS_INFO("%s: %s", getName().c_str(), text.c_str());
    } else if (!options_.inventory_file.empty()) {
      ROS_ERROR("%s: inventory not saved: %s", getName().c_str(), text.c_str());
    }
    return ok;
  }

  SarfidNodeOptions options_;
  std::unique_ptr<monitor_sarfid::TagSolver> solver_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::Publisher tags_pub_, markers_pub_;
  ros::Subscriber reads_sub_;
  ros::ServiceServer save_srv_;
  ros::Timer timer_;
  std::deque<Pending> pending_;
  std::atomic<bool> new_results_{false};
  std::map<std::string, int> marker_ids_;
  double last_read_s_ = 0.0;
  ros::Time last_read_arrival_, last_publish_;
  long long received_ = 0, used_ = 0, rejected_ = 0, dropped_no_tf_ = 0, dropped_overflow_ = 0;
  long long dropped_at_last_diag_ = 0, rejected_at_last_diag_ = 0;
};

}  // namespace monitor_sarfid_ros

PLUGINLIB_EXPORT_CLASS(monitor_sarfid_ros::SarfidNodelet, nodelet::Nodelet)
