"""``repro --help``, a mistyped command and ``repro plan``'s mistyped arguments answer
without importing the planners, the kernels, numpy, numba, scipy, matplotlib, PyBullet or
OMPL: only the named command's parser module is imported (:func:`repro.cli.build_parser`),
and ``plan``'s arguments are checked before the module that plans is."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

HEAVY = ("numpy", "numba", "scipy", "matplotlib", "pybullet", "ompl", "repro.kernels")
PLANNING = ("repro.planners.registry", "repro.runs.execute", "repro.world.analytic")

PROBE = """
import json, sys
from repro.cli import main
try:
    code = main({argv!r})
except SystemExit as exc:
    code = exc.code
print(json.dumps([code, sorted(m for m in sys.modules)]))
"""


def _modules(argv: list[str]) -> tuple[int, list[str]]:
    cmd = [sys.executable, "-c", PROBE.format(argv=argv)]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=True, cwd=REPO)
    code, modules = json.loads(out.stdout.strip().splitlines()[-1])
    return code, modules


def _heavy(modules: list[str]) -> list[str]:
    return [m for m in modules if m.split(".")[0] in HEAVY or m.startswith(HEAVY + PLANNING)]


@pytest.mark.parametrize(
    "argv, code",
    [
        (["--help"], 0),
        (["-h"], 0),
        ([], 2),  # a command is required
        (["nosuchcommand"], 2),
        (["plan", "paper-5.9"], 2),  # no such scenario
        (["plan", "paper-5.1", "--planner", "nosuch"], 2),
        (["plan", "paper-5.1", "--moved-joints", "2"], 2),  # another arm's option
        (["plan", "paper-5.1", "--out", "p.png"], 2),  # plan writes JSON
        (["plan", "scenarios/mbm/ur5/box/box-0001.toml", "--backend", "analytic"], 2),
        (["animate", "paper-5.9", "--out", "a.gif"], 2),
        (["animate", "scenarios/mbm/ur5/box/box-0001.toml", "--out", "a.gif"], 2),
        (["compare", "paper-5.9", "--out", "o"], 2),
        (["compare", "paper-5.1", "--planners", "improved,nosuch", "--out", "o"], 2),
        (["compare", "paper-5.1", "--seeds", "1-x", "--out", "o"], 2),
    ],
)
def test_help_and_mistyped_arguments_import_nothing_heavy(argv, code):
    got, modules = _modules(argv)
    assert got == code
    assert not _heavy(modules)


@pytest.mark.slow
def test_a_command_imports_what_it_needs():
    """``plan --help`` reads the catalogue alone; a plan whose arguments pass imports the
    planners and plans."""
    code, modules = _modules(["plan", "--help"])
    assert code == 0 and not _heavy(modules) and "repro.planners.catalogue" in modules
    code, modules = _modules(["plan", "paper-5.1", "--backend", "analytic"])
    assert code == 0 and "repro.planners.registry" in modules


def test_every_command_is_listed_and_registered():
    from repro.cli import build_parser
    from repro.cli.commands import HELP, MODULES

    assert set(HELP) == set(MODULES)
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert list(sub.choices) == list(MODULES)
    for name, parser in sub.choices.items():
        assert parser.format_help().startswith(f"usage: repro {name}")


def test_the_catalogue_is_the_registry():
    """The command line reads the light catalogue; the runs, the registry: the same
    planners in the same order, each described once, planning another arm where the
    catalogue says it does."""
    from repro.planners.catalogue import CATALOGUE, OMPL_ENTRIES
    from repro.planners.ompl import OMPL_PLANNERS
    from repro.planners.registry import PLANNERS

    assert list(PLANNERS) == list(CATALOGUE)
    for name, spec in PLANNERS.items():
        entry = CATALOGUE[name]
        assert (spec.description, spec.paper, spec.extra) == (
            entry.description,
            entry.paper,
            entry.extra,
        )
        assert (spec.arm is not None) == entry.arm, name
    assert [(p.name, p.cls, p.simplify) for p in OMPL_PLANNERS] == [
        (e.name, e.ompl_class, e.simplify) for e in OMPL_ENTRIES
    ]
