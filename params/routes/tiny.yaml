# Inventory route of params/scenarios/tiny.yaml: along the shelf (face at y = 2.55 m) eastbound and
# the rack (face at y = 0.85 m) westbound, both on the left. standoff_m: base_link origin to the face.
frame_id: map
speed_m_s: 0.10
rounds: 1
closed: true
lateral_tolerance_m: 0.05
waypoints:
  - {x_m: 1.0, y_m: 1.9, shelf_side: left, standoff_m: 0.65}
  - {x_m: 3.0, y_m: 1.9}
  - {x_m: 3.0, y_m: 1.5, shelf_side: left, standoff_m: 0.65}
  - {x_m: 1.0, y_m: 1.5}
