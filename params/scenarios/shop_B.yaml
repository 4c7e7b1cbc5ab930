# Setup B of the paper: 210 tags on clothes hanging on a metal rack in the middle of the room, on
# both faces and at several depths among the garments (line of sight and not), 8 cm apart along the
# rail (< lambda/4 = 8.6 cm). The robot loops three times around the rack, keeping it on its left.
# The 210 tags are GENERATED deterministically from `seed` by `tag_groups` (see docs/simulator.md).
name: shop_B
seed: 2
room:
  size_m: [9.0, 5.0]
  height_m: 3.0
shelves:
  - {name: north_1, center_m: [4.5, 4.8], size_m: [6.0, 0.4, 2.0]}
  - {name: south_1, center_m: [4.5, 0.2], size_m: [6.0, 0.4, 2.0]}
racks:
  - {name: rack_1, center_m: [4.5, 2.5], size_m: [2.4, 0.6, 1.7], rail_height_m: 1.7}
tag_groups:
  - {object: rack_1, count: 210, face: both, height_m: [0.90, 1.50], inset_m: [0.0, 0.25],
     spacing_m: 0.08, orientation: vertical, epc_prefix: "E2801B01"}
route:
  waypoints_m: [[2.8, 1.7], [6.2, 1.7], [6.2, 3.3], [2.8, 3.3]]
  rounds: 3
  speed_m_s: 0.10
  antennas: rotating
