"""The planners as a light list: each built-in planner's name, description and what it is,
OMPL's own names of its planners, and the plug-ins installed, read without importing any
planner's code (nor numpy, numba or OMPL).

The command line builds its parsers and checks its arguments from this list, so that a
mistyped argument is answered before anything heavy is imported; :mod:`.registry` gives
each name here its solve functions, in the same order (a test holds the two to each
other)."""

from __future__ import annotations

import functools
import importlib.metadata as md
import sys
from dataclasses import dataclass

from ..errors import ReproError, did_you_mean
from .extras import ompl_installed

GROUP = "repro.planners"
"""The entry-point group a plug-in planner registers under."""


@dataclass(frozen=True)
class Entry:
    """A built-in planner: its name, one-line description, whether it is one of the paper's
    two methods, the optional extra it needs (None: none), whether it plans other arms than
    the PUMA560 (``arm``), and for one of OMPL's the ``ompl.geometric`` class and whether
    OMPL's path simplification follows the query."""

    name: str
    description: str
    paper: bool = False
    extra: str | None = None
    arm: bool = True
    ompl_class: str = ""
    simplify: bool = False


def _ompl(name: str, cls: str, description: str, simplify: bool = False) -> Entry:
    return Entry(name, description, extra="ompl", ompl_class=cls, simplify=simplify)


RRTCONNECT = "rrtconnect"
"""OMPL's RRT-Connect, the fallback of ``improved-complete`` where OMPL is installed."""
COMPLETE = "improved-complete"
"""The improved planner with a complete fallback."""
LATTICE_ASTAR = "lattice-astar"
"""The optimal path on the paper's lattice, the yardstick."""

OMPL_ENTRIES = (
    _ompl(RRTCONNECT, "RRTConnect", "OMPL's RRT-Connect (bidirectional RRT)"),
    _ompl(
        "rrtconnect-simplify",
        "RRTConnect",
        "RRT-Connect followed by OMPL's path simplification",
        simplify=True,
    ),
    _ompl("ompl-rrt", "RRT", "OMPL's RRT (one tree, goal bias 0.05)"),
    _ompl("ompl-rrtstar", "RRTstar", "OMPL's RRT*, first solution"),
    _ompl("ompl-informed-rrtstar", "InformedRRTstar", "OMPL's Informed RRT*, first solution"),
    _ompl("ompl-sorrtstar", "SORRTstar", "OMPL's Sorting RRT*, first solution"),
    _ompl("ompl-bitstar", "BITstar", "OMPL's BIT* (batch informed trees), first solution"),
    _ompl("ompl-kpiece", "KPIECE1", "OMPL's KPIECE (projection-cell exploration)"),
    _ompl("ompl-bkpiece", "BKPIECE1", "OMPL's bidirectional KPIECE"),
    _ompl("ompl-lbkpiece", "LBKPIECE1", "OMPL's lazy bidirectional KPIECE"),
    _ompl("ompl-fmt", "FMT", "OMPL's FMT* (fast marching tree, 1000 samples)"),
)
"""The OMPL planners offered, RRT-Connect first."""

CATALOGUE: dict[str, Entry] = {
    e.name: e
    for e in (
        Entry(
            "improved",
            "the paper's method (Sec. 4.2-4.3): dynamic virtual target, variable rho0, "
            "invisible obstacle, BQGA + RRT extreme-point jump-out",
            paper=True,
        ),
        Entry("baseline", "the commonly used APF+RRT method (Sec. 5.3)", paper=True),
        *OMPL_ENTRIES,
        Entry(
            COMPLETE,
            "the improved method, and RRT-Connect (without OMPL: the lattice A*) from where "
            "its jump-out fails to escape (not in the paper; on another arm RRT-Connect to "
            "the goal from that trap, or where its walk fails)",
        ),
        Entry(
            LATTICE_ASTAR,
            "the optimal path on the paper's λ-lattice (A*), the yardstick",
            arm=False,
        ),
    )
}
"""Every built-in planner by name: the paper's two first, OMPL's (RRT-Connect first), then
the improved one with its complete fallback and the lattice A* (last, so that the planners
before them keep their figure styles, :func:`repro.viz.style.planner_styles`)."""

