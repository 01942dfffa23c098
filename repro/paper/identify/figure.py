"""The heat map of ``repro identify``: the most likely readings against the transitions, the
probability of the paper's move in each cell."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from ...viz.style import pyplot, save
from .run import RANKED, Identification, distinct_top
from .space import text
from .states import JUMPS

SHOWN = 30
"""Distinct readings shown (the first of each distinct probability vector), best first."""


def heatmap(ident: Identification, stem: Path) -> list[Path]:
    """``stem``.png and .pdf: the best :data:`SHOWN` readings x the ranked transitions."""
    plt = pyplot()
    rows = distinct_top(ident.ranked, SHOWN)
    ties = Counter(s.key() for s in ident.ranked)
    names = [t.name for t in RANKED]
    P = np.array([[s.outcomes[n].probability for n in names] for s in rows])
    lattice = [t.name for t in JUMPS]
    J = np.array(
        [[float(s.lattice[n].hit) if s.lattice else np.nan for n in lattice] for s in rows]
    )
    P = np.ma.masked_invalid(np.hstack([P, J]))
    names = names + [f"{n} lattice" for n in lattice]
    fig, ax = plt.subplots(figsize=(12, 0.28 * len(rows) + 2.2))
    im = ax.imshow(P, vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
    ax.set_xticks(range(len(names)), names, rotation=45, ha="right")
    labels = [f"{text(s.overrides)} (+{ties[s.key()] - 1} tied)" for s in rows]
    ax.set_yticks(range(len(rows)), labels, fontsize=6)
    ax.grid(False)
    ax.set_xlabel("transition (Table 4 rows)")
    ax.set_title(
        f"probability of the paper's move, teacher-forced at Table 4's states: the {len(rows)} "
        f"best distinct readings of {len(ident.ranked)}\n"
        "(jump-out columns: 1 if the paper's move is BQGA's optimum on the lattice; blank: "
        "virtual target on)",
        fontsize=9,
    )
    fig.colorbar(im, ax=ax, fraction=0.03, pad=0.02, label="probability")
    fig.tight_layout()
    return save(fig, stem)
