#include "monitor_description/arm_joint_source.h"

#include <cmath>

namespace monitor_description {

std::string ArmJointPublisherOptions::Validate() const {
  return monitor_common::Check()
      .Nested("motion", motion.Validate())
      .InRange("publish_rate_hz", publish_rate_hz, 1.0, 1000.0)
      .That(motion.mode != "encoder" || !encoder_topic.empty(), "encoder_topic",
            "must be set when motion.mode is encoder")
      .Positive("encoder_timeout_s", encoder_timeout_s)
      .error();
}

bool ArmJointSource::AddEncoderReading(double t_s, double upper_rad, double lower_rad) {
  if (!std::isfinite(t_s) || !std::isfinite(upper_rad) || (have_reading_ && t_s < reading_t_s_)) {
    ++rejected_readings_;
    return false;
  }
  reading_.upper_rad = monitor_common::WrapAngle(upper_rad);
  reading_.lower_rad =
      std::isfinite(lower_rad)
          ? monitor_common::WrapAngle(lower_rad)
          : monitor_common::WrapAngle(upper_rad + options_.motion.lower_phase_offset_rad);
  reading_t_s_ = t_s;
  have_reading_ = true;
  return true;
}

bool ArmJointSource::AnglesAt(double t_s, ArmAngles* angles, std::string* why) const {
  if (!encoder_mode()) {
    angles->upper_rad =
        monitor_common::ModelArmAngle(options_.motion, t_s, monitor_common::ArmId::kUpper);
    angles->lower_rad =
        monitor_common::ModelArmAngle(options_.motion, t_s, monitor_common::ArmId::kLower);
    return true;
  }
  if (!have_reading_) {
    *why = "no encoder reading yet on " + options_.encoder_topic;
    return false;
  }
  if (t_s - reading_t_s_ > options_.encoder_timeout_s) {
    *why = "encoder reading on " + options_.encoder_topic + " is stale (" +
           std::to_string(t_s - reading_t_s_) + " s old)";
    return false;
  }
  *angles = reading_;
  return true;
}

}  // namespace monitor_description
