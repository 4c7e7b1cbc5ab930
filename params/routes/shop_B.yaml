# Inventory route of params/scenarios/shop_B.yaml: both long legs run along the clothing rack
# (faces at y = 2.2 m and y = 2.8 m), on the robot's left. standoff_m: base_link origin to the face.
frame_id: map
speed_m_s: 0.10
rounds: 3
closed: true
lateral_tolerance_m: 0.05
waypoints:
  - {x_m: 2.8, y_m: 1.7, shelf_side: left, standoff_m: 0.50}
  - {x_m: 6.2, y_m: 1.7}
  - {x_m: 6.2, y_m: 3.3, shelf_side: left, standoff_m: 0.50}
  - {x_m: 2.8, y_m: 3.3}
