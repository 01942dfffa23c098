"""The report's optimality-gap and improved-complete sections, from real records."""

import pytest

from repro.paper.config import FAMILY_NAMES, SEEDS, PaperConfig
from repro.paper.report.complete import complete_section, complete_tasks
from repro.paper.report.optimum import COSTS, excess, optima, optimum_section
from repro.runs.execute import execute
from repro.runs.store import ResultDir
from repro.runs.task import Task


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    tasks = [
        Task.make(s, "lattice-astar", 0, "analytic", {"astar_cost": cost})
        for s in ("paper-5.1", "paper-5.2")
        for cost in COSTS
    ]
    tasks += [Task.make(s, p, 0, "analytic") for s in ("paper-5.1", "paper-5.2")
              for p in ("improved", "baseline", "improved-complete")]  # fmt: skip
    return execute(tasks, ResultDir(tmp_path_factory.mktemp("r")), workers=2, progress=False)


def test_the_optimum_section_answers_the_papers_question(records):
    text = "\n".join(optimum_section(records))
    opt51 = optima(records)[("paper-5.1", "dtheta")]
    assert f"{opt51.dtheta_sum:.4f} rad" in text
    assert f"{excess(4.1783, opt51.dtheta_sum):.0f} % more than needed" in text
    assert "**Is Sec. 5.1's 4.1783 rad close to the best possible?** No" in text
    assert "| paper-5.1 | " in text and "| paper-5.2 | " in text
    for r in records:  # no lattice plan is better than the lattice optimum
        if r.planner in ("improved", "baseline") and r.success:
            best = optima(records)[(r.scenario, "dtheta")]
            assert r.dtheta_sum >= best.dtheta_sum - 1e-9


def test_no_optimum_records_no_section(records):
    assert optimum_section([r for r in records if r.planner != "lattice-astar"]) == []


def test_the_complete_section_covers_every_family():
    c = PaperConfig()
    tasks = complete_tasks(c)
    mine = [t for t in tasks if t.planner == "improved-complete"]
    assert len(mine) == len(FAMILY_NAMES) * 18 * len(SEEDS)
    assert {t.scenario_name.startswith("head-on-") for t in mine} == {True, False}
    text = "\n".join(complete_section(c, []))
    assert "| paper-like |" in text and "| head-on |" in text
