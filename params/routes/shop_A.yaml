# Inventory route of params/scenarios/shop_A.yaml (same waypoints as the scenario's route). The
# tagged items are on the north shelving only: the eastbound leg holds the standoff to its face
# (y = 4.6 m); the westbound leg (past the untagged clothing rack) is a plain return leg.
# standoff_m: base_link origin to the face [m]. Format:
# src/monitor_nav/include/monitor_nav/route.h and docs/navigation.md.
frame_id: map
speed_m_s: 0.10
rounds: 3
closed: true
lateral_tolerance_m: 0.05
waypoints:
  - {x_m: 2.2, y_m: 4.0, shelf_side: left, standoff_m: 0.60}
  - {x_m: 6.8, y_m: 4.0}
  - {x_m: 6.8, y_m: 3.2}
  - {x_m: 2.2, y_m: 3.2}
