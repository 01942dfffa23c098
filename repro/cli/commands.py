"""The ``repro`` commands as a light table: each command's module and one-line help, and
the argument parser class they share.  Nothing here imports the planners, the kernels or
the plotting, so that ``repro --help`` and a mistyped command answer at once; a command's
module (and what it needs) is imported only when that command runs
(:func:`repro.cli.build_parser`)."""

from __future__ import annotations

import argparse
import sys

MODULES: dict[str, str] = {
    "check": "check",
    "plan": "plan",
    "animate": "plan",
    "show": "show",
    "export": "export",
    "figures": "build",
    "tables": "build",
    "report": "build",
    "calibrate": "build",
    "reproduce": "build",
    "identify": "identify",
    "bench": "bench",
    "benchmark-mbm": "mbm",
    "sweep": "sweep",
    "compare": "compare",
    "scenarios": "scenarios",
    "urdf": "scenarios",
    "plugin": "plugin",
}
"""The module of :mod:`repro.cli` that registers each command, in the order ``repro --help``
lists them."""

HELP: dict[str, str] = {
    "check": "validate a scenario and print a summary",
    "plan": "plan a path with one of the planners",
    "animate": "animate a planned path (GIF or MP4)",
    "show": "draw a saved plan (PNG, GIF or MP4) without planning",
    "export": "flatten a results file into CSV for pandas and spreadsheets",
    "figures": "regenerate Figures 2-14 (figures/figNN.png and .pdf)",
    "tables": "regenerate Tables 4-7 (figures/tableN.md and .csv)",
    "report": "regenerate REPORT.md (the paper's numbers beside ours)",
    "calibrate": (
        "search the readings of the paper's open choices against its published runs "
        "(figures/calibration.md and .csv)"
    ),
    "reproduce": (
        "every target: the figures, tables, animations, the sweep, the calibration, the"
        " verdicts, the identification and REPORT.md"
    ),
    "identify": (
        "score the readings of the paper's open choices on Table 4's own steps "
        "(figures/identify.md, .csv, .png)"
    ),
    "bench": "benchmark the paper's planners against OMPL's (BENCHMARK.md)",
    "benchmark-mbm": (
        "every arm planner on MotionBenchMaker's UR5 and Panda problems (BENCHMARK.md's section)"
    ),
    "sweep": "parameter-sensitivity sweep with a success-rate heatmap",
    "compare": "compare planners on the same scenarios and seeds (compare.md, compare.png)",
    "scenarios": "generate comparison scenarios (Tables 5-7 sets or random ones)",
    "plugin": "write a plug-in planner's distribution from a template (repro plugin new NAME)",
    "urdf": "regenerate urdf/puma560.urdf from the DH table",
}
"""Each command's one-line help (its module registers it with this text)."""


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit 2), like every other bad input, and no
    abbreviated options (``--keep`` is not ``--keep-paths``: an option is spelt whole)."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message: str):
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(2)
