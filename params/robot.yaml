# Geometry of the MONITOR robot (paper values: Motroni, D'Avella et al., IEEE J-RFID 2024, Sec. III).
# Loaded by generate_urdf (robot_description), the simulator and every core that needs the antenna
# poses. Every key is listed with its default; lengths in metres, angles in radians.
base_width_m: 0.58            # W_R
base_length_m: 0.62
base_height_m: 0.32           # top of the chassis above the floor
wheel_radius_m: 0.085
wheel_separation_m: 0.50
arm_radius_m: 0.25            # r_rot
antenna_dx_m: 0.16            # dx_a, along the robot x axis from the arm centre
arm_center_x_m: 0.0
upper_arm_center_z_m: 1.62    # upper antennas sweep 1.37..1.87 m
lower_arm_center_z_m: 1.11    # lower antennas sweep 0.86..1.36 m
antenna_half_separation_m: 0.03  # the two back-to-back antennas of an arm: +-0.03 m along y
mast_height_m: 1.95
camera:                       # D435 camera_link in base_link
  xyz: [0.30, 0.0, 0.45]
  rpy: [0.0, 0.0, 0.0]
t265:                         # T265 t265_link in base_link
  xyz: [0.30, 0.0, 0.52]
  rpy: [0.0, 0.0, 0.0]
laser:                        # YDLIDAR G2 laser_link in base_link
  xyz: [0.22, 0.0, 0.36]
  rpy: [0.0, 0.0, 0.0]
camera_color_offset_y_m: 0.015
