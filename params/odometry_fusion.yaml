# Planar EKF fusing T265, wheel and visual odometry (monitor_vo::OdometryFusionOptions). Every key
# with its default; see docs/odometry.md.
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
