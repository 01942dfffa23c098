"""The planners with their code: each name of the catalogue (:mod:`.catalogue`) with its
solve functions and what it is.

Every planner has one signature, ``solve(world, problem, params, seed) -> PlanResult``
(:class:`~repro.planners.problem.Problem`, :class:`~repro.planners.params.PlannerParams`).
The command line builds its choices and checks its arguments from the light catalogue;
the runs, the sweeps, the benchmark and the report read this registry: the built-in
planners of :data:`PLANNERS`, then those other distributions register under the
entry-point group ``repro.planners`` (:mod:`repro.planners.plugins`), found by
:func:`~.catalogue.planner_names` and loaded by :func:`planner` in whatever process asks
for them (a Dask worker from its own installed distributions).
"""

from __future__ import annotations

import ast
import contextlib
import functools
import importlib.metadata as md
import sys
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from ..child import in_child
from ..errors import ReproError, did_you_mean
from ..world.arm_world import ArmWorld
from ..world.base import World
from .baseline import baseline_walk, plan_baseline
from .catalogue import (
    ALIASES,
    CATALOGUE,
    COMPLETE,
    LATTICE_ASTAR,
    RRTCONNECT,
    arm_planners,
    distribution,
    planner_names,
    plugin_points,
)
from .complete import fallback_planner, plan_complete_on_chain, plan_improved_complete
from .extras import EXTRAS, install_command, installed
from .improved import improved_walk, plan_improved
from .improved.invisible import invisible_ball
from .lattice_astar import plan_lattice_astar
from .lattice_walk import plan_on_chain
from .ompl import OMPL_PLANNERS, plan_ompl_arm
from .params import PlannerParams
from .plugins import PluginPlanner
from .problem import ArmProblem, ArmSettings, Problem
from .result import ArmPlan, PlanResult

Solve = Callable[[World, Problem, PlannerParams, int], PlanResult]
"""A planner on the PUMA560."""
ArmSolve = Callable[[ArmWorld, ArmProblem, PlannerParams, ArmSettings, int], ArmPlan]
"""A planner on another arm."""


@dataclass(frozen=True)
class PlannerSpec:
    """A planner: its name, solve function (the PUMA560's), one-line description, whether
    it is one of the paper's two methods, its solve function on another arm (``arm``;
    None: it plans the PUMA560 alone), the optional extra it needs (``None``: none) and
    the source files outside this package that its plans depend on (``sources``: a
    plug-in's modules; the package's own planning sources key every task already,
    :func:`repro.runs.task.code_hash`); for a plug-in, the distribution it comes from with
    its version (``version``, e.g. ``"my-planners 1.2"``; empty for the built-ins), which
    keys its tasks too; and, when its plans depend on which extras are installed,
    ``variant``: what it will run in this installation, keying its tasks."""

    name: str
    solve: Solve
    description: str
    paper: bool = False
    extra: str | None = None
    sources: tuple[Path, ...] = ()
    variant: Callable[[], str] | None = None
    version: str = ""
    arm: ArmSolve | None = None


def solve_lattice_astar(
    world: World, problem: Problem, params: PlannerParams, seed: int
) -> PlanResult:
    """:func:`~repro.planners.lattice_astar.plan_lattice_astar` with the cost and budget of
    ``params`` (``astar_cost``, ``astar_max_expansions``)."""
    try:
        result = plan_lattice_astar(
            world,
            problem,
            params,
            seed,
            cost=params.astar_cost,
            max_expansions=params.astar_max_expansions,
        )
    except ValueError as exc:  # a lattice too large for the memory bound
        raise ReproError(f"lattice-astar: {exc}") from None
    return result


OMPL_BY_NAME = {p.name: p for p in OMPL_PLANNERS}


def fallback_variant() -> str:
    """``improved-complete``'s variant: the fallback it queries here
    (:func:`~repro.planners.complete.fallback_planner`)."""
    return f"fallback={fallback_planner()}"


SOLVES: dict[str, tuple[Solve, ArmSolve | None]] = {
    "improved": (plan_improved, functools.partial(plan_on_chain, improved_walk, invisible_ball)),
    "baseline": (plan_baseline, functools.partial(plan_on_chain, baseline_walk, None)),
    **{p.name: (p, functools.partial(plan_ompl_arm, p)) for p in OMPL_PLANNERS},
    COMPLETE: (
        plan_improved_complete,
        functools.partial(plan_complete_on_chain, fallback=OMPL_BY_NAME[RRTCONNECT]),
    ),
    LATTICE_ASTAR: (solve_lattice_astar, None),
}
"""Each built-in planner's solve functions: on the PUMA560, and on another arm (None: it
plans the PUMA560 alone)."""

