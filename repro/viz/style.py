"""One style for every picture: Matplotlib on the Agg backend (no display), shared rcParams,
colours, deterministic PNG and PDF output written atomically."""

from __future__ import annotations

import io
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..atomic import write_bytes_atomic
from ..planners.catalogue import planner_names

IMPROVED_COLOUR = "#1f77b4"
BASELINE_COLOUR = "#ff7f0e"
PLANNER_PALETTE = (IMPROVED_COLOUR, BASELINE_COLOUR) + tuple(
    "#2ca02c #9467bd #8c564b #e377c2 #7f7f7f #bcbd22 #17becf "
    "#d62728 #000080 #ff00ff #b0e0e6 #000000 #0000ff #00ff00".split()
)
"""The planners' colours: the first 16 planners differ in colour alone.  Matplotlib's ten,
then six chosen, each in turn, as far as any of the named colours is from those before
(no light twin of a colour already taken: ``improved-complete`` and ``ompl-rrtstar`` were
two pinks, ``ompl-bkpiece`` and ``rrtconnect`` two greens)."""
MARKERS = ("o", "s", "^", "D", "v", "P", "X")
"""The planners' markers in line plots, cycled with the colours (16 and 7 are coprime: the
pair (colour, marker) differs for the first 112 planners)."""
LINESTYLES = ("-", "--", ":", "-.")
"""Line styles: solid for the first 16 planners, then dashed, dotted, dash-dotted."""
HATCHES = ("", "////", "....", "xxxx")
"""Bar hatches, as the line styles: none for the first 16 planners."""
STYLES = len(PLANNER_PALETTE) * len(MARKERS)
"""How many planners get styles that differ: 112."""


@dataclass(frozen=True)
class PlannerStyle:
    """How planner number ``index`` is drawn: its colour, marker (line plots), line style
    and bar hatch."""

    index: int
    colour: str
    marker: str
    line: str
    hatch: str

    @classmethod
    def of(cls, index: int) -> PlannerStyle:
        n = len(PLANNER_PALETTE)
        tier = (index // n) % len(LINESTYLES)
        colour = PLANNER_PALETTE[index % n]
        return cls(index, colour, MARKERS[index % len(MARKERS)], LINESTYLES[tier], HATCHES[tier])

    def line_kw(self) -> dict[str, str]:
        """Keyword arguments of ``Axes.plot`` or ``errorbar``."""
        return {"color": self.colour, "marker": self.marker, "ls": self.line}

    def bar_kw(self) -> dict[str, str]:
        """Keyword arguments of ``Axes.bar``."""
        return {"color": self.colour, "hatch": self.hatch, "edgecolor": "white"}


def planner_styles(names: Sequence[str]) -> dict[str, PlannerStyle]:
    """The styles of the planners ``names`` in one figure, different for up to
    :data:`STYLES` of them.  An installed planner (built-in first, then the plug-ins,
    :func:`~repro.planners.catalogue.planner_names`) has the style of its place in that
    list in every figure; a name no longer installed (a plug-in's old results) gets the
    first style from one chosen by its name that no other planner of the figure has."""
    known = {n: i for i, n in enumerate(planner_names())}
    out: dict[str, PlannerStyle] = {}
    taken = {known[n] % STYLES for n in names if n in known}
    for name in dict.fromkeys(names):
        if name in known:
            out[name] = PlannerStyle.of(known[name] % STYLES)
            continue
        i = len(known) + zlib.crc32(name.encode()) % STYLES
        while i % STYLES in taken and len(taken) < STYLES:
            i += 1
        taken.add(i % STYLES)
        out[name] = PlannerStyle.of(i % STYLES)
    return out


def planner_colour(name: str) -> str:
    """The colour of planner ``name`` (:func:`planner_styles`)."""
    return planner_styles([name])[name].colour


BALL_COLOURS = ("#4a78c2", "#2a9d8f", "#9b6bc2", "#c9a227", "#6c8a3c", "#b5651d")
"""Ball b's colour in every picture of a plan (cycled beyond six)."""
PATH_COLOUR = "#d62728"
"""The wrist centre's path."""
GOAL_COLOUR = "#d62728"
START_COLOUR = "#2ca02c"
APPROACH_COLOUR = "#e6007e"
"""The closest approach's gap and its label."""
START_POSE_RGBA = (0.24, 0.30, 0.42, 1.0)
"""The arm at the start: slate."""
END_POSE_RGBA = (0.95, 0.55, 0.15, 1.0)
"""The arm at the end: the orange of urdf/puma560.urdf's links."""
GHOST_RGBA = (0.80, 0.81, 0.84, 1.0)
"""The arm at intermediate steps: pale grey."""
APPROACH_POSE_RGBA = (0.96, 0.72, 0.86, 1.0)
"""The link that passes closest, at its closest approach: pale pink."""


def ball_colour(b: int) -> str:
    """The colour of ball ``b`` (0-based) in every picture of a plan."""
    return BALL_COLOURS[b % len(BALL_COLOURS)]


ARM_LIMITS = np.array([[-0.3, 0.9], [-0.7, 0.6], [-0.7, 0.9]])
"""The x, y, z ranges of the arm's 3-D views, m."""


def pyplot():
    """matplotlib.pyplot on the Agg backend with the project's rcParams."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(
        {
            "figure.dpi": 110,
            "savefig.dpi": 150,
            "font.size": 10,
            "axes.grid": True,
            "grid.alpha": 0.3,
            "legend.frameon": False,
        }
    )
    return plt


def save(fig, stem: Path, formats: Sequence[str] = ("png", "pdf")) -> list[Path]:
    """Write ``stem``.png and ``stem``.pdf atomically and close the figure."""
    plt = pyplot()
    out = [save_file(fig, Path(f"{stem}.{ext}"), ext, close=False) for ext in formats]
    plt.close(fig)
    return out


def save_file(fig, path: Path, fmt: str, close: bool = True) -> Path:
    """Write ``fig`` to ``path`` in format ``fmt`` (``png``, ``pdf``) atomically, tightly
    cropped, without a creation date; close the figure unless ``close`` is false."""
    plt = pyplot()
    buf = io.BytesIO()
    meta = {"CreationDate": None} if fmt == "pdf" else {}
    fig.savefig(buf, format=fmt, bbox_inches="tight", metadata=meta)
    write_bytes_atomic(path, buf.getvalue())
    if close:
        plt.close(fig)
    return path


def arm_axes(ax, lim: np.ndarray = ARM_LIMITS, view=(22, -58)) -> None:
    """Labels in metres, the arm's ranges at equal scale, and the view of Figs. 2 and 4."""
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_xlim(*lim[0])
    ax.set_ylim(*lim[1])
    ax.set_zlim(*lim[2])
    ax.set_box_aspect(lim[:, 1] - lim[:, 0])
    ax.view_init(*view)
