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
    """Our distribution of each published sum of Sec. ``section`` over the seed study, its
    central 95 % shaded, the paper's value marked."""
    plt = pyplot()
    mine = {
        v["metric"]: v
        for v in verdicts
        if v["section"] == section and v["percentile"] is not None
    }
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.3))
    ok = [r for r in runs if r.success]
    for ax, (key, label) in zip(axes, SUMS, strict=True):
        v = mine[label]
        vals = np.array([getattr(r, key) for r in ok], dtype=float)
        lo, hi = v["ci"]
        bins = np.arange(vals.min() - 0.5, vals.max() + 1.5) if key == "s_sum" else 20
        ax.hist(vals, bins=bins, color=IMPROVED_COLOUR, alpha=0.75, label=f"ours, {len(ok)} seeds")
        ax.axvspan(lo, hi, color="0.85", zorder=0, label="our central 95 %")
        ax.axvline(v["paper"], color="black", lw=2, ls="--", label="paper")
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
        title = f"{v['verdict']} (paper at the {v['percentile']:.0f}th percentile)"
        ax.set_title(title, fontsize=9)
        left = min(vals.min(), v["paper"])
        right = max(vals.max(), v["paper"])
        pad = 0.08 * (right - left or 1.0)
        ax.set_xlim(left - pad, right + pad)
    axes[0].legend(fontsize=8, loc="upper right")
    fig.suptitle(f"Sec. {section}: the improved planner over {len(runs)} seeds, the paper's values")
    fig.tight_layout()
    paths = save(fig, stem)
    plt.close(fig)
    return paths


def fig_spec_curve(claim: str, verdicts: Sequence[Verdict], stem: Path) -> list[Path]:
    """The specification curve of one claim: per family, the effect with its 95 % interval
    under every reading, sorted by effect, the defaults marked, the paper's value and no
    effect drawn."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(FAMILY_NAMES), figsize=(11, 4.2), sharey=True)
    mine = [v for v in verdicts if v["section"] == "5.3" and v["claim"] == claim]
    for ax, family in zip(np.atleast_1d(axes), FAMILY_NAMES, strict=True):
        rows = sorted((v for v in mine if v["family"] == family), key=lambda v: v["estimate"])
        x = np.arange(len(rows))
        for i, v in enumerate(rows):
            colour = {HOLDS: "#2a9d3c", REVERSED: "#c0392b"}.get(v["verdict"], "0.45")
            lo, hi = v["ci"]
            marker = "D" if v["reading_name"] == DEFAULT_READING else "o"
            ax.errorbar(
                i, v["estimate"], yerr=[[v["estimate"] - lo], [hi - v["estimate"]]],
                fmt=marker, color=colour, capsize=3, ms=7 if marker == "D" else 5,
            )
        ax.axhline(0.0, color="black", lw=0.8)
        ax.axhline(mine[0]["paper"], color="black", lw=1.2, ls="--")
        ax.set_xticks(x, [v["reading_name"] for v in rows], rotation=35, ha="right", fontsize=8)
        held = sum(v["verdict"] == HOLDS for v in rows)
        ax.set_title(f"{family}: holds in {held} of {len(rows)} readings", fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    unit = "percentage points" if "points" in mine[0]["metric"] else "reduction, %"
    np.atleast_1d(axes)[0].set_ylabel(unit)
    handles = [
        plt.Line2D([], [], color="#2a9d3c", marker="o", ls="", label="holds (interval above 0)"),
        plt.Line2D([], [], color="0.45", marker="o", ls="", label="not shown"),
        plt.Line2D([], [], color="#c0392b", marker="o", ls="", label="reversed"),
        plt.Line2D([], [], color="0.3", marker="D", ls="", label="the defaults"),
        plt.Line2D([], [], color="black", ls="--", label="the paper's headline"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=8, frameon=False)
    fig.suptitle(f"Sec. 5.3, '{claim}': {mine[0]['metric']}, 95 % cluster bootstrap", fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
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
