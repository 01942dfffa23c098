"""``repro --help`` and a mistyped command answer without importing the planners, the
kernels, numba, scipy, matplotlib, PyBullet or OMPL: only the named command's module is
imported (:func:`repro.cli.build_parser`)."""

import json
import subprocess
import sys

import pytest

HEAVY = ("numba", "scipy", "matplotlib", "pybullet", "ompl", "repro.kernels", "repro.planners")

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
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=True)
    code, modules = json.loads(out.stdout.strip().splitlines()[-1])
    return code, modules


@pytest.mark.parametrize("argv", [["--help"], [], ["nosuchcommand"], ["-h"]])
def test_top_level_help_and_errors_import_nothing_heavy(argv):
    code, modules = _modules(argv)
    assert code in (0, 2)
    heavy = [m for m in modules if m.split(".")[0] in HEAVY or m.startswith(HEAVY)]
    assert not heavy, heavy


@pytest.mark.slow
def test_a_command_imports_what_it_needs():
    code, modules = _modules(["plan", "--help"])
    assert code == 0 and "repro.planners.registry" in modules


def test_every_command_is_listed_and_registered():
    from repro.cli import build_parser
    from repro.cli.commands import HELP, MODULES

    assert set(HELP) == set(MODULES)
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert list(sub.choices) == list(MODULES)
    for name, parser in sub.choices.items():
        assert parser.format_help().startswith(f"usage: repro {name}")
