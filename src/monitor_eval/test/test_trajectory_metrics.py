"""ATE / RPE on hand-made cases, and the TUM reference values on the shared data."""
import json
import math
import os
import unittest

import numpy as np

from eval_test_utils import TempDirTest, data_dir, tum_text
from monitor_eval import io_utils
from monitor_eval import trajectory_metrics as tm


def rotation(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def quaternion_z(yaw):
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def kabsch(model, data):
    """Independent check: SVD solution of the same least-squares problem."""
    mm, md = model.mean(axis=0), data.mean(axis=0)
    u, _, vt = np.linalg.svd((data - md).T @ (model - mm))
    s = np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt))])
    r = u @ s @ vt
    return r, md - r @ mm


def traj(stamps, positions, quaternions=None):
    n = len(stamps)
    q = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)) if quaternions is None else np.array(quaternions)
    return io_utils.TumTrajectory(stamps, positions, q)


class HornTest(unittest.TestCase):
    def test_recovers_known_motion(self):
        rng = np.random.default_rng(7)
        model = rng.uniform(-2, 2, size=(50, 3))
        r_true = rotation([0.3, -1.0, 0.5], 2.1)
        t_true = np.array([1.5, -0.7, 3.2])
        data = model @ r_true.T + t_true
        r, t = tm.horn_alignment(model, data)
        np.testing.assert_allclose(r, r_true, atol=1e-10)
        np.testing.assert_allclose(t, t_true, atol=1e-10)
        self.assertAlmostEqual(np.linalg.det(r), 1.0, places=12)

    def test_rotation_by_pi_and_minimal_set(self):
        model = np.array([[0.0, 0, 0], [1, 0, 0], [0, 2, 0]])
        r_true = rotation([0, 0, 1], math.pi)
        r, t = tm.horn_alignment(model, model @ r_true.T + [0, 0, 1])
        np.testing.assert_allclose(r, r_true, atol=1e-10)
        np.testing.assert_allclose(t, [0, 0, 1], atol=1e-10)

    def test_matches_svd_solution_with_noise(self):
        rng = np.random.default_rng(11)
        model = rng.uniform(-1, 1, size=(30, 3))
        data = model @ rotation([1, 2, 3], 0.8).T + [0.1, 0.2, 0.3] + rng.normal(0, 0.05, (30, 3))
        r, t = tm.horn_alignment(model, data)
        r_svd, t_svd = kabsch(model, data)
        np.testing.assert_allclose(r, r_svd, atol=1e-9)
        np.testing.assert_allclose(t, t_svd, atol=1e-9)

    def test_needs_three_points(self):
        with self.assertRaises(ValueError):
            tm.horn_alignment(np.zeros((2, 3)), np.zeros((2, 3)))


class AssociateTest(unittest.TestCase):
    def test_greedy_one_to_one(self):
        a = [0.00, 0.01, 0.02, 0.10]
        b = [0.004, 0.012, 0.5]
        # 0.012 is closest to 0.01 (0.002); 0.004 then takes 0.00 (0.004); 0.5 has no partner.
        self.assertEqual(tm.associate(a, b, 0.0, 0.02), [(0, 0), (1, 1)])

    def test_max_difference_is_strict_and_offset_applies(self):
        self.assertEqual(tm.associate([1.0], [1.02], 0.0, 0.02), [])
        self.assertEqual(tm.associate([1.0], [0.5], 0.5, 0.02), [(0, 0)])

    def test_each_pose_used_once(self):
        m = tm.associate([0.0, 0.001, 0.002], [0.001], 0.0, 0.02)
        self.assertEqual(m, [(1, 0)])

    def test_closest_index(self):
        v = [0.0, 1.0, 2.0]
        self.assertEqual(tm.closest_index(v, -5), 0)
        self.assertEqual(tm.closest_index(v, 1.4), 1)
        self.assertEqual(tm.closest_index(v, 1.6), 2)
        self.assertEqual(tm.closest_index(v, 9), 2)


