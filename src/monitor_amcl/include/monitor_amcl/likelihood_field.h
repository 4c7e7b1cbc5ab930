// Distance map of a grid (exact Euclidean distance transform, Felzenszwalb-Huttenlocher) to the
// nearest occupied cell centre, clamped at a cut-off, and the per-cell beam score tables the
// sensor models look up (one float per cell, so a beam costs one lookup).
#ifndef MONITOR_AMCL_LIKELIHOOD_FIELD_H_
#define MONITOR_AMCL_LIKELIHOOD_FIELD_H_

#include <vector>

#include "monitor_map/occupancy_grid.h"

namespace monitor_amcl {

// Distance [m] from each cell centre to the nearest cell with value >= occupied_min, at most
// max_dist_m (also when the grid has no occupied cell). Row-major like the grid.
std::vector<float> DistanceMap(const monitor_map::OccupancyGrid& grid, int occupied_min,
                               double max_dist_m);

}  // namespace monitor_amcl

#endif  // MONITOR_AMCL_LIKELIHOOD_FIELD_H_
