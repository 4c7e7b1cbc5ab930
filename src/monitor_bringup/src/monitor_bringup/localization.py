"""Map-frame trajectory at odometry rate from a localizer and the odometry, as tf does live:
T_map_base(t) = T_map_odom(t) (+) T_odom_base(t), with T_map_odom sampled at each localizer update
(T_map_odom_k = T_map_base_k (+) inverse(T_odom_base(t_k))) and interpolated between updates
(held constant before the first and after the last)."""
import numpy as np

from monitor_eval.io_utils import load_tum
from monitor_bringup import planar


def compose_localization(localizer_path, odom_path, out_path):
    loc = load_tum(localizer_path)
    odom = load_tum(odom_path)
    planar.check_increasing(localizer_path, loc.stamps)
    planar.check_increasing(odom_path, odom.stamps)
    loc_poses = planar.planar_poses(loc)
    odom_poses = planar.planar_poses(odom)
    odom_at_loc = planar.interpolate(odom.stamps, odom_poses, loc.stamps)
    map_odom = planar.compose(loc_poses, planar.inverse(odom_at_loc))
    # Only odometry samples within the localizer's span: before its first update there is no map pose.
    keep = (odom.stamps >= loc.stamps[0]) & (odom.stamps <= loc.stamps[-1])
    t = odom.stamps[keep]
    correction = planar.interpolate(loc.stamps, map_odom, t)
    out = planar.compose(correction, odom_poses[keep])
    planar.write_tum(out_path, t, out, header='t tx ty tz qx qy qz qw  (base_link in map: localizer '
                     '%s + odometry %s)' % (localizer_path, odom_path))
    return len(t)