PAPER_PLANNERS = tuple(name for name, e in CATALOGUE.items() if e.paper)
"""The paper's two methods, improved first: ("improved", "baseline")."""
ARM_PLANNERS = (
    *PAPER_PLANNERS,
    COMPLETE,
    *(name for name, e in CATALOGUE.items() if e.arm and e.extra == "ompl"),
)
"""The built-in planners of another arm, in the order its studies list them (the lattice
A* plans the PUMA560 alone)."""


def _aliases() -> dict[str, str]:
    """OMPL's own names of its planners (``RRTConnect``, ``rrtconnect``'s class; lower
    case; with our ``ompl-`` prefix) and ``rrt-connect``, each for our name."""
    out = {"rrt-connect": RRTCONNECT}
    for e in OMPL_ENTRIES:
        if not e.simplify:
            for alias in (e.ompl_class, e.ompl_class.lower(), f"ompl-{e.ompl_class.lower()}"):
                out.setdefault(alias, e.name)
    return {alias: name for alias, name in out.items() if alias != name}


ALIASES = _aliases()
"""Names a user may type for an OMPL planner, each with ours (``repro plan --planner
RRTConnect`` plans ``rrtconnect``)."""


def canonical(name: str) -> str:
    """Our name of the planner ``name`` names (an alias of :data:`ALIASES`, or itself)."""
    return name if name in CATALOGUE else ALIASES.get(name, name)


def arm_planners(requested: list[str] | None = None) -> list[str]:
    """``requested`` validated as another arm's built-in planners, each by our name (OMPL's
    names, :data:`ALIASES`, are taken for ours) and once (default: every one, OMPL's only
    when installed)."""
    if requested is None:
        return [n for n in ARM_PLANNERS if CATALOGUE[n].extra is None or ompl_installed()]
    names = [canonical(name) for name in requested]
    for given, name in zip(requested, names, strict=True):
        if name not in ARM_PLANNERS:
            hint = did_you_mean(given, ARM_PLANNERS)
            raise ReproError(
                f"unknown arm planner {given!r}; {hint}use one of {', '.join(ARM_PLANNERS)}"
            )
        if names.count(name) > 1:
            raise ReproError(f"planner {name!r} is given twice (a planner plans once)")
    return names


def planner_names() -> tuple[str, ...]:
    """Every planner's name: the built-in ones of :data:`CATALOGUE`, then the plug-ins'
    (entry-point group ``repro.planners``) in the order of their names."""
    return (*CATALOGUE, *plugin_points())


def plugin_names() -> tuple[str, ...]:
    """The names of the plug-in planners installed in this environment."""
    return tuple(plugin_points())


@functools.cache
def plugin_points() -> dict[str, md.EntryPoint]:
    """The installed entry points of group ``repro.planners`` by name (the first one found
    where a distribution is seen twice on the path); one that takes a built-in planner's
    name, or a name another distribution registered first, is left out with a warning."""
    out: dict[str, md.EntryPoint] = {}
    for ep in sorted(md.entry_points(group=GROUP), key=lambda e: e.name):
        what = f"the plug-in planner {ep.name!r} ({ep.value}, distribution {distribution(ep)})"
        if ep.name in CATALOGUE:
            _warn(
                f"{what} takes the name of a built-in planner and is left out; rename its "
                f"entry point in group {GROUP}"
            )
        elif ep.name in out and out[ep.name].value != ep.value:
            first = out[ep.name]
            _warn(
                f"{what} is left out: {first.value} (distribution {distribution(first)}) "
                "registers the same name first on the path; rename one of them"
            )
        else:
            out.setdefault(ep.name, ep)
    return out


def _warn(text: str) -> None:
    """A one-line warning on stderr (the entry points are read once per process, so it is
    given once)."""
    print(f"repro: warning: {text}", file=sys.stderr)


def distribution(ep: md.EntryPoint) -> str:
    """The name and version of the distribution that registers ``ep``."""
    dist = ep.dist
    if dist is None:
        return "unknown 0"
    return f"{dist.metadata['Name'] or dist.name} {dist.version}"
