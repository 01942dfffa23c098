"""``figures/verdicts.json`` and the verdicts' figures: the published scenarios' distributions
over seeds with the paper's values marked, and one specification curve per claim of
Sec. 5.3 (the effect with its interval under every reading, sorted, the defaults marked)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ...atomic import finite_json, write_text_atomic
from ...runs.record import Record
from ...viz.style import IMPROVED_COLOUR, pyplot, save
from ..config import FAMILY_NAMES
from .judge import CLAIMS, HOLDS, REVERSED, SUMS, Verdict
from .runs import DEFAULT_READING

VERDICTS_FILE = "verdicts.json"


def write_verdicts(folder: Path, verdicts: Sequence[Verdict]) -> Path:
    """``folder/verdicts.json``: the verdicts as a JSON list (numbers rounded to 12
    significant digits, so the file does not change with the last bit)."""

    def clean(v):
        if isinstance(v, float):
            return float(f"{v:.12g}")
        if isinstance(v, list):
            return [clean(x) for x in v]
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        return v

    path = Path(folder) / VERDICTS_FILE
    rows = finite_json([clean(v) for v in verdicts])  # a missing number is null
    text = json.dumps(rows, indent=1, ensure_ascii=False, allow_nan=False)
    write_text_atomic(path, text + "\n")
    return path


def read_verdicts(folder: Path) -> list[Verdict]:
    """The verdicts of ``folder/verdicts.json``."""
    return json.loads((Path(folder) / VERDICTS_FILE).read_text(encoding="utf-8"))


def fig_seeds(section: str, runs: Sequence[Record], verdicts: Sequence[Verdict], stem: Path):
    """Our distribution of each published sum of Sec. ``section`` over the seed study
    (the defaults), its central 95 % shaded, the paper's value marked."""
    plt = pyplot()
    mine = {
        v["metric"]: v
        for v in verdicts
        if v["section"] == section
        and "tolerance" in v  # a sum, not a yes/no outcome
        and v["reading_name"] == DEFAULT_READING
    }
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.7))
    ok = [r for r in runs if r.success]
    for ax, (key, label, _tol) in zip(axes, SUMS, strict=True):
        v = mine[label]
        vals = np.array([getattr(r, key) for r in ok], dtype=float)
        lo, hi = v["ci"]
        ax.axvspan(
            lo,
            hi,
            facecolor="0.88",
            edgecolor="0.55",
            hatch="///",
            lw=0.8,
            zorder=0,
            label="our central 95 %",
        )
        if key == "s_sum":  # whole steps: one bar per value, all of one width
            values, counts = np.unique(vals, return_counts=True)
            ax.bar(
                values,
                counts,
                width=0.8,
                color=IMPROVED_COLOUR,
                alpha=0.8,
                label=f"ours, {len(ok)} of {len(runs)} seeds solved",
            )
        else:
            ax.hist(
                vals,
                bins=20,
                color=IMPROVED_COLOUR,
                alpha=0.8,
                label=f"ours, {len(ok)} of {len(runs)} seeds solved",
            )
        ax.axvline(v["paper"], color="black", lw=2, ls="--", label="paper")
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
        title = f"{v['verdict']} (paper at the {v['percentile']:.0f}th percentile)"
        ax.set_title(title, fontsize=9)
        left = min(vals.min(), v["paper"])
        right = max(vals.max(), v["paper"])
        pad = 0.08 * (right - left or 1.0)
        ax.set_xlim(left - pad, right + pad)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle(
        f"Sec. {section}: the improved planner (defaults) over {len(runs)} seeds, "
        "the paper's values"
    )
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    paths = save(fig, stem)
    plt.close(fig)
    return paths


VERDICT_COLOURS = {HOLDS: "#2a9d3c", REVERSED: "#c0392b"}
UNJUDGED = "#3b6ea8"
"""The colour of an estimate beside a verdict, with no test of its own (the composite)."""


