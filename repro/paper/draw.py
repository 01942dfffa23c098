"""How each target of :mod:`.targets` is drawn: one function of the target's run records
(and the reproduction's configuration) per figure, table or file set, writing into
``figures/`` and returning the paths written.  Nothing here chooses runs; the calibration's
held-out runs and the identification's forward runs are planned through their own cached
runners."""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from pathlib import Path

from ..atomic import write_text_atomic
from ..runs.execute import execute
from ..runs.record import Record
from ..runs.store import ResultDir
from ..studies.sensitivity import write_heatmap, write_sweep_markdown
from ..viz.animate import animate
from .calibrate import Calibration, calibrate, fit_size
from .config import SWEEP_GRID, TABLE_OBSTACLES, TABLES, PaperConfig, pairs
from .figures import METRICS, fig_arm, fig_bars, fig_bullet, fig_joints
from .identify.forward import plan_forward
from .identify.run import (
    Identification,
    computed,
    forward_readings,
    paper_identification,
    with_forward,
)
from .identify.space import readings as identify_space
from .report import write_report
from .report.identifiability import calibration_csv, calibration_lines
from .report.identify import counts as identify_counts
from .report.identify import write_identification
from .tables import comparison_csv, comparison_markdown, table4_csv, table4_markdown, write_table
from .verdicts import best_readings, verdict_size, write_all
from .verdicts.abstract import table4_finding

Draw = Callable[[PaperConfig, list[Record]], list[Path]]
"""A target's drawing: the configuration and the target's records, in the order of its
runs, to the paths written."""


def draw_arm(number: int, what: str) -> Draw:
    def draw(c: PaperConfig, records: list[Record]) -> list[Path]:
        stem = c.figures / f"fig{number:02d}"
        title = f"Fig. {number}: path plan of {what}"
        return fig_arm(records[0], stem, title) + [
            fig_bullet(records[0], Path(f"{stem}_bullet"), title)
        ]

    return draw


def draw_joints(number: int, section: str) -> Draw:
    def draw(c: PaperConfig, records: list[Record]) -> list[Path]:
        return fig_joints(records[0], c.figures / f"fig{number:02d}", f"Fig. {number} ({section})")

    return draw


def draw_bars(number: int, table: int, metric: str) -> Draw:
    def draw(c: PaperConfig, records: list[Record]) -> list[Path]:
        title = (
            f"Fig. {number}: comparison of {METRICS[metric][0]} with {TABLE_OBSTACLES[table]} "
            f"(Table {table}, seed 0)"
        )
        return fig_bars(pairs(records), metric, c.figures / f"fig{number:02d}", title)

    return draw


def draw_table4(c: PaperConfig, records: list[Record]) -> list[Path]:
    cap = (
        f"Table 4: coordinates of the path points of the end (paper-5.2, improved, seed 0, "
        f"{c.backend}); full path in table4.csv"
    )
    (result,) = records
    return write_table(c.figures / "table4", table4_markdown(result, cap), table4_csv(result))


def draw_table(table: int) -> Draw:
    def draw(c: PaperConfig, records: list[Record]) -> list[Path]:
        cap = (
            f"Table {table}: comparison of the two methods with {TABLE_OBSTACLES[table]} "
            "(improved outside the parentheses, baseline inside; ∞: planning failed; seed 0)"
        )
        md, csv = comparison_markdown(pairs(records), cap), comparison_csv(pairs(records))
        return write_table(c.figures / f"table{table}", md, csv)

    return draw


