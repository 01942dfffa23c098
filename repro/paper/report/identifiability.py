"""The calibration's tables (``figures/calibration.md``, ``.csv``) and REPORT.md's
identifiability section: which readings of the paper's open choices fit its published
runs, and which published numbers no reading reaches (:mod:`repro.paper.calibrate`)."""

from __future__ import annotations

import numpy as np

from ...runs.record import Record
from .. import data as paper
from ..calibrate import (
    GRID,
    LATTICE_PAPER,
    SEEDS,
    T4_ROWS,
    TOP,
    Calibration,
    Fit,
    row_points,
    row_residuals,
)
from ..identify.run import Identification
from .identify import report_lines
from .sections import TOLERANCE

ROW_REACH = 0.01
"""A Table 4 row is reached when some reading's point lies within this distance, m."""


def _share(x: tuple[int, int]) -> str:
    return f"{x[0]}/{x[1]}"


def ranking_table(cal: Calibration) -> list[str]:
    """The best readings and the defaults: fit, held-out targets."""
    n = len(SEEDS)
    L = [
        "| rank | reading (what differs from the defaults) | tied | Table 4 RMS, cm | 5.1 sums, % "
        "| fit loss (median over seeds) | held out: 5.2 sums, % | jump-outs at 21, 24 | Δθ on the lattice, "
        "no extreme point | Δθ on the lattice, extreme points |",
        "|---|---|---|---|---|---|---|---|---|---|",
        f"| paper | – | – | 0 | 0 | 0 | 0 | {n}/{n} | {_share(LATTICE_PAPER['no'])} | "
        f"{_share(LATTICE_PAPER['yes'])} |",
    ]
    for f in cal.shown:
        rank = cal.fits.index(f) + 1
        lat = cal.lattice[f.reading]
        L.append(
            f"| {rank} | {f.reading.text} | {cal.ties(f)} | {f.t4_cm:.2f} | {f.e51:.1f} | {f.loss:.2f} | "
            f"{f.e52:.1f} | {f.jumpouts}/{n} | {_share(lat['no'])} | {_share(lat['yes'])} |"
        )
    return L


def rows_table(best: Fit, defaults: Fit) -> list[str]:
    """Table 4's known rows against the best fit's and the defaults' 5.2 paths (seed 0)."""
    L = [
        "| row | paper | best fit, seed 0 | distance, m | defaults, seed 0 | distance, m |",
        "|---|---|---|---|---|---|",
    ]
    b, d = best.r52[0], defaults.r52[0]
    rb, rd = row_residuals(b), row_residuals(d)
    for (k, xyz), pb, pd, eb, ed in zip(T4_ROWS, row_points(b), row_points(d), rb, rd, strict=True):
        L.append(f"| {k} | {_xyz(xyz)} | {_xyz(pb)} | {eb:.3f} | {_xyz(pd)} | {ed:.3f} |")
    goal = np.array(paper.TABLE4[-1][1]) + [0.1, 0.0, 0.0]  # x printed 0.2000 for 0.3000
    lb, ld = np.asarray(b.end_points)[-1], np.asarray(d.end_points)[-1]
    return L + [
        f"| 66 (the goal; its x printed as 0.2000) | {_xyz(goal)} | {_xyz(lb)} (last) | "
        f"{np.linalg.norm(lb - goal):.3f} | {_xyz(ld)} (last) | {np.linalg.norm(ld - goal):.3f} |"
    ]


def _xyz(v) -> str:
    return " ".join(f"{x:.4f}" for x in v)


def factor_table(cal: Calibration) -> list[str]:
    """For each open choice and value: the best and the median fit loss of the readings
    with it (how much the published runs pin the choice down)."""
    L = ["| choice | value | best fit loss | median fit loss |", "|---|---|---|---|"]
    for i, (name, values) in enumerate(GRID.items()):
        for label, _ in values:
            losses = [f.loss for f in cal.fits if f.reading.labels[i] == label]
            L.append(f"| {name} | {label} | {min(losses):.2f} | {np.median(losses):.2f} |")
    return L


def unreached(cal: Calibration) -> list[str]:
    """The published numbers that no reading (median over seeds) reaches."""
    out = []
    rows = [_median_rows(f.r52) for f in cal.fits]
    for lo, hi, what in ((1, 3, "rows 1-3"), (19, 26, "rows 19-26"), (64, 65, "rows 64-65")):
        idx = [i for i, (k, _) in enumerate(T4_ROWS) if lo <= k <= hi]
        best = min(r[idx].max() for r in rows)
        if best > ROW_REACH:
            out.append(f"Table 4 {what} (closest: every row within {best:.3f} m)")
    for sec, ref, key in (("5.1", paper.SEC51, "r51"), ("5.2", paper.SEC52, "r52")):
        for m in ("s_sum", "dtheta_sum", "dx_sum"):
            best = min(_median_err(getattr(f, key), ref, m) for f in cal.fits)
            if best > 100 * TOLERANCE:
                out.append(f"Sec. {sec} {m} (closest: {best:.1f} % off)")
    if not any(f.jumpouts for f in cal.fits):
        out.append("Sec. 5.2's jump-outs at steps 21 and 24 (no reading and seed has them)")
    return out


