"""Animations: the arm moving along its planned path among the balls, end path traced.

Headless (Agg) with Matplotlib's animation writers: Pillow for ``.gif``, ffmpeg for
``.mp4`` (which needs an ``ffmpeg`` on PATH).  The file is written to a temporary name in
the same folder and renamed, so it is either complete or absent.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ReproError
from .kinematics import arm_points


def animate(
    result: Mapping[str, Any], out: Path, fps: int = 12, max_frames: int = 60, dpi: int = 80
) -> Path:
    """Write an animation of ``result`` (a result JSON with ``scenario_data``) to ``out``."""
    from matplotlib import animation

    from .figures import _plt, _sphere

    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ReproError(f"{out}: the animation file must end in .gif or .mp4")
    if suffix == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise ReproError(f"{out}: .mp4 needs ffmpeg on PATH; install it or write a .gif")
    plt = _plt()
    joints = np.asarray(result["joints"])
    ends = np.asarray(result["end_points"])
    sd = result["scenario_data"]
    frames = np.unique(np.linspace(0, len(joints) - 1, min(max_frames, len(joints))).round()
                       .astype(int))  # fmt: skip
    fig = plt.figure(figsize=(5.6, 5.0))
    ax = fig.add_subplot(projection="3d")
    for ball in sd["balls"]:
        _sphere(ax, ball["center"], ball["radius"])
    ax.scatter(*sd["goal"], color="#d62728", s=90, marker="*", depthshade=False, label="goal")
    ax.scatter(*ends[0], color="#2ca02c", s=30, depthshade=False, label="start")
    (arm,) = ax.plot([], [], [], "-o", color="0.15", lw=5, ms=4)
    (trail,) = ax.plot([], [], [], "-", color="#d62728", lw=1.5, label="end path")
    lim = np.array([[-0.3, 0.9], [-0.7, 0.6], [-0.7, 0.9]])
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    ax.set_zlim(*lim[2])
    ax.set_box_aspect(lim[:, 1] - lim[:, 0])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(22, -58)
    ax.legend(loc="upper left", fontsize=7)
    title = ax.set_title("", fontsize=9)

    def draw(i: int):
        pts = arm_points(joints[i])
        arm.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        trail.set_data_3d(ends[: i + 1, 0], ends[: i + 1, 1], ends[: i + 1, 2])
        title.set_text(f"{sd['name']}, {result['planner']} planner: step {i}/{len(joints) - 1}")
        return arm, trail, title

    anim = animation.FuncAnimation(fig, draw, frames=list(frames), blit=False)
    writer = (
        animation.PillowWriter(fps=fps) if suffix == ".gif" else animation.FFMpegWriter(fps=fps)
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=out.parent, prefix=f".{out.stem}.", suffix=suffix)
    os.close(fd)
    try:
        anim.save(tmp, writer=writer, dpi=dpi)
        os.chmod(tmp, 0o644)
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        plt.close(fig)
    return out
