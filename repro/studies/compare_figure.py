"""``compare.png``: a :class:`~repro.studies.compare.Comparison` drawn, one panel per
quantity."""

from __future__ import annotations

import hashlib
import json
import textwrap
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..atomic import write_text_atomic
from ..viz.style import planner_styles, pyplot, save
from .compare import METRICS, Comparison

KEY_SOURCES = (Path(__file__), Path(__file__).parents[1] / "viz" / "style.py")
"""The code that draws the figure: a change redraws it."""
COSTS = ("plan_s", "checks", "motion_checks")
"""Panels drawn on a log scale when their medians span more than :data:`LOG_SPAN`: one
planner's cost a hundred times another's would flatten the rest to nothing."""
LOG_SPAN = 30.0
INTERVAL = {"ecolor": "0.35", "elinewidth": 0.7, "capthick": 0.7, "capsize": 1.5}
"""The intervals' look: thin grey bars, so that many of them read as ranges, not a wall."""


def figure_key(c: Comparison) -> str:
    """What the figure shows, as a digest: the records (their times too, which a panel
    draws; not their machine), the planners and scenarios in their order, and the drawing
    code (:data:`KEY_SOURCES`)."""
    h = hashlib.sha256()
    for r in c.records:
        d = r.to_json(with_path=False)
        d.pop("machine", None)
        h.update(json.dumps(d, sort_keys=True, default=str).encode())
    h.update(json.dumps([list(c.planners), list(c.scenarios)]).encode())
    for f in KEY_SOURCES:
        h.update(f.read_bytes())
    return h.hexdigest()


def write_figure(c: Comparison, stem: Path) -> list[Path]:
    """:func:`update_figure`'s paths."""
    return update_figure(c, stem)[0]


def update_figure(c: Comparison, stem: Path) -> tuple[list[Path], bool]:
    """:func:`draw_figure`, unless ``stem``.png and .pdf exist and were drawn from what
    ``c`` holds (a key beside them, ``.STEM.key``): a rerun of a cached comparison does
    not redraw its figure.  Returns the paths and whether they were kept as they were."""
    stem = Path(stem)
    key, key_file = figure_key(c), stem.parent / f".{stem.name}.key"
    out = [stem.with_suffix(".png"), stem.with_suffix(".pdf")]
    if all(p.is_file() for p in (*out, key_file)):
        if key_file.read_text(encoding="utf-8", errors="replace").strip() == key:
            return out, True
    paths = draw_figure(c, stem)
    write_text_atomic(key_file, key + "\n")
    return paths, False


def draw_figure(c: Comparison, stem: Path) -> list[Path]:
    """compare.png and .pdf at ``stem``: one panel per quantity (success with its Wilson
    interval, the others' medians with their interquartile ranges), one group of bars per
    scenario (and pooled), one style (colour, and a hatch beyond 16) per planner; s_sum
    left out, with the reason, when the planners count it in different units."""
    plt = pyplot()
    groups = c.groups()
    panels = 1 + len(METRICS)
    cols = 3
    rows = panels // cols + 1  # a free panel for the legend
    fig, axs = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.9 * rows))
    axs = axs.ravel()
    width = 0.8 / len(c.planners)
    x = np.arange(len(groups))
    table = {g: c.rows(g) for g in groups}
    styles = planner_styles(c.planners)
    steps_left_out = bool(c.steps_note())
    for j, p in enumerate(c.planners):
        off = x + (j - (len(c.planners) - 1) / 2) * width
        rates = np.array([table[g][j].rate for g in groups])
        err = np.clip([rates[:, 0] - rates[:, 1], rates[:, 2] - rates[:, 0]], 0, 1)
        bar = styles[p].bar_kw()
        axs[0].bar(off, 100 * rates[:, 0], width, yerr=100 * err, label=p, **bar, error_kw=INTERVAL)
        for k, m in enumerate(METRICS):
            if m.name == "s_sum" and steps_left_out:
                continue
            q = np.array([_iqr(table[g][j].values[k]) for g in groups])
            spread = [q[:, 1] - q[:, 0], q[:, 2] - q[:, 1]]
            axs[k + 1].bar(off, q[:, 1], width, yerr=spread, **bar, error_kw=INTERVAL)
    axs[0].set_ylabel("success rate [%]")
    axs[0].set_ylim(0, 105)
    axs[0].set_title("success, 95 % CI (Wilson; pooled: by scenario)", fontsize=9)
    for k, m in enumerate(METRICS):
        log = m.name in COSTS and _span(c, table, groups, k) > LOG_SPAN
        if log:
            axs[k + 1].set_yscale("log")
        axs[k + 1].set_ylabel(m.label + (", log scale" if log else ""))
        axs[k + 1].set_title(f"{m.label.split(' [')[0]}: median [IQR], successful runs", fontsize=9)
        if m.name == "s_sum" and steps_left_out:
            axs[k + 1].text(
                0.5,
                0.5,
                textwrap.fill(f"left out: {c.steps_note()}", 42),
                transform=axs[k + 1].transAxes,
                ha="center",
                va="center",
                fontsize=7.5,
                color="0.35",
            )
            axs[k + 1].set_yticks([])
            axs[k + 1].grid(False)
    for i, ax in enumerate(axs[:panels]):
        if i and METRICS[i - 1].name == "s_sum" and steps_left_out:
            ax.set_xticks([])
            continue
        if len(groups) > 2:  # turned, each label's end under its group
            ax.set_xticks(x, groups, fontsize=8, rotation=35, ha="right", rotation_mode="anchor")
        else:
            ax.set_xticks(x, groups, fontsize=8)
    for ax in axs[panels:]:
        ax.axis("off")
    handles, labels = axs[0].get_legend_handles_labels()
    axs[panels].legend(handles, labels, title="planner", loc="center", fontsize=9)
    fig.suptitle(f"{', '.join(c.planners)} on {len(c.scenarios)} scenario(s)", fontsize=10)
    fig.tight_layout()
    return save(fig, Path(stem))


def _span(c: Comparison, table: dict, groups: list[str], k: int) -> float:
    """How many times the largest median of metric ``k`` is the smallest (1 when one is 0
    or below: a bar of 0 would vanish on a log scale, as if the planner solved nothing)."""
    medians = [_iqr(table[g][j].values[k])[1] for g in groups for j in range(len(c.planners))]
    finite = [m for m in medians if np.isfinite(m)]
    if not finite or min(finite) <= 0:
        return 1.0
    return max(finite) / min(finite)


def _iqr(values: Sequence[float]) -> tuple[float, float, float]:
    """First quartile, median, third quartile (nan without values)."""
    v = [x for x in values if np.isfinite(x)]
    if not v:
        return (np.nan, np.nan, np.nan)
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    return float(q1), float(med), float(q3)
