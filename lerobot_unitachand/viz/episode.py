"""One paired episode over time: both UV maps, the human keypoints and the robot hand, plus load traces."""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

# OpenPose bones: wrist to each finger base, then along each finger
BONES = [(0, 1), (1, 2), (2, 3), (3, 4)] + [(0, 5 + 4 * f) for f in range(4)] + [
    (b + k, b + k + 1) for b in (5, 9, 13, 17) for k in range(3)]


def _skeleton(ax, keypoints: np.ndarray, color: str) -> None:
    """Side view (distal y to the right, palmar z up): flexion is what changes during a grasp."""
    for a, b in BONES:
        ax.plot(*keypoints[[a, b]][:, [1, 2]].T, color=color, lw=1.2)
    ax.scatter(keypoints[:, 1], keypoints[:, 2], s=4, color=color)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def save_episode_figure(path: Path, frames: dict, projector, columns: int = 8, resolution: int = 96, title: str = "") -> Path:
    """``frames``: one episode's arrays (paired schema keys); draws ``columns`` evenly spaced frames."""
    n = len(frames["action"])
    picks = np.linspace(0, n - 1, min(columns, n)).round().astype(int)
    glove_maps = projector.map("glove", frames["observation.glove.raw"][picks], resolution)
    robot_maps = projector.map("inspire", frames["observation.inspire.raw"][picks], resolution)
    human_kp = frames["observation.glove.keypoints"][picks].reshape(-1, 21, 3)
    robot_kp = projector.robot.keypoints(frames["observation.inspire.joints"][picks].astype(np.float64))
    fig = plt.figure(figsize=(2.0 * len(picks), 10.5))
    grid = fig.add_gridspec(5, len(picks), height_ratios=[1, 1, 1, 1, 1.2])
    for c, t in enumerate(picks):
        for r, (image, label) in enumerate(((glove_maps[c], "glove UV"), (robot_maps[c], "Inspire UV"))):
            ax = fig.add_subplot(grid[r, c])
            ax.imshow(image[:, : resolution // 2], cmap="inferno", vmin=0, vmax=1)  # palmar half of the atlas
            ax.set_xticks([])
            ax.set_yticks([])
            if c == 0:
                ax.set_ylabel(label, fontsize=8)
            if r == 0:
                ax.set_title(f"t = {t / 40:.2f} s", fontsize=8)
        ax = fig.add_subplot(grid[2, c])
        _skeleton(ax, human_kp[c], "tab:blue")
        if c == 0:
            ax.set_ylabel("human keypoints (side)", fontsize=8)
        ax = fig.add_subplot(grid[3, c])
        _skeleton(ax, robot_kp[c], "tab:red")
        if c == 0:
            ax.set_ylabel("Inspire FK (side)", fontsize=8)
    ax = fig.add_subplot(grid[4, :])
    time = np.arange(n) / 40
    glove_load = projector.normalize("glove", frames["observation.glove.raw"]).sum(1)
    robot_load = projector.normalize("inspire", frames["observation.inspire.raw"]).sum(1)
    ax.plot(time, glove_load / max(glove_load.max(), 1e-9), label="glove (sum, normalised)")
    ax.plot(time, robot_load / max(robot_load.max(), 1e-9), label="Inspire (sum, normalised)")
    joints = frames["observation.inspire.joints"]
    ax.plot(time, joints[:, 3] / max(projector.robot.q_limits[3, 1], 1e-9), "--", label="Inspire index joint (fraction)")
    if "observation.trajectory" in frames:
        changes = np.flatnonzero(np.diff(frames["observation.trajectory"].reshape(-1))) + 1
        for k in changes:
            ax.axvline(k / 40, color="grey", lw=0.5)
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
