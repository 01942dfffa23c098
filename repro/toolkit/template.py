"""``repro plugin new NAME``: the files of a plug-in planner's distribution, ready to
install (``pip install -e NAME``) and run (``repro compare ... --planners improved,NAME``).

The planner it writes is a small RRT on the toolkit (:mod:`repro.toolkit`): a tree grown
from the start towards uniform samples and, one time in ten, towards a goal configuration,
joined to the goal when a straight move there is free, the path then shortened.  It is a
starting point to edit, not a tuned planner.
"""

from __future__ import annotations

import keyword
import os
import re
import shutil
from pathlib import Path

from ..atomic import shown, write_text_atomic
from ..errors import ReproError

NAME = re.compile(r"[a-z][a-z0-9]*(-[a-z0-9]+)*")
"""A plug-in's name: lower-case letters and digits, words joined by single hyphens."""
MAX_NAME = 64
"""The longest plug-in name, characters (its module's file name adds 11: a name of 246
once left a half-written folder behind a "File name too long")."""

PYPROJECT = """\
[build-system]
requires = ["setuptools>=64"]
build-backend = "setuptools.build_meta"

[project]
name = "repro-{name}"
version = "0.1.0"
description = "The {name} planner, a plug-in of repro"
requires-python = ">=3.11"
# repro itself is the host, not a dependency: install this into repro's environment
dependencies = ["numpy"]

[project.entry-points."repro.planners"]
{name} = "{module}:solve"

[tool.setuptools]
py-modules = ["{module}"]
"""

MODULE = '''\
"""The {name} planner: a plug-in of repro (entry point ``{name}`` of the group
``repro.planners``).

A small RRT on repro's toolkit: grow a tree from the start towards uniform samples within
the joint limits (one time in ten towards a goal configuration), join it to a goal
configuration as soon as a straight move there is free, then shorten the path.  Every
collision question goes through ``query.checker`` (via the toolkit), so the plan's checks
are counted; the path is judged by repro, never trusted.
"""

import numpy as np

from repro import toolkit

STEP = 0.3
"""The longest move the tree makes towards a sample, rad (in each joint)."""
ITERATIONS = 3000
"""Samples drawn before the planner gives up."""
GOAL_BIAS = 0.1
"""The share of samples that are a goal configuration."""


def solve(world, query, params, seed):
    """A path (a list of configurations of ``query.joints`` joints, rad: the PUMA560's
    joints 1-3, another arm's every joint) from ``query.start`` to one of
    ``query.goal_configurations``, or None.  ``world`` and ``params`` are not needed
    here; ``seed`` seeds the only random stream."""
    rng = np.random.default_rng(seed)
    goals = list(query.goal_configurations)
    if not goals:
        return None  # no inverse-kinematics solution free of the obstacles
    sample = toolkit.sample_fn(query, rng)
    free = toolkit.motion_fn(query)
    start = toolkit.configuration(query, query.start)
    nodes, parent = [start], [-1]
    for _ in range(ITERATIONS):
        target = goals[rng.integers(len(goals))] if rng.random() < GOAL_BIAS else sample()
        near = int(np.argmin(np.max(np.abs(np.asarray(nodes) - target), axis=1)))
        move = target - nodes[near]
        new = nodes[near] + move * min(1.0, STEP / max(np.max(np.abs(move)), 1e-12))
        if not free(nodes[near], new):
            continue
        nodes.append(new)
        parent.append(near)
        for g in goals:
            if free(new, g):
                path = [g]
                i = len(nodes) - 1
                while i >= 0:
                    path.append(nodes[i])
                    i = parent[i]
                return toolkit.shortcut(path[::-1], query, rng)
    return None
'''

README = """\
# {name}: a planner plug-in of repro

Install it into the environment repro runs in, then use it as any planner:

    pip install -e {folder}
    repro plan paper-5.2 --planner {name}
    repro plan scenarios/mbm/ur5/box/box-0001.toml --planner {name}
    repro compare paper-5.1 paper-5.2 --planners improved,{name} --seeds 0-4 --out c

`{module}.py` holds the planner; `solve(world, query, params, seed)` returns a joint path
(on the PUMA560 3 or 6 joints a state, on another arm every joint; rad).  Build it from
`repro.toolkit` (a sampler within the joint limits, interpolation, collision and motion
checks that include the limits, a shortcut smoother), all on the counted checker
`query.checker`.  repro judges the path (limits,
exact motion validation, the goal tolerance) and measures it as every planner's.  A
change to this file, or to a module it imports, makes repro plan again.
"""


def module_name(name: str) -> str:
    """The Python module of plug-in ``name``: its words joined by underscores."""
    return name.replace("-", "_") + "_planner"


def check_name(name: str, taken: tuple[str, ...]) -> None:
    """Refuse a plug-in name that is not lower-case words joined by hyphens, or that a
    planner (``taken``) already has."""
    if not NAME.fullmatch(name):
        raise ReproError(
            f"plug-in name {shown(name)[:80]}: give lower-case letters and digits, words "
            "joined by single hyphens (e.g. my-rrt)"
        )
    if len(name) > MAX_NAME:
        raise ReproError(
            f"plug-in name {name[:20]}...: {len(name)} characters; give at most {MAX_NAME}"
        )
    if name in taken:
        raise ReproError(f"plug-in name {name!r}: a planner of that name exists; pick another")
    if keyword.iskeyword(module_name(name)):
        raise ReproError(f"plug-in name {name!r}: its module name is a Python keyword")


def write_template(folder: Path, name: str) -> list[Path]:
    """The distribution of plug-in ``name`` in ``folder`` (created; refused when it exists
    and is not empty): pyproject.toml, the planner's module and a README."""
    folder = Path(folder)
    if folder.exists() and (not folder.is_dir() or any(folder.iterdir())):
        raise ReproError(f"{shown(folder)}: exists and is not an empty folder; give a new one")
    module = module_name(name)
    fill = {"name": name, "module": module, "folder": str(folder)}
    files = {
        folder / "pyproject.toml": PYPROJECT.format(**fill),
        folder / f"{module}.py": MODULE.format(**fill),
        folder / "README.md": README.format(**fill),
    }
    existed = folder.exists()
    try:
        if existed:  # an empty folder (``.``, say): written in place, undone on failure
            for path, text in files.items():
                write_text_atomic(path, text)
        else:  # written into a sibling folder, then moved in whole
            folder.parent.mkdir(parents=True, exist_ok=True)
            staging = folder.parent / f".{folder.name[:100]}.new-{os.getpid()}"
            staging.mkdir()
            try:
                for path, text in files.items():
                    write_text_atomic(staging / path.name, text)
                os.replace(staging, folder)
            finally:
                shutil.rmtree(staging, ignore_errors=True)
    except OSError as exc:
        if existed:
            for path in files:
                path.unlink(missing_ok=True)
        why = exc.strerror or str(exc)
        raise ReproError(f"{shown(folder)}: cannot write the plug-in there: {why}") from None
    return list(files)