PLANNERS: dict[str, PlannerSpec] = {
    name: PlannerSpec(
        name,
        SOLVES[name][0],
        entry.description,
        paper=entry.paper,
        extra=entry.extra,
        variant=fallback_variant if name == COMPLETE else None,
        arm=SOLVES[name][1],
    )
    for name, entry in CATALOGUE.items()
}
"""Every built-in planner by name, in the order of :data:`~.catalogue.CATALOGUE`."""


def plan_arm(
    name: str,
    world: ArmWorld,
    problem: ArmProblem,
    params: PlannerParams,
    settings: ArmSettings,
    seed: int,
) -> ArmPlan:
    """Plan another arm's ``problem`` with the built-in planner ``name``
    (:data:`~.catalogue.ARM_PLANNERS`)."""
    solve = PLANNERS[arm_planners([name])[0]].arm
    assert solve is not None
    return solve(world, problem, params, settings, seed)


def planner(name: str) -> PlannerSpec:
    """The planner called ``name``, built in or a plug-in (loaded from its entry point the
    first time it is asked for); :class:`ReproError` naming the known ones otherwise (and
    ours, for OMPL's name of one of its planners)."""
    if name in PLANNERS:
        return PLANNERS[name]
    points = plugin_points()
    if name not in points:
        hint = f"did you mean {ALIASES[name]} (OMPL's {name})? " if name in ALIASES else ""
        hint = hint or did_you_mean(name, planner_names())
        raise ReproError(f"unknown planner {name!r}; {hint}use one of {', '.join(planner_names())}")
    return _load_plugin(points[name])


def _package_files(folder: Path) -> list[Path]:
    """Every ``.py`` file under the package ``folder`` (caches left out), resolved."""
    files = {p.resolve() for p in folder.rglob("*.py")}
    return sorted(p for p in files if "__pycache__" not in p.parts)


def _dist_versions(top: str, dists: dict[str, list[str]]) -> set[str]:
    """``name==version`` of the installed distributions that provide module ``top``."""
    out = set()
    for dist in dists.get(top, ()):
        with contextlib.suppress(md.PackageNotFoundError):
            out.add(f"{dist}=={md.version(dist)}")
    return out


def _module_sources(module: str) -> tuple[Path, ...]:
    """The source files of the (imported) ``module``'s top-level package: every ``.py``
    file under its folder, or the module's own file."""
    top = sys.modules.get(module.split(".")[0]) or sys.modules.get(module)
    folders = list(getattr(top, "__path__", ()) or ())
    if folders:
        return tuple(sorted({p for f in folders for p in _package_files(Path(f))}))
    file = getattr(top, "__file__", None)
    return (Path(file).resolve(),) if file else ()


@functools.cache
def _load_plugin(ep: md.EntryPoint) -> PlannerSpec:
    """The :class:`PlannerSpec` of the plug-in registered by ``ep``: its object (a solve
    callable or a PlannerSpec) wrapped as a :class:`~repro.planners.plugins.PluginPlanner`,
    keyed by its package's source files and its distribution's version."""
    where = f"plug-in planner {ep.name!r} ({ep.value}, distribution {distribution(ep)})"
    tried = in_child(functools.partial(_try_import, ep), IMPORT_TIME_LIMIT)
    if not tried.returned:
        how = "did not finish" if tried.timed_out else f"ended the process ({tried.why})"
        raise ReproError(
            f"{where}: cannot load: its import {how} within {IMPORT_TIME_LIMIT:g} s "
            "(tried in a process of its own)"
        )
    already = set(sys.modules)
    try:
        obj = ep.load()
    except SystemExit as exc:  # its import ends the process: not a planner
        raise ReproError(f"{where}: cannot load: its import calls sys.exit({exc.code!r})") from None
    except Exception as exc:  # whatever the plug-in's import raises
        raise ReproError(f"{where}: cannot load: {type(exc).__name__}: {exc}") from None
    imported, versions = _imported_sources(set(sys.modules) - already)
    own = (*_module_sources(ep.module), *imported)
    later, later_versions = _lazy_sources(own)  # what its functions import when they run
    sources = tuple(dict.fromkeys((*own, *later)))
    versions = tuple(sorted({*versions, *later_versions}))
    if isinstance(obj, PlannerSpec):
        solve, text, extra = obj.solve, obj.description, obj.extra
        sources = tuple(dict.fromkeys((*sources, *(Path(p).resolve() for p in obj.sources))))
    elif callable(obj):
        doc = (getattr(obj, "__doc__", None) or "").strip()
        solve, text, extra = obj, doc.splitlines()[0] if doc else "", None
    else:
        raise ReproError(f"{where}: is a {type(obj).__name__}, not a solve function or PlannerSpec")
    return PlannerSpec(
        ep.name,
        PluginPlanner(ep.name, solve),
        text or f"plug-in from {distribution(ep)}",
        extra=extra if extra in EXTRAS else None,
        sources=sources,
        version=" ".join((distribution(ep), ep.value, *versions)),
    )


