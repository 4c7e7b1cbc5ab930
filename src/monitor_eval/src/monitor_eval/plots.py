"""PNG plots (matplotlib, Agg backend: no display needed). Every function writes atomically."""
import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
import numpy as np  # noqa: E402

from .io_utils import save_figure_atomically  # noqa: E402

_COLORS = ('tab:blue', 'tab:orange', 'tab:green', 'tab:red')


def _save(fig, path):
    fig.tight_layout()
    try:
        save_figure_atomically(fig, path)
    finally:
        plt.close(fig)


def plot_ate(ate, path, title='ATE'):
    """Top view (x-y) of the ground truth and the aligned estimate, with the error of each pair,
    and the error over time."""
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.5))
    g = ate['positions_gt']
    e = ate['positions_est_aligned']
    step = max(1, len(g) // 1000)  # at most ~1000 error segments
    segments = np.stack([g[::step, :2], e[::step, :2]], axis=1)
    ax0.add_collection(LineCollection(segments, colors='tab:red', linewidths=0.5, alpha=0.5))
    ax0.plot(g[:, 0], g[:, 1], '-', color='black', lw=1.2, label='ground truth')
    ax0.plot(e[:, 0], e[:, 1], '-', color='tab:blue', lw=1.2, label='estimate (aligned)')
    ax0.set_xlabel('x [m]')
    ax0.set_ylabel('y [m]')
    ax0.axis('equal')
    ax0.legend(loc='best')
    ax0.set_title('%s: RMSE %.4f m over %d pairs' % (title, ate['rmse'], ate['pairs']))
    t = ate['stamps_gt'] - ate['stamps_gt'][0]
    ax1.plot(t, ate['errors'], color='tab:red', lw=1)
    ax1.set_xlabel('time [s]')
    ax1.set_ylabel('translational error [m]')
    ax1.grid(alpha=0.3)
    _save(fig, path)


def plot_rpe(rpe, path, title='RPE'):
    """Translational and rotational relative errors over time."""
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    t = rpe['stamps_est_0'] - rpe['stamps_est_0'][0]
    ax0.plot(t, rpe['trans_errors'], color='tab:blue', lw=1)
    ax0.set_ylabel('translation [m]')
    ax0.grid(alpha=0.3)
    ax0.set_title('%s over %.3g s: RMSE %.4f m / %.3f deg over %d pairs' %
                  (title, rpe['delta_s'], rpe['translation']['rmse'], rpe['rotation_deg']['rmse'],
                   rpe['translation']['pairs']))
    ax1.plot(t, rpe['rot_errors_deg'], color='tab:orange', lw=1)
    ax1.set_ylabel('rotation [deg]')
    ax1.set_xlabel('time [s]')
    ax1.grid(alpha=0.3)
    _save(fig, path)


def plot_tag_cdf(runs, path, threshold_m=0.40):
    """CDF of the 3D tag error (paper Fig. 14). runs: [(label, compute_tag_errors result)]."""
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for k, (label, res) in enumerate(runs):
        d = np.sort([r['error_3d'] for r in res['rows']])
        if len(d) == 0:
            continue
        y = np.arange(1, len(d) + 1) / len(d)
        ax.step(np.concatenate([[0.0], d]), np.concatenate([[0.0], y]), where='post',
                color=_COLORS[k % len(_COLORS)], label='%s (%d tags)' % (label, len(d)))
    ax.axvline(threshold_m, color='gray', ls='--', lw=1, label='%.0f cm' % (threshold_m * 100))
    ax.set_xlabel('3D localization error [m]')
    ax.set_ylabel('share of tags')
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(loc='lower right')
    ax.set_title('CDF of the 3D tag error')
    _save(fig, path)


def plot_tag_boxplot(runs, path):
    """Boxplot of the 3D error per tag class (paper Fig. 12), one box per run within a class."""
    classes = sorted({r['class'] for _, res in runs for r in res['rows']})
    fig, ax = plt.subplots(figsize=(max(5.0, 1.6 * len(classes) * len(runs) + 2), 4.5))
    width = 0.8 / max(1, len(runs))
    handles = []
    for k, (label, res) in enumerate(runs):
        data, positions = [], []
        for c_index, c in enumerate(classes):
            values = [r['error_3d'] for r in res['rows'] if r['class'] == c]
            if values:
                data.append(values)
                positions.append(c_index + (k - (len(runs) - 1) / 2.0) * width)
        if not data:
            continue
        bp = ax.boxplot(data, positions=positions, widths=width * 0.9, patch_artist=True,
                        manage_ticks=False, medianprops={'color': 'black'})
        color = _COLORS[k % len(_COLORS)]
        for box in bp['boxes']:
            box.set_facecolor(color)
            box.set_alpha(0.6)
        handles.append((bp['boxes'][0], label))
    ax.set_xticks(range(len(classes)))
    ax.set_xticklabels(classes)
    ax.set_xlim(-0.6, len(classes) - 0.4)
    ax.set_ylabel('3D localization error [m]')
    ax.grid(axis='y', alpha=0.3)
    if handles:
        ax.legend([h for h, _ in handles], [lab for _, lab in handles], loc='upper right')
    ax.set_title('3D tag error per class')
    _save(fig, path)


def plot_tag_histograms(runs, path, bins=20):
    """Histograms of the signed error along x, y and z (paper Fig. 13)."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    all_errors = np.array([r['error'] for _, res in runs for r in res['rows']]).reshape(-1, 3)
    for axis, ax in enumerate(axes):
        if len(all_errors):
            lim = max(1e-3, float(np.max(np.abs(all_errors[:, axis]))))
            edges = np.linspace(-lim, lim, bins + 1)
        else:
            edges = bins
        for k, (label, res) in enumerate(runs):
            e = np.array([r['error'][axis] for r in res['rows']])
            if len(e):
                ax.hist(e, bins=edges, alpha=0.55, color=_COLORS[k % len(_COLORS)], label=label)
        ax.set_xlabel('error along %s [m]' % 'xyz'[axis])
        ax.set_ylabel('tags')
        ax.grid(alpha=0.3)
    axes[0].legend(loc='upper left')
    fig.suptitle('Per-axis tag error (estimate - truth)')
    _save(fig, path)
