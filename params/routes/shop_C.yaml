# Inventory route of params/scenarios/shop_C.yaml: the eastbound leg along the north shelving (face
# at y = 4.6 m, on the left), the westbound leg along the clothing rack (face at y = 2.2 m, on the
# right). standoff_m: base_link origin to the face [m].
frame_id: map
speed_m_s: 0.10
rounds: 3
closed: true
lateral_tolerance_m: 0.05
waypoints:
  - {x_m: 2.0, y_m: 4.0, shelf_side: left, standoff_m: 0.60}
  - {x_m: 7.0, y_m: 4.0}
  - {x_m: 7.0, y_m: 1.6, shelf_side: right, standoff_m: 0.60}
  - {x_m: 2.0, y_m: 1.6}
