"""How soon a command answers when nothing needs compiling, for ``make bench``: the wall
time of a fresh process (Python's start-up, the imports, numba's start-up and the kernels
loaded from its cache all included), the median of :data:`RUNS` runs, beside its goal
(the plan's runs alternate with the floor's).
Measures and reports; asserts nothing.

* ``repro plan paper-5.1`` (as a user types it: PyBullet's world) with the kernels
  compiled in numba's cache (it caches no plan): goal at most :data:`PLAN_RATIO` times
  the floor;
* a mistyped scenario, ``repro plan paper-5.9``: its one-line error at most
  :data:`ERROR_GOAL` s;
* ``repro compare`` of 8 scenarios (the two built-in ones and six generated) x 3 planners
  x 5 seeds, run again with every plan in its results file: goal at most 2 s;
* ``python -c "import repro; repro.plan('paper-5.1')"``: goal at most 1 s;
* beside them the floor none of them can beat: a process that imports numba and calls one
  kernel from numba's cache.

The scenarios, results and the floor's kernel live in a temporary folder; the commands run
there, with their bytecode cached as in a user's environment: Python writes it (an inherited
``PYTHONDONTWRITEBYTECODE`` is dropped) into a cache in that folder
(``PYTHONPYCACHEPREFIX``), which each command's untimed first run fills, so no timed run
compiles a module's source (this package's, or numba's).  A run that printed the compile
notice is marked: it measured a compile, not a cached start.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..planners.extras import ompl_installed
from ..scenarios.generator import generate, to_toml

RUNS = 7
"""Timed runs per command (after one that is not timed); the plan's alternate with the
floor's, so that the two medians see the same machine."""
PLAN_RATIO = 1.5
"""A plan's goal, as a multiple of the floor."""
ERROR_GOAL = 0.5
"""A bad argument's one-line error's goal, s."""
SEEDS = "0-4"
"""The compare's seeds."""
GENERATED = (1, 1, 2, 2, 3, 3)
"""Balls of the compare's six generated scenarios (head-on family)."""
FLOOR = """\
import numba

@numba.njit(cache=True)
def twice(x):
    return 2 * x

twice(21)
"""
"""The floor: numba imported, one kernel loaded from its cache and called."""


@dataclass(frozen=True)
class Latency:
    """One command's median wall time against its goal (None: a floor, no goal), and the
    median processor time of the same runs (user and system, its children included: on a
    busy machine the wall time waits for a core, this does not), s; and whether a timed
    run compiled (printed the compile notice)."""

    what: str
    seconds: float
    goal: float | None
    cpu: float
    compiled: bool = False
    floor: float | None = None

    def row(self) -> str:
        if self.goal is None:
            verdict, goal = "floor", "–"
        else:
            verdict = "met" if self.seconds <= self.goal else "not met"
            goal = f"≤ {self.goal:.2f} s"
        if self.compiled:
            verdict += " (a run compiled: not a cached start)"
        ratio = "–" if self.floor is None else f"{self.seconds / self.floor:.2f}"
        return (
            f"| {self.what} | {self.seconds:.2f} s | {goal} | {ratio} | {verdict} | "
            f"{self.cpu:.2f} s |"
        )


TABLE_HEAD = (
    "| command (a fresh process) | wall, median | goal | ratio to floor | | processor time, "
    "median |\n|---|---|---|---|---|---|"
)
"""The head of the latency table (:meth:`Latency.row` its lines)."""


def repro_command() -> list[str]:
    """The ``repro`` console script beside this Python (``python -m repro.cli`` when there
    is none)."""
    script = Path(sys.executable).with_name("repro")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "repro.cli"]


def user_environment(folder: Path) -> dict[str, str]:
    """This process's environment, but with bytecode written and read from ``folder``'s
    ``pycache`` (:func:`latencies`' runs)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(folder / "pycache")
    return env


def wall(argv: list[str], cwd: Path, exits: tuple[int, ...] = (0, 1)) -> tuple[float, float, bool]:
    """Seconds ``argv`` took in ``cwd`` from start to exit, its processor seconds, and
    whether it compiled (said so on stderr); a command that exits with another code than
    ``exits`` (0, or 1: a plan that failed, still an answer) raises, naming it."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    out = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, env=user_environment(cwd))
    seconds = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    if out.returncode not in exits:
        raise RuntimeError(f"{' '.join(argv)} exited {out.returncode}: {out.stderr[-2000:]}")
    return seconds, cpu, "compiling the planning kernels" in out.stderr


