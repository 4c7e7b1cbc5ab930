// Arm joint angles for /joint_states: the model angle (rotating: phi0 + omega t, t the ROS time in
// seconds; fixed: a constant) or the last encoder reading. No ROS types: the nodelet converts.
// Not thread-safe: the nodelet calls it from one callback queue.
#ifndef MONITOR_DESCRIPTION_ARM_JOINT_SOURCE_H_
#define MONITOR_DESCRIPTION_ARM_JOINT_SOURCE_H_

#include <string>

#include "monitor_common/options.h"
#include "monitor_common/robot_geometry.h"

namespace monitor_description {

struct ArmJointPublisherOptions {
  monitor_common::ArmMotionOptions motion;
  double publish_rate_hz = 50.0;   // /joint_states rate [Hz]
  std::string encoder_topic;       // encoder mode: sensor_msgs/JointState input topic
  double encoder_timeout_s = 0.5;  // encoder mode: readings older than this are stale [s]

  template <class V>
  void Visit(V& v) {
    v("motion", motion);
    v("publish_rate_hz", publish_rate_hz);
    v("encoder_topic", encoder_topic);
    v("encoder_timeout_s", encoder_timeout_s);
  }
  std::string Validate() const;
};

struct ArmAngles {
  double upper_rad = 0.0;
  double lower_rad = 0.0;
};

class ArmJointSource {
 public:
  explicit ArmJointSource(const ArmJointPublisherOptions& options) : options_(options) {}

  // Encoder mode: a reading at t_s. `lower_rad` may be absent (NaN): then the lower arm is the
  // upper angle plus lower_phase_offset_rad. Returns false (and keeps nothing) for a non-finite
  // upper angle or a time before the previous reading.
  bool AddEncoderReading(double t_s, double upper_rad, double lower_rad);

  // Angles to publish at t_s; false when there is nothing valid to publish (encoder mode with no
  // reading yet or a stale one). `why` says why not.
  bool AnglesAt(double t_s, ArmAngles* angles, std::string* why) const;

  bool encoder_mode() const { return options_.motion.mode == "encoder"; }
  int rejected_readings() const { return rejected_readings_; }

 private:
  ArmJointPublisherOptions options_;
  bool have_reading_ = false;
  double reading_t_s_ = 0.0;
  ArmAngles reading_;
  int rejected_readings_ = 0;
};

}  // namespace monitor_description

#endif  // MONITOR_DESCRIPTION_ARM_JOINT_SOURCE_H_
