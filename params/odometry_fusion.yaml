# Odometry nodelet (monitor_vo_ros/OdometryFusionNodelet): RGB-D odometry (its keys under
# odometry/, loaded from rgbd_odometry.yaml) fused with the T265 and the wheels by a planar EKF
# (monitor_vo::OdometryFusionOptions under fusion/). Every key with its default; see docs/odometry.md.
odom_frame: odom                  # frame of /odom and parent of the tf it publishes
base_frame: base_link             # child frame of /odom
publish_tf: true                  # publish tf odom -> base_link
use_t265: true                    # fuse /t265/odom/sample
use_wheels: true                  # fuse /wheel/odom
t265_unit_covariance: 0.01        # T265 pose covariance at confidence 3 (x10 per level lost)
depth_scale: 1000.0               # 16UC1 / mono16 depth units per metre (realsense: mm)
tf_timeout_s: 0.1                 # bounded wait for the base -> camera transform [s]
sync_queue_size: 10               # ApproximateTime queue of colour, depth, camera_info
fusion:
  accel_noise_m_s2: 0.5              # process noise of the forward speed [m/s^2/sqrt(Hz)]
  yaw_accel_noise_rad_s2: 1.0        # process noise of the yaw rate [rad/s^2/sqrt(Hz)]
  scale_drift_per_sqrt_s: 0.001      # random walk of the T265 scale [1/sqrt(s)]
  bias_drift_rad_s_per_sqrt_s: 0.0001  # random walk of the T265 yaw-rate bias [rad/s/sqrt(s)]
  t265_speed_std_m_s: 0.02           # T265 forward speed noise at high confidence [m/s]
  t265_yaw_rate_std_rad_s: 0.01      # T265 yaw rate noise at high confidence [rad/s]
  t265_low_confidence_factor: 10.0   # noise multiplier at confidence 1 (its sqrt at confidence 2)
  wheel_speed_std_m_s: 0.03          # wheel forward speed noise [m/s]
  wheel_yaw_rate_std_rad_s: 0.05     # wheel yaw rate noise [rad/s]
  visual_position_std_m: 0.01        # visual position noise [m]
  visual_yaw_std_rad: 0.01           # visual heading noise [rad]
  initial_scale_std: 0.05            # prior std of the T265 scale
  initial_bias_std_rad_s: 0.01       # prior std of the T265 yaw-rate bias [rad/s]
  gate_chi2: 16.0                    # innovation gate (chi-square)
  max_delay_s: 0.5                   # older measurements are dropped [s]
  reset_on_time_jump_s: 1.0          # time going back by more resets the filter [s]
