"""Where a reproduction reads and writes, how it plans, and which runs it makes.

Seeds, the table scenarios and the parameter sweep are fixed here, once: the targets
(:mod:`.targets`) and the report (:mod:`.report`) read them from this module.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from ..atomic import write_text_atomic
from ..planners.catalogue import PAPER_PLANNERS
from ..runs.record import Record
from ..runs.task import Task
from ..scenarios.families import FAMILIES, TABLE_FAMILY
from ..scenarios.generator import set_name, write_set
from ..studies.sensitivity import grid_tasks

SEEDS = tuple(range(10))
"""Seeds of the repeated runs reported as mean +- sd (the tables show seed 0)."""
EQ17_SEEDS = tuple(range(3))
"""Seeds of the table scenarios re-run with the eq17 selection rule (report only)."""
OMPL_COMPARED = ("rrtconnect", "rrtconnect-simplify")
"""OMPL's planners that the report sets beside the paper's on the paper's scenarios."""
PAPER_SCENARIOS = ("paper-5.1", "paper-5.2")
"""The built-in scenarios of Sec. 5.1 and 5.2."""
TABLES = (5, 6, 7)
TABLE_SEED = 2020
"""The generator seed of the committed Tables 5-7 scenario sets (``repro scenarios``)."""
TABLE_COUNT = 6
"""Scenarios per table set (the paper's Figs. 6-14 show six)."""
TABLE_OBSTACLES = {5: "an obstacle", 6: "two obstacles", 7: "3 or more obstacles"}
SWEEP_GRID = {"b": [0.5, 0.75, 1.0, 1.5, 2.0], "link_radius": [0.03, 0.05, 0.07]}
"""The sensitivity sweep over the two physical parameters the paper leaves unstated."""
SWEEP_SEEDS = (0, 1, 2)
SWEEP_BACKEND = "analytic"
FAMILY_NAMES = tuple(FAMILIES)
"""The generated scenario families the report evaluates the paper's claims on."""


def scenario_name(table: int, index: int, family: str = TABLE_FAMILY) -> str:
    """The name of scenario ``index`` (1-6) of a table's set in ``family``."""
    return f"{set_name(f'table{table}', family)}-s{index}"


@dataclass
class PaperConfig:
    """Where things go and how plans are run."""

    results: Path = Path("results")
    figures: Path = Path("figures")
    scenarios: Path = Path("scenarios")
    report: Path = Path("REPORT.md")
    backend: str = "bullet"
    workers: int | None = None
    progress: bool = True
    notify: Callable[[], None] | None = None
    """Called when the run compiles the planning kernels (:func:`repro.runs.warm.warm`)."""

    def task(self, scenario: str, planner: str = "improved", seed: int = 0, **over) -> Task:
        """A run of the reproduction on this config's backend."""
        return Task.make(scenario, planner, seed, self.backend, over)

    def set_folder(self, table: int, family: str = TABLE_FAMILY) -> Path:
        """The folder of a table's set in a family (``scenarios/table5/`` for the tables'
        own family, ``scenarios/head-on/table5/`` for the other)."""
        root = self.scenarios if family == TABLE_FAMILY else self.scenarios / family
        return root / f"table{table}"

    def table_scenarios(self, table: int, family: str = TABLE_FAMILY) -> list[str]:
        """The six scenario files of Table 5, 6 or 7 in a family."""
        folder = self.set_folder(table, family)
        return [str(folder / f"s{i}.toml") for i in range(1, TABLE_COUNT + 1)]

    def ensure_scenarios(self, sets: Iterable[tuple[str, int]] | None = None) -> list[Path]:
        """Write the table scenario files that are missing, as ``repro scenarios SET
        --family F --seed 2020`` writes them (byte for byte the committed ones; a test
        checks it), so a reproduction can start in an empty folder: those of the (family,
        table) ``sets``, or of every set.  Files that exist are left alone: they are the
        user's.  Returns the files written."""
        written = []
        every = [(family, table) for family in FAMILY_NAMES for table in TABLES]
        asked = set(every if sets is None else sets)
        for family, table in (s for s in every if s in asked):
            wanted = [Path(s) for s in self.table_scenarios(table, family)]
            if all(p.is_file() for p in wanted):
                continue
            with tempfile.TemporaryDirectory() as tmp:
                fresh = write_set(Path(tmp), f"table{table}", TABLE_COUNT, TABLE_SEED, family)
                for src, dst in zip(fresh, wanted, strict=True):
                    if not dst.is_file():
                        write_text_atomic(dst, src.read_text(encoding="utf-8"))
                        written.append(dst)
        return written

    def family_tasks(self, family: str) -> list[Task]:
        """Both paper planners on every table scenario of ``family``, every seed."""
        return [
            self.task(s, p, seed)
            for t in TABLES
            for s in self.table_scenarios(t, family)
            for p in PAPER_PLANNERS
            for seed in SEEDS
        ]

    def table_tasks(self, table: int, seed: int = 0) -> list[Task]:
        """Each scenario of a table with the improved planner, then the baseline."""
        return [self.task(s, p, seed) for s in self.table_scenarios(table) for p in PAPER_PLANNERS]

    def sweep_command(self) -> str:
        """The ``repro sweep`` command that makes the same sweep (``make sweep``)."""
        folders = " ".join(str(self.scenarios / f"table{t}") for t in TABLES)
        params = " ".join(
            f"--param {k}=" + ",".join(f"{v:g}" for v in vs) for k, vs in SWEEP_GRID.items()
        )
        seeds = f"{SWEEP_SEEDS[0]}-{SWEEP_SEEDS[-1]}"
        return (
            f"repro sweep {folders} {params} --seeds {seeds} --out "
            f"{self.results}/sweep-b-radius.jsonl --figure {self.figures}/sweep "
            f"--markdown {self.figures}/sweep.md"
        )

    def sweep_tasks(self) -> list[Task]:
        """The sensitivity sweep's runs, in the order ``repro sweep`` makes them."""
        files = [(s, "", None) for t in TABLES for s in self.table_scenarios(t)]
        return grid_tasks(files, SWEEP_GRID, list(SWEEP_SEEDS), "improved", SWEEP_BACKEND)


def pairs(records: list[Record]) -> list[tuple[Record, Record]]:
    """(improved, baseline) pairs from records alternating as :meth:`table_tasks` does."""
    return [(records[i], records[i + 1]) for i in range(0, len(records), 2)]


def select(records: list[Record], tasks: list[Task]) -> list[Record]:
    """The records of ``tasks``, in their order."""
    by_id = {r.task_id: r for r in records}
    return [by_id[t.task_id] for t in tasks]