IMPORT_TIME_LIMIT = 60.0
"""Seconds a plug-in's import may take (it is tried in a child process first, so that one
that hangs or ends the process names itself instead of taking the run with it)."""


def _try_import(ep: md.EntryPoint) -> bool:
    """Import ``ep``'s object (in a child process): True, or the exception it raised,
    which the parent then meets again and names."""
    try:
        ep.load()
    except BaseException:  # noqa: BLE001 - the parent's own import reports it
        return False
    return True


def _imported_sources(names: set[str]) -> tuple[tuple[Path, ...], tuple[str, ...]]:
    """What the modules a plug-in's import brought in (``names``) contribute to its key:
    the files of those outside the standard library, this package and any installed
    distribution (sibling modules on the path), and the name and version of the installed
    distributions among them."""
    files: list[Path] = []
    versions: set[str] = set()
    dists = md.packages_distributions()
    for name in sorted(names):
        top = name.split(".")[0]
        if top in sys.stdlib_module_names or top == "repro":
            continue
        if top in dists:
            versions |= _dist_versions(top, dists)
            continue
        file = getattr(sys.modules.get(name), "__file__", None)
        if file and file.endswith(".py"):
            files.append(Path(file).resolve())
    return tuple(files), tuple(sorted(versions))


LAZY_SCAN_LIMIT = 500
"""At most this many source files are read for the imports a plug-in makes when it runs."""


def _lazy_sources(files: Iterable[Path]) -> tuple[tuple[Path, ...], tuple[str, ...]]:
    """The files and distribution versions of the modules that ``files`` import anywhere
    (an ``import`` inside ``solve`` too), found by reading their source, not by running
    it: a helper module a plug-in imports only when it plans keys its tasks as one it
    imports at load time does.  Modules that cannot be found without importing them are
    left to the load-time key; a name built at run time (``importlib.import_module(x)``)
    cannot be seen."""
    seen: set[Path] = set()
    queue = [Path(f) for f in files]
    out: list[Path] = []
    versions: set[str] = set()
    dists = md.packages_distributions()
    while queue and len(seen) < LAZY_SCAN_LIMIT:
        file = queue.pop()
        if file in seen or file.suffix != ".py":
            continue
        seen.add(file)
        for name in _imports_in(file):
            top = name.split(".")[0]
            if top in sys.stdlib_module_names or top == "repro" or not top:
                continue
            if top in dists:
                versions |= _dist_versions(top, dists)
                continue
            for origin in _find_sources(name, file.parent):
                if origin not in seen:
                    out.append(origin)
                    queue.append(origin)
    return tuple(dict.fromkeys(out)), tuple(sorted(versions))


def _imports_in(file: Path) -> list[str]:
    """The module names ``file`` imports, in any scope (absolute imports; a relative one
    is its package's, already keyed)."""
    try:
        tree = ast.parse(file.read_text(encoding="utf-8", errors="replace"))
    except (OSError, SyntaxError, ValueError, RecursionError):
        return []
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.append(node.module)
    return names


def _find_sources(name: str, beside: Path) -> list[Path]:
    """The source files of module ``name``'s top-level module or package (every ``.py``
    in it), found beside the importing file or on ``sys.path`` without importing it;
    none when it is not plain source."""
    top = name.split(".")[0]
    for folder in [beside, *map(Path, filter(None, sys.path))]:
        if (folder / f"{top}.py").is_file():
            return [(folder / f"{top}.py").resolve()]
        if (folder / top / "__init__.py").is_file():
            return _package_files(folder / top)
    return []


def require(names: Iterable[str]) -> None:
    """Check, before any work, that the optional extras the planners ``names`` need are
    installed; :class:`ReproError` naming the first missing extra and how to install it
    otherwise.  Unknown names are left to :func:`planner` (a task names one when it runs)."""
    for name in dict.fromkeys(names):
        spec = PLANNERS.get(name) or (planner(name) if name in plugin_points() else None)
        extra = spec.extra if spec else None
        if extra and not installed(extra):
            raise ReproError(
                f"planner {name!r} needs the optional extra [{extra}]: "
                f"{install_command(extra)} (package {EXTRAS[extra]})"
            )