def _median_rows(rs: tuple[Record, ...]) -> np.ndarray:
    return np.median([row_residuals(r) for r in rs], axis=0)


def _median_err(rs: tuple[Record, ...], ref: dict, m: str) -> float:
    errs = [100 * abs(getattr(r, m) / ref[m] - 1) if r.success else 100.0 for r in rs]
    return float(np.median(errs))


def calibration_csv(cal: Calibration) -> str:
    """Every reading with its fit and held-out errors, best first."""
    head = ["rank", *GRID, "t4_rms_cm", "e51_pct", "loss", "e52_pct", "jumpouts_match"]
    lines = [",".join(head)]
    for i, f in enumerate(cal.fits, 1):
        cells = [str(i), *f.reading.labels]
        cells += [f"{f.t4_cm:.4f}", f"{f.e51:.3f}", f"{f.loss:.4f}", f"{f.e52:.3f}"]
        lines.append(",".join([*cells, str(f.jumpouts)]))
    return "\n".join(lines) + "\n"


def calibration_lines(cal: Calibration) -> list[str]:
    """The tables of ``figures/calibration.md`` and of the report's section."""
    best = cal.fits[0]
    gone = unreached(cal)
    return [
        f"The {TOP} best distinct fits of {len(cal.fits)} readings, and the defaults "
        f"(medians over seeds {SEEDS[0]}-{SEEDS[-1]}; *tied*: readings with the same "
        "scores, which differ only in choices that do not act on these runs; the first in "
        "the grid's order is shown; the held-out lattice columns are that reading's):",
        "",
        *ranking_table(cal),
        "",
        "How much each choice matters (the fit loss of every reading with that value):",
        "",
        *factor_table(cal),
        "",
        "Table 4's known rows against the best fit (rank 1) and the defaults:",
        "",
        *rows_table(best, cal.defaults),
        "",
        "Published numbers that no reading reaches (rows: within "
        f"{ROW_REACH * 100:.0f} cm; sums: within ±{TOLERANCE:.0%}; medians over seeds): "
        + ("; ".join(gone) if gone else "none")
        + ".",
    ]


def identifiability_section(cal: Calibration, ident: Identification) -> list[str]:
    """REPORT.md's section on what the published runs pin down: the calibration (``make
    calibrate``) and the one-step identification (``make identify``)."""
    return [
        "## Identifiability: the paper's open choices against its published runs",
        "",
        f"`repro calibrate` (`make calibrate`; `repro/paper/calibrate.py`) plans Sec. 5.1 "
        f"and 5.2 with the improved planner under every combination of the readings the "
        f"paper leaves open ({len(cal.fits)} readings × {len(SEEDS)} seeds, analytic "
        "backend), and ranks them by the fit to 5.1's sums and Table 4's known rows: the "
        "fit loss is the mean of Table 4's RMS row distance in cm and 5.1's mean relative "
        "sum error in %. Held out, never used to rank: 5.2's sums, its jump-outs at steps 21 "
        "and 24, and the lattice structure of Tables 5–7 (how many successful runs of both "
        "methods have Δθ_sum a whole multiple of λ; ours on the tables' scenarios at seed 0). "
        "All readings are in `figures/calibration.csv`.",
        "",
        *calibration_lines(cal),
        "",
        verdict(cal),
        "",
        *report_lines(ident),
        "",
    ]


CLEARLY = 0.8
"""A reading fits *clearly* better than the defaults when its fit loss is below this
fraction of theirs; only then would it become a named ``paper`` preset."""


def verdict(cal: Calibration) -> str:
    """What the search says about the best fit, the defaults and the goal snap."""
    best, d = cal.fits[0], cal.defaults
    text = (
        f"The best fit (fit loss {best.loss:.2f}, {cal.ties(best)} readings tied, against the "
        f"defaults' {d.loss:.2f}) is: "
        f"{best.reading.text}. On the held-out 5.2 sums it is {best.e52:.1f} % off (the "
        f"defaults {d.e52:.1f} %). "
    )
    if best.loss < CLEARLY * d.loss:
        text += "It fits clearly better than the defaults. "
    else:
        text += (
            f"No reading fits clearly better than the defaults (below {CLEARLY:.0%} of "
            "their loss), so the defaults stay and there is no `paper` preset. "
        )
    snap = [cal.lattice[f.reading] for f in cal.shown if "goal snap: yes" in f.reading.text]
    rest = [cal.lattice[f.reading] for f in cal.shown if "goal snap: yes" not in f.reading.text]
    shares = []
    for group in (snap, rest):
        k = sum(x["no"][0] + x["yes"][0] for x in group)
        shares.append(f"{k}/{sum(x['no'][1] + x['yes'][1] for x in group)}")
    pk = sum(v[0] for v in LATTICE_PAPER.values())
    pn = sum(v[1] for v in LATTICE_PAPER.values())
    if snap:
        ks = sum(x["no"][0] + x["yes"][0] for x in snap)
        text += (
            f"Shown readings with the goal snap keep Δθ_sum on the lattice in {shares[0]} runs, "
            f"those without it in {shares[1]} (the paper: {pk}/{pn})"
            + (": the snap contradicts Tables 5–7 wherever it acts." if ks == 0 else ".")
        )
    return text