def plan_digest(record: Record) -> str:
    """A hash of what an animation shows and how: the scenario, the path and the drawing
    code (every module of :mod:`repro.viz`)."""
    viz = Path(__file__).resolve().parents[1] / "viz"
    code = [hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(viz.glob("*.py"))]
    blob = json.dumps(
        [record.scenario_data.to_json(), record.planner, record.joints.tolist(), code],
        sort_keys=True,
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _read_key(path: Path) -> str | None:
    """The digest kept beside a GIF, or None when it is missing or damaged (redrawn)."""
    try:
        return path.read_bytes().decode("ascii").strip()
    except (OSError, UnicodeDecodeError):
        return None


def draw_animations(c: PaperConfig, records: list[Record]) -> list[Path]:
    """figures/anim_paper-5.1.gif and anim_paper-5.2.gif, redrawn only when the plan changed
    (a digest of the plan is kept beside each GIF)."""
    out = []
    for result in records:
        gif = c.figures / f"anim_{result.scenario}.gif"
        key_file = c.figures / f".anim_{result.scenario}.key"
        digest = plan_digest(result)
        if gif.is_file() and _read_key(key_file) == digest:
            continue
        animate(result, gif, max_frames=30)
        write_text_atomic(key_file, digest + "\n")
        out.append(gif)
    return out


def draw_sweep(c: PaperConfig, records: list[Record]) -> list[Path]:
    n = sum(len(c.table_scenarios(t)) for t in TABLES)
    title = f"improved over {n} scenarios (Tables 5-7)"
    figs = write_heatmap(records, SWEEP_GRID, c.figures / "sweep", title)
    md = write_sweep_markdown(records, SWEEP_GRID, c.figures / "sweep.md", c.sweep_command())
    return figs + [md]


def run_calibration(c: PaperConfig, fit_records: list[Record]) -> Calibration:
    """Rank the readings and plan their held-out runs on the tables' scenarios (cached)."""
    files = [s for t in TABLES for s in c.table_scenarios(t)]
    return calibrate(fit_records, files, ResultDir(c.results), c.workers, c.progress, c.notify)


def draw_calibration(c: PaperConfig, records: list[Record]) -> list[Path]:
    cal = run_calibration(c, records)
    md, csv = c.figures / "calibration.md", c.figures / "calibration.csv"
    head = "# Calibration: the paper's open choices against its published runs\n\n"
    write_text_atomic(md, head + "\n".join(calibration_lines(cal)) + "\n")
    write_text_atomic(csv, calibration_csv(cal))
    return [md, csv]


def verdict_inputs(c: PaperConfig, fit_records: list[Record]):
    """What the verdicts need beyond their own runs: the best readings of the calibration
    (fitted on ``fit_records``) and of the identification, and a planner of their seed
    study (cached in the results folder)."""
    cal = run_calibration(c, fit_records)
    ident = identification(c)
    best = best_readings(dict(cal.fits[0].reading.overrides), dict(forward_readings(ident)[0]))

    def plan(tasks):
        store = ResultDir(c.results)
        desc = "verdicts: best readings"
        return execute(tasks, store, c.workers, progress=c.progress, desc=desc, notify=c.notify)

    return cal, ident, best, plan


def draw_verdicts(c: PaperConfig, records: list[Record]) -> list[Path]:
    """``verdicts.json`` and its figures from the verdicts' runs, then the calibration's
    fit (the verdicts target's tasks, :func:`.targets.verdict_runs`)."""
    n_fit = fit_size()
    _cal, _ident, best, plan = verdict_inputs(c, records[-n_fit:])
    return write_all(c, records[:-n_fit], best, plan)[1]


def identification(c: PaperConfig) -> Identification:
    """The one-step identification of :mod:`.identify` (computed once per process, with a
    progress bar when ``c.progress``)."""
    from tqdm import tqdm

    if computed():  # the identify target's, in the same process: no second bar
        return paper_identification()
    n = len(identify_space())
    with tqdm(total=n, desc="identify: readings", disable=not c.progress, unit="reading") as bar:
        return paper_identification(c.workers or os.cpu_count() or 1, tick=bar.update)


def draw_identify(c: PaperConfig, records: list[Record]) -> list[Path]:
    """``identify.md``, ``.csv`` and the heat map, the top readings planned forward (cached)."""
    forward = plan_forward(str(c.results), c.workers, c.progress, c.notify)
    return write_identification(with_forward(identification(c), forward), c.figures)


def draw_report(c: PaperConfig, records: list[Record]) -> list[Path]:
    """REPORT.md and what it writes beside it, from the report target's records in the
    order :func:`.targets.report_runs` plans them: the verdicts' runs first, the
    calibration's fit last, the report's own runs between."""
    n_fit, n_verdicts = fit_size(), verdict_size(c)
    cal, ident, best, plan = verdict_inputs(c, records[-n_fit:])
    verdicts, written = write_all(c, records[:n_verdicts], best, plan, figures=False)
    report = records[n_verdicts:-n_fit]
    found = identify_counts(ident)
    sentence = table4_finding(found)
    return written + write_report(c, report, cal, verdicts, ident, sentence, found["readings"])
