#include "monitor_amcl/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace monitor_amcl {
namespace {

// 1D squared distance transform (lower envelope of parabolas rooted at the finite entries of f).
void Edt1d(const double* f, int n, double* d, int* v, double* z) {
  const double inf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -inf;
      z[1] = inf;
      continue;
    }
    double s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    while (s <= z[k]) {  // z[0] = -inf ends the loop
      --k;
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  if (k < 0) {
    std::fill(d, d + n, inf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<float> DistanceMap(const monitor_map::OccupancyGrid& grid, int occupied_min,
                               double max_dist_m) {
  const int w = grid.width, h = grid.height;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> sq(static_cast<size_t>(w) * h, inf);
  for (size_t i = 0; i < sq.size(); ++i) {
    if (grid.data[i] >= occupied_min) sq[i] = 0.0;
  }
  const int n = std::max(w, h);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < w; ++x) {  // columns
    for (int y = 0; y < h; ++y) f[y] = sq[static_cast<size_t>(y) * w + x];
    Edt1d(f.data(), h, d.data(), v.data(), z.data());
    for (int y = 0; y < h; ++y) sq[static_cast<size_t>(y) * w + x] = d[y];
  }
  for (int y = 0; y < h; ++y) {  // rows
    double* row = &sq[static_cast<size_t>(y) * w];
    std::copy(row, row + w, f.begin());
    Edt1d(f.data(), w, d.data(), v.data(), z.data());
    std::copy(d.begin(), d.begin() + w, row);
  }
  std::vector<float> out(sq.size());
  for (size_t i = 0; i < sq.size(); ++i) {
    out[i] = static_cast<float>(std::isfinite(sq[i])
                                    ? std::min(max_dist_m, std::sqrt(sq[i]) * grid.resolution_m)
                                    : max_dist_m);
  }
  return out;
}

}  // namespace monitor_amcl
