"""A saved plan of another arm than the PUMA560 as one picture (``repro show --out
FILE.png``: :func:`repro.viz.plan.plan_figure` dispatches here when the record names its
arm): the 3-D view of :mod:`.chain_view` (the obstacles, the arm at
:data:`~.chain_scene.POSES` poses spread evenly over its joint motion, numbered, the
control point's and the tip's paths as travelled, the start and the goal) beside each
joint's angle and the arm's clearance (from the obstacles and itself) against the
joint-space path length, the drawn poses marked at the same places, and a legend.
"""

from __future__ import annotations

import numpy as np

from ..runs.record import Record
from .chain_scene import VIEW_ELEVATION, ChainPicture, chain_picture
from .chain_view import GHOST_LINE, OBSTACLE_COLOUR, TIP_COLOUR, draw_view
from .style import (
    APPROACH_COLOUR,
    END_POSE_RGBA,
    GOAL_COLOUR,
    PATH_COLOUR,
    START_COLOUR,
    START_POSE_RGBA,
    pyplot,
)

JOINT_COLOURS = "#1f77b4 #ff7f0e #2ca02c #d62728 #9467bd #8c564b #e377c2 #7f7f7f #bcbd22".split()
"""Joint j's colour in the angle panel (cycled beyond nine)."""


def _pose_lines(ax, pic: ChainPicture, numbers: bool) -> None:
    """The drawn poses as vertical lines at their path length, numbered on top."""
    for n, i in enumerate(pic.poses):
        x = pic.length[i]
        ax.axvline(x, color="0.55", lw=0.8, ls=":", zorder=0)
        if numbers:
            ax.annotate(
                f"{n + 1}",
                (x, 1.0),
                xycoords=("data", "axes fraction"),
                xytext=(0, 2),
                textcoords="offset points",
                ha="center",
                va="bottom",
                fontsize=7.5,
                fontweight="bold",
                color="0.25",
            )


def _draw_joints(ax, pic: ChainPicture) -> None:
    """Each joint's angle, rad, against the joint-space path length."""
    x = pic.length
    at_states = x[pic.states]
    marked = pic.states_marked
    for j, joint in enumerate(pic.chain.joints):
        colour = JOINT_COLOURS[j % len(JOINT_COLOURS)]
        ax.plot(x, pic.dense[:, j], color=colour, lw=1.5, label=f"$q_{{{j + 1}}}$ {joint.name}")
        if marked:
            ax.plot(at_states, pic.dense[pic.states, j], "o", color=colour, ms=2.8)
        if pic.goal_q is not None:
            ax.plot(x[-1], pic.goal_q[j], "_", color=colour, ms=12, mew=2.2, clip_on=False)
    _pose_lines(ax, pic, numbers=True)
    ax.set_xlim(0, max(float(x[-1]), 1e-9))
    ax.set_ylabel("joint angle [rad]")
    goal = "; bars at the end: goal configuration" if pic.goal_q is not None else ""
    states = "dots: the path's states" if marked else f"{len(pic.states)} path states"
    ax.set_title(f"joint angles along the path ({states}{goal})", fontsize=9, pad=12)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.04, 0.5), handlelength=1.2)
    ax.tick_params(labelsize=8, labelbottom=False)


def _draw_clearance(ax, pic: ChainPicture) -> None:
    """The arm's clearance from the obstacles and itself, mm, against the path length."""
    x, c = pic.length, 1e3 * pic.clearance
    ax.set_xlim(0, max(float(x[-1]), 1e-9))
    ax.set_xlabel("joint-space path length from the start [rad] (L2, sampled every 0.01 rad)")
    ax.set_ylabel("clearance [mm]")
    ax.tick_params(labelsize=8)
    _pose_lines(ax, pic, numbers=False)
    if not np.isfinite(c).any():
        ax.text(0.5, 0.5, "no obstacles", transform=ax.transAxes, ha="center", color="0.4")
        return
    world_part, own_part = (1e3 * v for v in pic.parts)
    if np.isfinite(own_part).any():  # both parts, the obstacles' solid, the arm's own dashed
        ax.plot(x, world_part, color="k", lw=1.4, label="from the obstacles")
        ax.plot(x, own_part, color="0.45", lw=1.2, ls="--", label="from its own links")
        ax.legend(fontsize=7, loc="upper right", frameon=False)
    else:
        ax.plot(x, c, color="k", lw=1.4)
    ax.axhline(0.0, color="k", lw=0.8)
    k = int(np.argmin(c))
    ax.plot(x[k], c[k], "o", color=APPROACH_COLOUR, ms=6, zorder=5, clip_on=False)
    right = x[k] > 0.6 * x[-1]
    ax.annotate(
        f"closest {c[k]:.1f} mm",
        (x[k], c[k]),
        xytext=(-8 if right else 8, 12),
        textcoords="offset points",
        ha="right" if right else "left",
        fontsize=7.5,
        color=APPROACH_COLOUR,
        fontweight="bold",
    )
    shown = np.concatenate([v[np.isfinite(v)] for v in (world_part, own_part, c)])
    top = float(np.max(shown))
    ax.set_ylim(min(-0.06 * top, 1.1 * c[k]), 1.15 * top)
    ax.set_title(
        "the arm's clearance (collision spheres to exact primitives and to its own links)",
        fontsize=9,
    )


