"""Figures 2-14 of Sec. 5, each a small function of finished plans' records.

:func:`repro.viz.style.save` writes PNG and PDF atomically; Matplotlib runs on the Agg
backend: no display is needed.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..runs.record import Record
from ..viz.bullet_figure import bullet_figure
from ..viz.plan import plan_figure
from ..viz.style import BASELINE_COLOUR, IMPROVED_COLOUR, pyplot, save, save_file

METRICS = {
    "s_sum": ("$s_{sum}$", "steps"),
    "dtheta_sum": (r"$\Delta\theta_{sum}$", "rad"),
    "dx_sum": (r"$\Delta X_{sum}$", "m"),
}


def fig_arm(result: Record, stem: Path, title: str, view=(22, -58)) -> list[Path]:
    """Figs. 2 and 4 (:func:`repro.viz.plan.plan_figure`), as ``stem``.png and .pdf."""
    return save(plan_figure(result, title, view), stem)


def fig_bullet(result: Record, stem: Path, title: str) -> Path:
    """Figs. 2 and 4 rendered by PyBullet (:func:`repro.viz.bullet_figure.bullet_figure`:
    two camera views, the closest approach with its clearance), as ``stem``.png."""
    return save_file(bullet_figure(result, title), Path(f"{stem}.png"), "png")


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
