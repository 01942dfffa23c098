"""Figures 2-14 of Sec. 5, each a small function of finished plans' records.

:func:`repro.viz.style.save` writes PNG and PDF atomically; Matplotlib runs on the Agg
backend: no display is needed.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..atomic import write_bytes_atomic
from ..runs.record import Record
from ..viz.plan import plan_figure, snapshot_indices
from ..viz.style import BASELINE_COLOUR, IMPROVED_COLOUR, pyplot, save
from ..world.render import add_ghost, add_marker, render
from ..world.sessions import bullet_world

METRICS = {
    "s_sum": ("$s_{sum}$", "steps"),
    "dtheta_sum": (r"$\Delta\theta_{sum}$", "rad"),
    "dx_sum": (r"$\Delta X_{sum}$", "m"),
}


def fig_arm(result: Record, stem: Path, title: str, view=(22, -58)) -> list[Path]:
    """Figs. 2 and 4 (:func:`repro.viz.plan.plan_figure`), as ``stem``.png and .pdf."""
    return save(plan_figure(result, title, view), stem)


def fig_bullet(result: Record, stem: Path, title: str) -> Path:
    """The same scene rendered by PyBullet's TinyRenderer (DIRECT mode), with ghost arms
    at the snapshot steps and the end path as small markers; writes ``stem``.png."""
    plt = pyplot()
    joints, ends, sd = result.joints, result.end_points, result.scenario_data
    with bullet_world(sd.balls, result.link_radius) as world:
        idx = snapshot_indices(len(joints))
        world.set_joints(joints[idx[-1]])
        for i in idx[:-1]:
            add_ghost(world, joints[i])
        for x in ends[:: max(1, len(ends) // 40)]:
            add_marker(world, x, 0.012, (0.85, 0.15, 0.15, 1.0))
        add_marker(world, np.asarray(sd.goal), 0.03, (0.1, 0.7, 0.1, 1.0))
        pts = np.vstack(
            [ends, [[0.0, 0.0, -0.3]]]
            + [
                np.asarray(b.center) + b.radius * np.array([[1, 1, 1], [-1, -1, -1]])
                for b in sd.balls
            ]
        )
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        target = (0.5 * (lo + hi)).tolist()
        distance = 1.45 * float(np.max(hi - lo)) + 0.25
        img = render(world, 960, 720, target=target, distance=distance, yaw=0.0, pitch=-15.0)
    fig, ax = plt.subplots(figsize=(8, 6))
    ax.imshow(img)
    ax.set_axis_off()
    ax.set_title(
        f"{title} (PyBullet TinyRenderer): arm at steps {', '.join(map(str, idx))}, "
        "end path in red, goal in green",
        fontsize=9,
    )
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    plt.close(fig)
    path = Path(f"{stem}.png")
    write_bytes_atomic(path, buf.getvalue())
    return path


def fig_joints(result: Record, stem: Path, title: str) -> list[Path]:
    """Figs. 3 and 5: theta_1..theta_3 against the step number, jump-out steps marked."""
    plt = pyplot()
    q = result.joints[:, :3]
    steps = np.arange(len(q))
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for j, colour in enumerate(("#1f77b4", "#2ca02c", "#d62728")):
        ax.plot(steps, q[:, j], ".-", ms=3, lw=1.2, color=colour, label=rf"$\theta_{j + 1}$")
    for n, e in enumerate(result.extreme_points):
        ax.axvline(e, color="k", ls="--", lw=0.8, label="jump-out" if n == 0 else None)
    ax.set_xlabel("step")
    ax.set_ylabel("joint angle [rad]")
    ax.set_title(
        f"{title}: joint angles ({result.planner}, seed {result.seed}, "
        f"$s_{{sum}}$ = {result.s_sum})",
        fontsize=10,
    )
    ax.legend(ncols=4, loc="best")
    return save(fig, stem)


def fig_bars(
    pairs: Sequence[tuple[Record, Record]], metric: str, stem: Path, title: str
) -> list[Path]:
    """Figs. 6-14: grouped bars per S/N, improved beside baseline; a failed run is a
    hatched bar to the top of the axis marked with infinity."""
    plt = pyplot()
    label, unit = METRICS[metric]
    vals = np.array(
        [[getattr(r, metric) if r.success else np.nan for r in pair] for pair in pairs],
        dtype=float,
    )
    top = np.nanmax(vals) * 1.18 if np.isfinite(vals).any() else 1.0
    x = np.arange(1, len(pairs) + 1)
    w = 0.38
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for k, (name, colour) in enumerate(
        (("improved", IMPROVED_COLOUR), ("baseline", BASELINE_COLOUR))
    ):
        xs = x + (k - 0.5) * w
        ok = np.isfinite(vals[:, k])
        ax.bar(
            xs[ok],
            vals[ok, k],
            w,
            color=colour,
            label=f"{name} (this paper)" if k == 0 else "baseline (commonly used)",
        )
        if (~ok).any():
            ax.bar(
                xs[~ok],
                np.full((~ok).sum(), top),
                w,
                facecolor="white",
                edgecolor=colour,
                hatch="//",
                label=f"{name}: failed (∞)",
            )
            for xf in xs[~ok]:
                ax.text(
                    xf,
                    top * 0.5,
                    r"$\infty$",
                    ha="center",
                    va="center",
                    fontsize=17,
                    color=colour,
                    bbox={"facecolor": "white", "edgecolor": "none", "pad": 1},
                )
        for xi, v in zip(xs[ok], vals[ok, k], strict=True):
            fmt = f"{v:.0f}" if metric == "s_sum" else f"{v:.2f}"
            ax.text(xi, v, fmt, ha="center", va="bottom", fontsize=6.5)
    ax.set_xticks(x)
    ax.set_xlabel("S/N")
    ax.set_ylabel(f"{label} [{unit}]")
    ax.set_ylim(0, top * 1.12)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, ncols=2, loc="upper left")
    return save(fig, stem)