def _spec_panel(ax, rows, value, interval, paper, ylabel, title, judged=True):
    """One panel of a specification curve: ``rows`` sorted by ``value``, each with its
    ``interval``, coloured by its verdict (``judged``; else all one colour: an estimate
    with no test of its own), the defaults a diamond."""

    def key(v):
        x = value(v)
        return -np.inf if x is None or x != x else x

    rows = sorted(rows, key=key)
    for i, v in enumerate(rows):
        colour = VERDICT_COLOURS.get(v["verdict"], "0.45") if judged else UNJUDGED
        est, (lo, hi) = value(v), interval(v)
        if key(v) == -np.inf or lo is None or hi is None:
            continue  # no pair to estimate it from
        marker = "D" if v["reading_name"] == DEFAULT_READING else "o"
        ax.errorbar(
            i,
            est,
            yerr=[[est - lo], [hi - est]],
            fmt=marker,
            color=colour,
            capsize=3,
            ms=7 if marker == "D" else 5,
        )
    ax.axhline(0.0, color="black", lw=0.8)
    if paper is not None:
        ax.axhline(paper, color="black", lw=1.2, ls="--")
    ax.set_xticks(
        range(len(rows)), [v["reading_name"] for v in rows], rotation=35, ha="right", fontsize=8
    )
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(axis="y", alpha=0.3)


def fig_spec_curve(claim: str, verdicts: Sequence[Verdict], stem: Path) -> list[Path]:
    """The specification curve of one claim: per family, the effect with its 95 % interval
    under every reading, sorted by effect, coloured by the (Holm-adjusted) verdict, the
    defaults marked, no effect and the paper's value drawn; for a path claim that effect is
    the paper's estimand (the reduction over the runs both planners solved), and a second
    row shows the composite score over every run, which counts failures too."""
    plt = pyplot()
    mine = [
        v
        for v in verdicts
        if v["section"] == "5.3" and v["claim"] == claim and v["kind"] == "reading"
    ]
    path = "composite" in mine[0]
    nrows = 2 if path else 1
    fig, axes = plt.subplots(
        nrows, len(FAMILY_NAMES), figsize=(11, 4.3 * nrows), sharey="row", squeeze=False
    )
    paper = mine[0]["paper"]
    for j, family in enumerate(FAMILY_NAMES):
        rows = [v for v in mine if v["family"] == family]
        held = sum(v["verdict"] == HOLDS for v in rows)
        rev = sum(v["verdict"] == REVERSED for v in rows)
        title = f"{family}: holds in {held}, reversed in {rev} of {len(rows)} readings"
        ylabel = "reduction where both solved, %" if path else "percentage points"
        _spec_panel(
            axes[0, j], rows, lambda v: v["estimate"], lambda v: v["ci"], paper, ylabel, title
        )
        if path:  # beside it: the composite, which also counts the failures
            _spec_panel(
                axes[1, j],
                rows,
                lambda v: v["composite"]["estimate"],
                lambda v: v["composite"]["ci"],
                None,
                "composite score, all runs (-1 to +1)",
                f"{family}: composite of success and path (not the paper's; no test)",
                judged=False,
            )
    handles = [
        plt.Line2D([], [], color="#2a9d3c", marker="o", ls="", label="holds"),
        plt.Line2D([], [], color="0.45", marker="o", ls="", label="not shown"),
        plt.Line2D([], [], color="#c0392b", marker="o", ls="", label="reversed"),
        plt.Line2D([], [], color="0.3", marker="D", ls="", label="the defaults"),
        plt.Line2D([], [], color="black", ls="--", label=f"the paper's {paper:g} %"),
    ]
    if path:
        handles.append(plt.Line2D([], [], color=UNJUDGED, marker="o", ls="", label="composite"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    fig.suptitle(
        f"Sec. 5.3, '{claim}': {mine[0]['metric']}; 95 % bootstrap over scenarios, "
        "verdicts Holm-adjusted",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0.05 if path else 0.07, 1, 1))
    paths = save(fig, stem)
    plt.close(fig)
    return paths


def claim_stem(claim: str) -> str:
    """The figure stem of a claim: ``spec_fewer-extreme-points``."""
    return "spec_" + claim.replace(" ", "-")


def draw_verdict_figures(
    folder: Path, seed_runs: dict[str, Sequence[Record]], verdicts: Sequence[Verdict]
) -> list[Path]:
    """Every verdict figure into ``folder``: ``seeds_5.1``, ``seeds_5.2`` and one
    specification curve per claim."""
    out = []
    for section, runs in seed_runs.items():
        out += fig_seeds(section, runs, verdicts, Path(folder) / f"seeds_{section}")
    for _key, claim, _what, _field in CLAIMS:
        out += fig_spec_curve(claim, verdicts, Path(folder) / claim_stem(claim))
    return out
