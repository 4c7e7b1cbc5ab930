# Setup C of the paper: target tags with measured ground truth for the localization accuracy:
# 30 vertical tags on the north shelving 43 cm apart (rows of 11 at 0.90, 1.33, 1.76 m), plus 30
# tags on clothes on the middle rack (both faces). The robot loops between the shelving and the rack.
# The 60 tags are GENERATED deterministically from `seed` by `tag_groups` (see docs/simulator.md).
name: shop_C
seed: 3
room:
  size_m: [9.0, 5.0]
  height_m: 3.0
shelves:
  - {name: north_1, center_m: [4.5, 4.8], size_m: [4.4, 0.4, 2.0]}
  - {name: south_1, center_m: [4.5, 0.2], size_m: [6.0, 0.4, 2.0]}
racks:
  - {name: rack_1, center_m: [4.5, 2.5], size_m: [3.0, 0.6, 1.7], rail_height_m: 1.7}
tag_groups:
  - {object: north_1, count: 30, face: right, height_m: [0.90, 1.76], inset_m: [0.0, 0.0],
     spacing_m: 0.43, orientation: vertical, target: true, epc_prefix: "E2801C01"}
  - {object: rack_1, count: 30, face: both, height_m: [1.00, 1.40], inset_m: [0.0, 0.10],
     spacing_m: 0.20, orientation: vertical, target: true, epc_prefix: "E2801C02"}
route:
  waypoints_m: [[2.0, 4.0], [7.0, 4.0], [7.0, 1.6], [2.0, 1.6]]
  rounds: 3
  speed_m_s: 0.10
  antennas: rotating
