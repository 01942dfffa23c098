"""Seeded generator of comparison scenarios for Tables 5-7, in the families of
:mod:`.families` (``paper-like``, from which Tables 5-7 come, and ``head-on``).

Scenario i of a table's set gets its own stream ``SeedSequence([seed, lo, hi]).spawn(n)[i]``
(lo, hi: that table's ball counts), so the same seed gives the same files, byte for byte.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..atomic import write_text_atomic
from ..errors import ReproError
from ..planners.params import PlannerParams
from ..robot.ik import reach
from ..robot.kinematics import wrist_centre
from ..robot.model import PUMA560
from ..world.obstacles import Ball
from .families import FAMILIES, TABLE_FAMILY, Family, Settings
from .load import parse_scenario
from .model import T0, Scenario

MAX_COUNT = 1000
"""Most scenarios one call writes (``--count``): a set for a study, written in minutes at
worst; more is almost surely a typo."""

MAX_BALLS = {"paper-like": 12, "head-on": 5}
"""Most balls per generated scenario (``--balls``), by family: the counts the generator
meets quickly.  Measured on one core, a paper-like scenario of 12 balls takes 0.2 s
(median; at most 1.5 s over 40 seeds) and one of 15 up to 4 s; a head-on one of 5 balls
0.6 s (at most 1.5 s over 20 seeds, the benchmark's largest count) and one of 6 up to 23 s,
with a retry budget (``max_tries`` goals times 50 proposals per ball) that grows to many
minutes before it gives up."""

NAME_PREFIX = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,63}")
"""A name prefix of random scenarios: it starts their names and their file names."""


def family(name: str) -> Family:
    """The family called ``name``; an unknown name is a :class:`ReproError`."""
    if name not in FAMILIES:
        raise ReproError(f"unknown scenario family {name!r}; use one of {', '.join(FAMILIES)}")
    return FAMILIES[name]


def _goal(rng: np.random.Generator, s: Settings) -> np.ndarray:
    x0 = wrist_centre(np.zeros(3))
    for _ in range(s.max_tries):
        lo, hi = np.array(s.goal_joint_ranges).T
        q = rng.uniform(np.maximum(lo, PUMA560.lower[:3]), np.minimum(hi, PUMA560.upper[:3]))
        g = wrist_centre(q)
        if s.min_goal_distance <= np.linalg.norm(g - x0) <= s.max_goal_distance:
            return q
    raise ReproError("generator: no goal found; relax the goal distance range")


def satisfies(scenario: Scenario, q_goal: np.ndarray | None, fam: str) -> list[str]:
    """The constraints of family ``fam`` a scenario breaks (empty when it is fine)."""
    f = family(fam)
    return f.problems(scenario, q_goal, f.settings, PlannerParams())


def generate(
    n_balls: int, rng: np.random.Generator, name: str, fam: str
) -> tuple[Scenario, np.ndarray]:
    """One scenario of family ``fam`` with ``n_balls`` balls; returns it with its goal
    configuration."""
    f = family(fam)
    s, params = f.settings, PlannerParams()
    x0 = wrist_centre(np.zeros(3))
    for _ in range(s.max_tries):
        q_goal = _goal(rng, s)
        goal = wrist_centre(q_goal)
        balls: list[Ball] = []
        for _ in range(50 * n_balls):
            if len(balls) == n_balls:
                break
            c, r = f.propose(rng, x0, goal, s)
            cand = Scenario(name, tuple(goal), T0, tuple(balls) + (Ball(tuple(c), r),))
            if not f.problems(cand, q_goal, s, params):
                balls.append(Ball(tuple(float(v) for v in np.round(c, 4)), round(r, 4)))
        if len(balls) == n_balls:
            sc = Scenario(name, tuple(float(v) for v in np.round(goal, 4)), T0, tuple(balls))
            # the goal as written, rounded, may have slipped out of reach (inside the
            # shoulder offset of joint 1's axis): the file's validator would refuse it
            if not f.problems(sc, q_goal, s, params) and reach(sc.goal).reachable:
                return sc, q_goal
    raise ReproError(f"generator: could not place {n_balls} balls; relax the settings")


def to_toml(scenario: Scenario, comment: str = "") -> str:
    """The scenario as TOML text in the documented format."""

    def vec(v) -> str:
        return "[" + ", ".join(f"{x:.4f}" for x in v) + "]"

    lines = [f"# {comment}"] if comment else []
    lines += [
        f'name = "{scenario.name}"',
        f"goal = {vec(scenario.goal)}",
        f"start = {vec(scenario.start)}",
    ]
    for b in scenario.obstacles:
        lines += ["", "[[obstacles]]", f"center = {vec(b.center)}", f"radius = {b.radius:.4f}"]
    return "\n".join(lines) + "\n"


TABLE_SETS = {"table5": (1, 1), "table6": (2, 2), "table7": (3, 4)}
"""Balls per scenario for each table: (fewest, most); Table 7 alternates 3 and 4."""


def check_request(count: int, fam: str, n_balls: int | None = None) -> None:
    """Refuse, before any work, a count of scenarios or of balls outside the documented
    ranges (:data:`MAX_COUNT`, :data:`MAX_BALLS`), naming the option to change."""
    family(fam)
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_COUNT:
        raise ReproError(f"--count: give a whole number from 1 to {MAX_COUNT}, got {count!r}")
    top = MAX_BALLS[fam]
    if n_balls is not None and (
        isinstance(n_balls, bool) or not isinstance(n_balls, int) or not 1 <= n_balls <= top
    ):
        raise ReproError(
            f"--balls: the {fam} family takes 1 to {top} balls per scenario (more cannot be "
            f"placed quickly), got {n_balls!r}"
        )


def set_name(table: str, fam: str) -> str:
    """The scenario-name prefix of a table's set: ``table5`` for the tables' own family,
    ``head-on-table5`` for another."""
    return table if fam == TABLE_FAMILY else f"{fam}-{table}"


def write_set(
    folder: Path,
    table: str,
    count: int,
    seed: int,
    fam: str = TABLE_FAMILY,
    on_write: Callable[[Path], None] | None = None,
) -> list[Path]:
    """Write ``count`` scenarios of family ``fam`` for ``table`` (table5/6/7) into
    ``folder``; return paths (``on_write`` is called with each as it is written)."""
    if table not in TABLE_SETS:
        raise ReproError(f"unknown set {table!r}; use one of {', '.join(TABLE_SETS)}")
    check_request(count, fam)
    lo, hi = TABLE_SETS[table]
    # each table gets its own entropy, each scenario its own spawned stream
    streams = np.random.SeedSequence([seed, lo, hi]).spawn(count)
    paths = []
    for i, ss in enumerate(streams, start=1):
        n = lo if lo == hi else (lo if i % 2 else hi)
        name = f"{set_name(table, fam)}-s{i}"
        sc, _ = generate(n, np.random.default_rng(ss), name, fam)
        how = f"repro scenarios {table} --family {fam} --seed {seed}"
        text = to_toml(sc, f"generated by `{how}`, scenario {i}")
        parse_scenario(text, name)  # the loader's own validation must accept it
        path = Path(folder) / f"s{i}.toml"
        write_text_atomic(path, text)
        paths.append(path)
        if on_write:
            on_write(path)
    return paths


def write_random(
    folder: Path,
    n_balls: int,
    count: int,
    seed: int,
    prefix: str,
    fam: str = TABLE_FAMILY,
    on_write: Callable[[Path], None] | None = None,
) -> list[Path]:
    """``count`` scenarios of family ``fam`` with ``n_balls`` balls each, for users' own
    studies (``on_write`` is called with each path as it is written)."""
    check_request(count, fam, n_balls)
    if not isinstance(prefix, str) or not NAME_PREFIX.fullmatch(prefix):
        raise ReproError(
            f"--prefix {prefix!r}: use 1 to 64 letters, digits, '.', '_' or '-', starting "
            "with a letter or digit"
        )
    streams = np.random.SeedSequence(seed).spawn(count)
    paths = []
    for i, ss in enumerate(streams, start=1):
        name = f"{prefix}-{n_balls}b-s{i}"
        sc, _ = generate(n_balls, np.random.default_rng(ss), name, fam)
        path = Path(folder) / f"{name}.toml"
        comment = f"family {fam}, generated with seed {seed}, scenario {i}"
        write_text_atomic(path, to_toml(sc, comment))
        paths.append(path)
        if on_write:
            on_write(path)
    return paths
