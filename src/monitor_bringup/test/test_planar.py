"""Planar pose algebra, the map->odom composition and the CARMEN conversion."""
import math
import os
import tempfile
import unittest

import numpy as np

from monitor_bringup import planar
from monitor_bringup.localization import compose_localization
from monitor_bringup.sim_carmen import convert, read_scans
from monitor_eval.io_utils import InputError, load_tum


def write(path, text):
    with open(path, 'w') as f:
        f.write(text)


class PlanarTest(unittest.TestCase):
    def test_compose_inverse(self):
        a = np.array([[1.0, 2.0, 0.5]])
        b = np.array([[0.3, -0.2, 2.9]])
        ab = planar.compose(a, b)
        back = planar.compose(planar.inverse(a), ab)
        np.testing.assert_allclose(back, b, atol=1e-12)
        # Hand computed: a = (0, 0, 90 deg), b = (1, 0, 0) -> (0, 1, 90 deg).
        np.testing.assert_allclose(planar.compose([[0, 0, math.pi / 2]], [[1, 0, 0]]),
                                   [[0, 1, math.pi / 2]], atol=1e-12)

    def test_interpolate_yaw_across_pi(self):
        poses = np.array([[0, 0, math.pi - 0.1], [1, 0, -math.pi + 0.1]])
        mid = planar.interpolate([0.0, 1.0], poses, [0.5])[0]
        self.assertAlmostEqual(mid[0], 0.5)
        self.assertAlmostEqual(abs(mid[2]), math.pi, places=9)

    def test_tum_round_trip(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, 't.txt')
            poses = np.array([[1, 2, 0.3], [2, 3, -2.0]])
            planar.write_tum(path, [0.0, 1.0], poses)
            back = planar.planar_poses(load_tum(path))
            np.testing.assert_allclose(back, poses, atol=1e-6)


class ComposeTest(unittest.TestCase):
    def test_recovers_map_trajectory_from_drifting_odometry(self):
        # Truth: a straight line in the map. Odometry: the same motion seen from an odom frame that is
        # offset (1, -1, 30 deg) from the map. The localizer sees the truth at 1 Hz.
        t = np.arange(0, 10.0, 0.02)
        truth = np.column_stack([0.1 * t, np.zeros_like(t), np.zeros_like(t)])
        T_odom_map = planar.inverse(np.array([[1.0, -1.0, math.radians(30)]]))
        odom = planar.compose(np.repeat(T_odom_map, len(t), axis=0), truth)
        with tempfile.TemporaryDirectory() as d:
            planar.write_tum(os.path.join(d, 'odom.txt'), t, odom)
            planar.write_tum(os.path.join(d, 'loc.txt'), t[::50], truth[::50])
            n = compose_localization(os.path.join(d, 'loc.txt'), os.path.join(d, 'odom.txt'),
                                     os.path.join(d, 'out.txt'))
            out = planar.planar_poses(load_tum(os.path.join(d, 'out.txt')))
        self.assertGreater(n, 400)
        np.testing.assert_allclose(out[:, :2], truth[:n, :2], atol=1e-5)

    def test_rejects_decreasing_times(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, 'bad.txt')
            write(bad, '1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n')
            good = os.path.join(d, 'good.txt')
            write(good, '0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n')
            with self.assertRaises(InputError):
                compose_localization(bad, good, os.path.join(d, 'o.txt'))


class SimCarmenTest(unittest.TestCase):
    def test_converts_scans_with_no_returns_at_max_range(self):
        with tempfile.TemporaryDirectory() as d:
            scans = os.path.join(d, 'scans.csv')
            write(scans, 't,angle_min_rad,angle_increment_rad,ranges_m\n'
                  '0.5,-3.14159,0.5,1.0 inf 2.5 20.0\n')
            odom = os.path.join(d, 'odom.txt')
            planar.write_tum(odom, [0.0, 1.0], np.array([[0, 0, 0], [1, 0, 0]]))
            out = os.path.join(d, 'log')
            self.assertEqual(convert(scans, odom, out, (0.2, 0, 0), 16.0), 1)
            with open(out) as f:
                line = [l for l in f if l.startswith('ROBOTLASER1')][0].split()
        self.assertEqual(line[8], '4')
        self.assertEqual(line[9:13], ['1.000', '16.000', '2.500', '16.000'])
        # laser pose = robot (0.5, 0, 0) + offset 0.2; robot pose = interpolated odometry.
        self.assertAlmostEqual(float(line[14]), 0.7)
        self.assertAlmostEqual(float(line[17]), 0.5)

    def test_malformed_scan_names_file_and_line(self):
        with tempfile.TemporaryDirectory() as d:
            scans = os.path.join(d, 'scans.csv')
            write(scans, 't,angle_min_rad,angle_increment_rad,ranges_m\n0,0,0.1,1 2\n1,x,0.1,1\n')
            with self.assertRaisesRegex(InputError, r'scans\.csv:3: not a number'):
                read_scans(scans)


if __name__ == '__main__':
    unittest.main()
