# monitor_description/ArmJointPublisherNodelet: /joint_states of the two rotating arms.
# Every key is listed with its default.
motion:
  mode: rotating               # rotating (phi0 + omega t) | fixed (fixed_angle_rad) | encoder
  omega_rad_s: 0.48            # one turn in 13 s (paper)
  phi0_rad: 0.0
  fixed_angle_rad: 2.3185589614  # acos(-0.17/0.25): lower antennas at 0.94 m, upper at 1.45 m
  lower_phase_offset_rad: 0.0  # the arms turn synchronously
publish_rate_hz: 50.0          # joint_states rate; tf interpolates between them
encoder_topic: ""              # encoder mode: sensor_msgs/JointState with the arm joints (or one angle)
encoder_timeout_s: 0.5         # encoder mode: stop publishing (and report) after this silence