def _legend_handles(pic: ChainPicture) -> list:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    n = len(pic.poses)
    handles = [
        Patch(facecolor=OBSTACLE_COLOUR, alpha=0.3, edgecolor=OBSTACLE_COLOUR, label="obstacles"),
        Line2D([], [], color=START_POSE_RGBA, lw=3.6, marker="o", label="arm at the start (1)"),
        Line2D([], [], color=GHOST_LINE, lw=2.2, marker="o", label=f"arm at poses 2-{n - 1}"),
        Line2D([], [], color=END_POSE_RGBA, lw=3.6, marker="o", label=f"arm at the end ({n})"),
        Patch(color=END_POSE_RGBA, alpha=0.3, label="its collision spheres at the end"),
        Line2D([], [], color="0.55", lw=6, alpha=0.7, label="base (root frame to joint 1)"),
        Line2D([], [], color=PATH_COLOUR, lw=2.0, label=f"path of the {_control_name(pic)}"),
        Line2D([], [], color=TIP_COLOUR, lw=1.4, label=f"path of the tip ({pic.chain.tip})"),
        Line2D([], [], color=START_COLOUR, marker="o", ls="", label="start of the control point"),
        Line2D([], [], color=GOAL_COLOUR, marker="*", ms=11, ls="", label="goal $X_{g0}$"),
    ]
    if pic.states_marked:
        states = f"its {len(pic.states)} path states (straight joint moves between)"
        handles.append(Line2D([], [], color=PATH_COLOUR, marker="s", ms=4, ls="", label=states))
    if pic.goal_q is not None:
        tip = Line2D([], [], color=TIP_COLOUR, marker="D", ls="", label="tip at the goal")
        handles.append(tip)
    if pic.goal_missed:
        handles.append(
            Line2D([], [], color=GOAL_COLOUR, lw=1.6, ls="--", label="goal configuration")
        )
    return handles


def _control_name(pic: ChainPicture) -> str:
    """The control point in words: the origin it is, or the record's own point."""
    k = pic.control
    if k is None:
        return "control point"
    if k == pic.chain.dof + 1:
        return "control point (the tip)"
    return f"control point ({pic.chain.links[k]} origin)"


def chain_plan_figure(record: Record, title: str, view: tuple[float, float] | None = None):
    """The plan of ``record`` (another arm's, with its path and scenario) in a 3-D view
    (``view``: elevation and azimuth, deg; None: :meth:`~.chain_scene.ChainPicture.
    azimuth`'s) beside its joint angles and clearance along the path; axes in metres and
    radians.  Returns the Matplotlib figure (to save)."""
    plt = pyplot()
    pic = chain_picture(record)
    view = view or (VIEW_ELEVATION, pic.azimuth())
    fig = plt.figure(figsize=(13.5, 7.6))
    draw_view(fig.add_axes((-0.02, 0.13, 0.56, 0.75), projection="3d"), pic, view)
    grid = fig.add_gridspec(2, 1, left=0.56, right=0.86, top=0.86, bottom=0.2, hspace=0.3)
    joints = fig.add_subplot(grid[0])
    _draw_joints(joints, pic)
    _draw_clearance(fig.add_subplot(grid[1], sharex=joints), pic)
    fig.suptitle(f"{title}\n{_summary(pic)}", fontsize=10)
    fig.legend(handles=_legend_handles(pic), loc="lower center", ncols=5, fontsize=8)
    return fig


def _summary(pic: ChainPicture) -> str:
    """The plan in two lines: planner, seed and outcome; arm, path and clearance."""
    rec = pic.record
    status = "reached the goal" if rec.success else f"FAILED ({rec.reason})"
    tip = float(np.linalg.norm(np.diff(pic.tip_path, axis=0), axis=1).sum())
    c = float(np.min(pic.clearance))
    near = f", least clearance {1e3 * c:.1f} mm" if np.isfinite(c) else ""
    return (
        f"{rec.planner} planner, seed {rec.seed}: {status}\n{pic.chain.name} "
        f"({pic.chain.dof} joints), {len(rec.joints)} path states, joint-space length "
        f"{pic.length[-1]:.2f} rad, tip travel {tip:.2f} m{near}"
    )