class AteTest(unittest.TestCase):
    def square(self):
        stamps = np.arange(0, 8, 0.1)
        s = stamps / 2.0
        positions = np.stack([np.cos(s), np.sin(2 * s), 0.1 * s], axis=1)
        return stamps, positions

    def test_rigidly_moved_estimate_has_zero_error(self):
        stamps, p = self.square()
        r = rotation([0.2, 0.1, 1.0], 1.0)
        est = traj(stamps + 0.005, p @ r.T + [5, -3, 1])
        ate = tm.compute_ate(traj(stamps, p), est)
        self.assertEqual(ate['pairs'], len(stamps))
        self.assertLess(ate['rmse'], 1e-9)
        np.testing.assert_allclose(ate['rotation'], r.T, atol=1e-9)

    def test_statistics_of_known_errors(self):
        # Every position of a planar path is visited twice, once with +e and once with -e along
        # z: for any rigid motion the pair costs 2 |R p + t - p|^2 + 2 e^2, so the identity is the
        # best alignment and every error is exactly e.
        base = np.arange(0, 4, 0.2)
        p_once = np.stack([np.cos(base), np.sin(base), np.zeros_like(base)], axis=1)
        p = np.repeat(p_once, 2, axis=0)
        stamps = np.arange(len(p)) * 0.1
        e = 0.03
        offsets = np.zeros_like(p)
        offsets[:, 2] = e * np.where(np.arange(len(p)) % 2 == 0, 1.0, -1.0)
        ate = tm.compute_ate(traj(stamps, p), traj(stamps, p + offsets))
        self.assertEqual(ate['pairs'], len(p))
        self.assertAlmostEqual(ate['rmse'], e, places=9)
        self.assertAlmostEqual(ate['mean'], e, places=9)
        self.assertAlmostEqual(ate['max'], e, places=9)
        self.assertAlmostEqual(ate['std'], 0.0, places=9)

    def test_unassociated_poses_are_ignored(self):
        stamps, p = self.square()
        est = traj(np.concatenate([stamps, [100.0]]), np.vstack([p, [[9, 9, 9]]]))
        ate = tm.compute_ate(traj(stamps, p), est)
        self.assertEqual(ate['pairs'], len(stamps))
        self.assertLess(ate['rmse'], 1e-9)

    def test_too_few_pairs(self):
        stamps, p = self.square()
        with self.assertRaises(ValueError):
            tm.compute_ate(traj(stamps, p), traj(stamps + 50, p))


class RpeTest(unittest.TestCase):
    def test_scaled_translation(self):
        stamps = np.round(np.arange(0, 2.05, 0.1), 6)
        gt = traj(stamps, np.stack([stamps, 0 * stamps, 0 * stamps], axis=1))
        est = traj(stamps, np.stack([1.1 * stamps, 0 * stamps, 0 * stamps], axis=1))
        rpe = tm.compute_rpe(gt, est, 1.0)
        # i = 0..9 pair with j = i + 10; later i reach the last pose and are dropped.
        self.assertEqual(rpe['translation']['pairs'], 10)
        np.testing.assert_allclose(rpe['trans_errors'], 0.1, atol=1e-9)
        np.testing.assert_allclose(rpe['rot_errors_deg'], 0.0, atol=1e-6)

    def test_rotation_drift(self):
        stamps = np.round(np.arange(0, 3.05, 0.1), 6)
        zeros = np.zeros((len(stamps), 3))
        gt = traj(stamps, zeros)
        est = traj(stamps, zeros, [quaternion_z(0.1 * t) for t in stamps])
        rpe = tm.compute_rpe(gt, est, 1.0)
        self.assertEqual(rpe['rotation_deg']['pairs'], 20)
        self.assertAlmostEqual(rpe['rotation_deg']['rmse'], math.degrees(0.1), places=6)
        self.assertLess(rpe['translation']['max'], 1e-12)

    def test_translation_error_uses_backward_motion(self):
        # Estimate turns by 90 deg while moving 1 m, the ground truth moves 1 m straight: with the
        # backward motions D = T_j^-1 T_i the translation error is |R_est_j^-1 ...| = sqrt(2).
        stamps = np.array([0.0, 1.0, 2.0])
        p = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
        gt = traj(stamps, p)
        q_est = [quaternion_z(0), quaternion_z(math.pi / 2), quaternion_z(math.pi / 2)]
        est = traj(stamps, p, q_est)
        rpe = tm.compute_rpe(gt, est, 1.0)
        self.assertEqual(rpe['translation']['pairs'], 1)
        self.assertAlmostEqual(rpe['trans_errors'][0], math.sqrt(2), places=9)
        self.assertAlmostEqual(rpe['rot_errors_deg'][0], 90.0, places=6)

    def test_poses_far_from_ground_truth_are_skipped(self):
        # Ground truth every 0.05 s up to 1.40 s: a pose is matched within 2 x 0.05 s. Estimates at
        # 0.025 + 0.1 k: j = 1.025..1.425 s match (0.025 s away), 1.525 s does not (0.125 s).
        gt_stamps = np.round(np.arange(0, 1.43, 0.05), 6)
        est_stamps = np.round(0.025 + np.arange(0, 31) * 0.1, 6)
        gt = traj(gt_stamps, np.zeros((len(gt_stamps), 3)))
        est = traj(est_stamps, np.zeros((len(est_stamps), 3)))
        rpe = tm.compute_rpe(gt, est, 1.0)
        self.assertEqual(rpe['translation']['pairs'], 5)
        np.testing.assert_allclose(rpe['stamps_est_0'], [0.025, 0.125, 0.225, 0.325, 0.425])


