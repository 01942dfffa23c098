"""Animations: the arm moving along its planned path among the balls, end path traced.

Headless (Agg) with Matplotlib's animation writers: Pillow for ``.gif``, ffmpeg for
``.mp4`` (which needs an ``ffmpeg`` on PATH).  The writer renders into a temporary folder and
the file is then written atomically, so it is either complete or absent.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from ..atomic import write_bytes_atomic
from ..errors import ReproError
from ..robot.kinematics import arm_points
from ..runs.record import Record
from .style import arm_axes, pyplot, sphere


def animate(result: Record, out: Path, fps: int = 12, max_frames: int = 60, dpi: int = 80) -> Path:
    """Write an animation of ``result`` (a record with its path and scenario) to ``out``."""
    from matplotlib import animation

    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ReproError(f"{out}: the animation file must end in .gif or .mp4")
    if suffix == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise ReproError(f"{out}: .mp4 needs ffmpeg on PATH; install it or write a .gif")
    plt = pyplot()
    joints, ends, sd = result.joints, result.end_points, result.scenario_data
    picked = np.linspace(0, len(joints) - 1, min(max_frames, len(joints)))
    frames = np.unique(picked.round().astype(int))
    fig = plt.figure(figsize=(5.6, 5.0))
    ax = fig.add_subplot(projection="3d")
    for ball in sd.balls:
        sphere(ax, ball.center, ball.radius)
    ax.scatter(*sd.goal, color="#d62728", s=90, marker="*", depthshade=False, label="goal")
    ax.scatter(*ends[0], color="#2ca02c", s=30, depthshade=False, label="start")
    (arm,) = ax.plot([], [], [], "-o", color="0.15", lw=5, ms=4)
    (trail,) = ax.plot([], [], [], "-", color="#d62728", lw=1.5, label="end path")
    arm_axes(ax)
    ax.legend(loc="upper left", fontsize=7)
    title = ax.set_title("", fontsize=9)

    def draw(i: int):
        pts = arm_points(joints[i])
        arm.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        trail.set_data_3d(ends[: i + 1, 0], ends[: i + 1, 1], ends[: i + 1, 2])
        title.set_text(f"{sd.name}, {result.planner} planner: step {i}/{len(joints) - 1}")
        return arm, trail, title

    anim = animation.FuncAnimation(fig, draw, frames=list(frames), blit=False)
    writer = (
        animation.PillowWriter(fps=fps) if suffix == ".gif" else animation.FFMpegWriter(fps=fps)
    )
    try:
        with tempfile.TemporaryDirectory() as tmp:
            frames_file = Path(tmp) / f"animation{suffix}"
            anim.save(str(frames_file), writer=writer, dpi=dpi)
            write_bytes_atomic(out, frames_file.read_bytes())
    finally:
        plt.close(fig)
    return out
