"""The report's optimality-gap and improved-complete sections, from real records."""

import pytest

from repro.paper.config import FAMILY_NAMES, SEEDS, PaperConfig
from repro.paper.report.complete import complete_section, complete_tasks
from repro.paper.report.optimum import COSTS, excess, free_twin, optima, optimum_section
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
    for s in ("paper-5.1", "paper-5.2"):
        planners = ("improved", "baseline", "improved-complete")
        tasks += [Task.make(s, p, 0, "analytic") for p in planners]
        name, text = free_twin(s)
        tasks += [
            Task.make(name, "lattice-astar", 0, "analytic", {"astar_cost": cost}, text=text)
            for cost in COSTS
        ]
    return execute(tasks, ResultDir(tmp_path_factory.mktemp("r")), workers=2, progress=False)


@pytest.mark.slow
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


def test_the_obstacle_free_optimum_stands_beside_the_optimum(records):
    """On Sec. 5.1 and 5.2 the balls change neither the optimum of Δθ_sum nor of s_sum, and
    lengthen the ΔX_sum optimum of 5.1 by half a millimetre (0.05 %) only; the report's
    table counts exactly the changed ones per metric, and the free twins are kept apart
    from the scenarios' own optima."""
    best, free = optima(records), optima(records, free=True)
    assert set(best) == set(free) == {(s, c) for s in ("paper-5.1", "paper-5.2") for c in COSTS}
    assert all(not r.scenario_data.balls for r in free.values())
    changed = {}
    for key, r in best.items():
        name = COSTS[key[1]]
        a, b = getattr(r, name), getattr(free[key], name)
        assert b <= a + 1e-9 and a <= 1.001 * b, key  # balls never shorten the optimum
        changed[key[1]] = changed.get(key[1], 0) + (abs(a - b) > 1e-9)
    assert changed["dtheta"] == changed["steps"] == 0
    text = "\n".join(optimum_section(records))
    assert "What the obstacles cost" in text
    for cost, label in LABEL.items():
        prefix = f"| {label} | {changed[cost]}/2 | "
        assert any(ln.startswith(prefix) for ln in text.splitlines()), prefix


LABEL = {"dtheta": "Δθ_sum [rad]", "steps": "s_sum", "dx": "ΔX_sum [m]"}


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