def paired_walls(
    what: str, argv: list[str], floor_argv: list[str], cwd: Path, ratio: float
) -> tuple[Latency, Latency]:
    """The floor's and ``argv``'s :func:`wall`, each run once untimed, then :data:`RUNS`
    times in turn (floor, command, floor, ...): the floor's median and the command's, its
    goal ``ratio`` times the floor's."""
    wall(floor_argv, cwd)
    wall(argv, cwd)
    pairs = [(wall(floor_argv, cwd), wall(argv, cwd)) for _ in range(RUNS)]
    floors, commands = zip(*pairs, strict=True)
    floor = _median("python importing numba, one kernel from its cache", floors, None)
    return floor, _median(what, commands, ratio * floor.seconds, floor.seconds)


def _median(what: str, runs, goal: float | None, floor: float | None = None) -> Latency:
    """The :class:`Latency` of the :func:`wall` results ``runs``: their medians."""
    seconds, cpu, compiled = zip(*runs, strict=True)
    return Latency(
        what, statistics.median(seconds), goal, statistics.median(cpu), any(compiled), floor
    )


def median_wall(
    what: str,
    argv: list[str],
    cwd: Path,
    goal: float | None,
    floor: float | None = None,
    exits: tuple[int, ...] = (0, 1),
) -> Latency:
    """:func:`wall` of ``argv``: one run untimed, then the medians of :data:`RUNS`."""
    wall(argv, cwd, exits)
    return _median(what, [wall(argv, cwd, exits) for _ in range(RUNS)], goal, floor)


def compare_scenarios(folder: Path) -> list[str]:
    """The compare's eight scenarios: the built-in two and six generated ones written to
    ``folder`` (the same six every run)."""
    folder.mkdir(parents=True, exist_ok=True)
    specs = ["paper-5.1", "paper-5.2"]
    streams = np.random.SeedSequence(3205).spawn(len(GENERATED))
    for i, (balls, ss) in enumerate(zip(GENERATED, streams, strict=True)):
        scenario = generate(balls, np.random.default_rng(ss), f"latency-{i}", "head-on")[0]
        path = folder / f"latency-{i}.toml"
        path.write_text(to_toml(scenario), encoding="utf-8")
        specs.append(str(path))
    return specs


def compare_planners() -> str:
    """The compare's three planners: RRT-Connect the third when OMPL is installed."""
    return f"improved,baseline,{'rrtconnect' if ompl_installed() else 'improved-complete'}"


def latencies() -> list[Latency]:
    """The commands' wall times against their goals, and the floor."""
    repro = repro_command()
    with tempfile.TemporaryDirectory(prefix="repro-latency-") as tmp:
        here = Path(tmp)
        (here / "floor.py").write_text(FLOOR, encoding="utf-8")
        wall([sys.executable, "floor.py"], here)  # compiles the floor's kernel once
        floor, plan = paired_walls(
            f"`repro plan paper-5.1` (goal: {PLAN_RATIO:g} x the floor)",
            [*repro, "plan", "paper-5.1"],
            [sys.executable, "floor.py"],
            here,
            PLAN_RATIO,
        )
        f = floor.seconds
        error = median_wall(
            "`repro plan paper-5.9`: its one-line error (no such scenario)",
            [*repro, "plan", "paper-5.9"],
            here,
            ERROR_GOAL,
            f,
            exits=(2,),
        )
        specs = compare_scenarios(here / "scenarios")
        planners = compare_planners()
        args = ["compare", *specs, "--planners", planners, "--seeds", SEEDS]
        args += ["--out", str(here / "compare"), "--no-progress"]
        what = (
            f"`repro compare` again, {len(specs)} scenarios x {planners.replace(',', ', ')} "
            f"x seeds {SEEDS}, every plan cached"
        )
        compare = median_wall(what, [*repro, *args], here, 2.0, f)  # the untimed run plans
        api = median_wall(
            "`python -c \"import repro; repro.plan('paper-5.1')\"`",
            [sys.executable, "-c", "import repro; repro.plan('paper-5.1')"],
            here,
            1.0,
            f,
        )
    return [plan, error, compare, api, floor]
