"""The heat map of ``repro identify``: the most likely behaviours against the transitions,
the probability of the paper's move in each cell, the finding in the title."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...viz.style import pyplot, save
from .batch import RANKED
from .run import Identification
from .space import label
from .states import JUMPS, SINGLE

SHOWN = 30
"""Behaviours shown (best first)."""
LABEL_CHARS = 80
"""A behaviour's label is cut to this many characters (the full words are in identify.md)."""
PLAIN = {"at": "wrist", "balls": "ball", "rho0": "ρ0=b r"}
"""The plain reading's choices, left out of the labels when a behaviour is pinned to them."""


def _cut(s: str, n: int = LABEL_CHARS) -> str:
    return s if len(s) <= n else s[: n - 1].rstrip() + "…"


def heatmap(ident: Identification, stem: Path) -> list[Path]:
    """``stem``.png and .pdf: the best :data:`SHOWN` behaviours x the ranked transitions and
    the jump-outs' box optimum."""
    plt = pyplot()
    rows = ident.behaviours[:SHOWN]
    firsts = [b.first for b in rows]
    P = ident.P[firsts]
    J = np.array(
        [
            [
                np.mean([ident.lattice[i][t.name].hit for i in b.members if ident.lattice[i]])
                if any(ident.lattice[i] for i in b.members)
                else np.nan
                for t in JUMPS
            ]
            for b in rows
        ]
    ).reshape(len(rows), len(JUMPS))
    M = np.ma.masked_invalid(np.hstack([P, J]))
    names = [t.name for t in RANKED] + [f"{t.name}\nlattice" for t in JUMPS]
    labels = [
        f"{k}. {_cut(label([ident.factors[i] for i in b.members], ident.values, omit=PLAIN))} "
        f"[{len(b.members)}]"
        for k, b in enumerate(rows, 1)
    ]
    fig, ax = plt.subplots(figsize=(14, 0.3 * len(rows) + 2.8))
    im = ax.imshow(M, vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
    for r in range(M.shape[0]):
        for c in range(M.shape[1]):
            v = M[r, c]
            if v is not np.ma.masked and 0 < v < 1:  # the drawn, neither 0 nor 1
                ink = "k" if v > 0.6 else "w"  # readable on viridis' yellow and on its blue
                ax.text(c, r, f"{v:.2f}", ha="center", va="center", fontsize=6, color=ink)
    ax.set_xticks(range(len(names)), names, fontsize=8)
    ax.set_yticks(range(len(rows)), labels, fontsize=7)
    ax.grid(False)
    single = len(SINGLE)
    ax.axvline(single - 0.5, color="w", lw=1.5)
    ax.axvline(len(RANKED) - 0.5, color="w", lw=1.5)
    possible = [int(ident.possible[i]) for i in firsts]
    for r, k in enumerate(possible):
        ax.text(M.shape[1] - 0.4, r, f" {k}/{single}", va="center", fontsize=7)
    ax.text(M.shape[1] - 0.4, -0.75, " p > 0", va="bottom", fontsize=7)
    ax.set_xlabel(
        "transition (Table 4 rows): the nine single steps | the tube | BQGA's box optimum on "
        "the lattice (share of the behaviour's readings without the virtual target)",
        fontsize=8,
    )
    c = int(ident.possible.max())
    fig.suptitle(
        f"No reading gives all {single} single steps of Table 4 a probability above 0 (the "
        f"best gives {c}): Table 4 has likelihood 0 under every reading"
        if c < single
        else f"Some readings give all {single} single steps of Table 4 a probability above 0",
        x=0.01,
        ha="left",
        fontsize=11,
        fontweight="bold",
    )
    ax.set_title(
        f"the {len(rows)} most likely of {len(ident.behaviours)} distinct behaviours among "
        f"{len(ident.readings):,} readings",
        fontsize=9,
        loc="left",
    )
    fig.text(
        0.01,
        0.005,
        "Cell: the probability of the paper's move, the arm put at Table 4's states.  "
        "A behaviour: the readings with the same probabilities in these ten columns.\nIts "
        "label: the choices all its readings share ([n] readings; the force at the wrist, "
        "the ball itself and ρ0 = b r unless said); right: single steps with p > 0; "
        "blank: no reading without the virtual target.",
        fontsize=7,
    )
    fig.colorbar(im, ax=ax, fraction=0.025, pad=0.06, label="probability of the paper's move")
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    return save(fig, stem)
