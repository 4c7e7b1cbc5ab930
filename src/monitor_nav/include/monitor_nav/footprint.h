// Rectangular footprint of the base in base_link (x forward, y left). The rotating arms stay inside
// the base width, so the base rectangle (plus a padding) is the whole footprint seen from above.
// Immutable; thread-safe.
#ifndef MONITOR_NAV_FOOTPRINT_H_
#define MONITOR_NAV_FOOTPRINT_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor_common/options.h"

namespace monitor_nav {

struct FootprintOptions {
  double length_m = 0.62;          // outer length of the base along x [m], > 0
  double width_m = 0.58;           // outer width of the base along y (W_R) [m], > 0
  double center_offset_x_m = 0.0;  // x of the rectangle centre in base_link [m]
  double padding_m = 0.02;         // added on every side [m], >= 0

  template <class V>
  void Visit(V& v) {
    v("length_m", length_m);
    v("width_m", width_m);
    v("center_offset_x_m", center_offset_x_m);
    v("padding_m", padding_m);
  }
  std::string Validate() const;
};

class Footprint {
 public:
  explicit Footprint(const FootprintOptions& options = FootprintOptions());

  // Signed distance [m] from a point in base_link to the padded rectangle: > 0 outside, 0 on the
  // boundary, < 0 inside (minus the distance to the nearest edge).
  double SignedDistance(const Eigen::Vector2d& p_base) const;
  // Corners in base_link, counter-clockwise from front-left.
  std::vector<Eigen::Vector2d> Corners() const;
  // Points on the boundary, at most `spacing_m` apart, in base_link.
  std::vector<Eigen::Vector2d> Perimeter(double spacing_m) const;

  // Distance from the base_link origin to the nearest edge, and to the farthest corner [m].
  double inscribed_radius_m() const { return inscribed_radius_m_; }
  double circumscribed_radius_m() const { return circumscribed_radius_m_; }
  double half_length_m() const { return half_length_m_; }
  double half_width_m() const { return half_width_m_; }
  double center_x_m() const { return center_x_m_; }

 private:
  double half_length_m_, half_width_m_, center_x_m_;
  double inscribed_radius_m_ = 0.0, circumscribed_radius_m_ = 0.0;
};

}  // namespace monitor_nav

#endif  // MONITOR_NAV_FOOTPRINT_H_