class TumReferenceTest(TempDirTest):
    """The TUM tools' figures on fr1/xyz (shared/data/README.md), to 1e-4 m (and 1e-4 deg)."""

    def setUp(self):
        super().setUp()
        folder = os.path.join(data_dir(), 'tum_trajectories')
        self.gt_path = os.path.join(folder, 'freiburg1_xyz-groundtruth.txt')
        self.est_path = os.path.join(folder, 'freiburg1_xyz-rgbdslam.txt')
        if not (os.path.isfile(self.gt_path) and os.path.isfile(self.est_path)):
            self.skipTest('TUM trajectories not found in %s (set MONITOR_DATA)' % folder)
        self.gt = io_utils.load_tum(self.gt_path)
        self.est = io_utils.load_tum(self.est_path)

    def test_ate(self):
        ate = tm.compute_ate(self.gt, self.est)
        self.assertEqual(ate['pairs'], 786)
        self.assertAlmostEqual(ate['rmse'], 0.013473, delta=1e-4)
        self.assertAlmostEqual(ate['mean'], 0.012029, delta=1e-4)
        self.assertAlmostEqual(ate['median'], 0.011176, delta=1e-4)
        self.assertAlmostEqual(ate['max'], 0.034727, delta=1e-4)

    def test_rpe(self):
        rpe = tm.compute_rpe(self.gt, self.est, 1.0)
        self.assertEqual(rpe['translation']['pairs'], 753)
        self.assertAlmostEqual(rpe['translation']['rmse'], 0.021217, delta=1e-4)
        self.assertAlmostEqual(rpe['rotation_deg']['rmse'], 0.934480, delta=1e-4)

    def test_command_line(self):
        plot = os.path.join(self.dir, 'ate.png')
        status, out, err = self.run_cli('ate', '--gt', self.gt_path, '--est', self.est_path,
                                        '--plot', plot)
        self.assertEqual(status, 0, err)
        self.assertIn('786 pairs, rmse 0.013473 m', out)
        self.assertEqual(len(out.strip().splitlines()), 1)
        self.assertGreater(os.path.getsize(plot), 1000)
        status, out, err = self.run_cli('rpe', '--gt', self.gt_path, '--est', self.est_path)
        self.assertEqual(status, 0, err)
        self.assertIn('753 pairs, translation rmse 0.021217 m', out)
        self.assertIn('rotation rmse 0.934480 deg', out)


class CommandLineTest(TempDirTest):
    def test_plots_and_json(self):
        stamps = np.round(np.arange(0, 3.05, 0.1), 6)
        p = np.stack([stamps, np.sin(stamps), 0 * stamps], axis=1)
        gt = self.write('gt.txt', tum_text(stamps, p))
        est = self.write('est.txt', tum_text(stamps, p * 1.05))
        for command in ('ate', 'rpe'):
            png = os.path.join(self.dir, command + '.png')
            js = os.path.join(self.dir, command + '.json')
            status, out, err = self.run_cli(command, '--gt', gt, '--est', est, '--plot', png,
                                            '--json', js)
            self.assertEqual(status, 0, err)
            self.assertTrue(out.startswith('monitor_eval %s: ' % command), out)
            with open(png, 'rb') as f:
                self.assertEqual(f.read(8), b'\x89PNG\r\n\x1a\n')
            with open(js) as f:
                data = json.load(f)
            if command == 'ate':
                self.assertEqual(data['pairs'], len(stamps))
                self.assertEqual(len(data['rotation']), 3)
                self.assertGreater(data['rmse'], 0.0)
            else:
                self.assertEqual(data['delta_s'], 1.0)
                self.assertEqual(data['translation']['pairs'], 20)
                self.assertGreater(data['translation']['rmse'], 0.0)
        self.assertEqual([n for n in os.listdir(self.dir) if n.startswith('.')], [])


class TumRoundTripTest(TempDirTest):
    def test_written_file_loads(self):
        path = self.write('t.txt', tum_text([0.0, 1.0], [[1, 2, 3], [4, 5, 6]],
                                            [quaternion_z(0.3), quaternion_z(0.4)]))
        t = io_utils.load_tum(path)
        self.assertEqual(len(t), 2)
        np.testing.assert_allclose(t.matrices()[1][:3, :3], rotation([0, 0, 1], 0.4), atol=1e-9)


if __name__ == '__main__':
    unittest.main()
