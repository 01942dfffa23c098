import math

import numpy as np

from repro.paper import data as paper
from repro.paper.calibrate import (
    GRID,
    LATTICE_PAPER,
    SEEDS,
    T4_ROWS,
    fit_tasks,
    fits,
    lattice_share,
    readings,
    row_residuals,
    sums_error,
)
from repro.planners.lattice_walk import SNAPPED
from repro.planners.overrides import params_from_mapping
from repro.planners.params import PlannerParams


def test_the_grid_is_a_full_factorial_of_valid_readings_with_the_defaults_first():
    rs = readings()
    assert len(rs) == math.prod(len(v) for v in GRID.values())
    assert rs[0].overrides == () and rs[0].text == "defaults"
    assert len({r.overrides for r in rs}) == len(rs)  # no two readings plan alike
    for r in rs:
        params_from_mapping(dict(r.overrides))  # every reading is a valid parameter set
    assert len(fit_tasks(rs[:2])) == 2 * 2 * len(SEEDS)


class Rec:
    """The fields of a record the scoring reads."""

    def __init__(
        self, end_points=None, sums=(52, 4.1783, 1.2232), success=True, ext=(), goal_snap=None
    ):
        self.end_points = end_points
        self.goal_snap = goal_snap
        self.s_sum, self.dtheta_sum, self.dx_sum = sums
        self.success = success
        self.extreme_points = ext
        self.params = PlannerParams()


def paper_path(n: int = 66) -> np.ndarray:
    """A path through Table 4's known rows that stops at row 65 (n = 66 points)."""
    path = np.zeros((n, 3))
    for k, xyz in T4_ROWS:
        path[k if k < 64 else n - 1 - (65 - k)] = xyz
    return path


def test_rows_64_65_are_matched_from_where_the_plan_stopped():
    longer = paper_path(90)
    assert np.allclose(row_residuals(Rec(longer)), 0)
    snapped = np.vstack([paper_path(), [[0.3, -0.15, 0.72]]])
    assert np.allclose(row_residuals(Rec(snapped, goal_snap=SNAPPED)), 0)
    assert row_residuals(Rec(snapped))[-1] > 0.01  # unsnapped, the goal is row 65


def test_fit_tasks_come_in_the_order_fits_reads_them():
    rs = readings()[:2]
    tasks = fit_tasks(rs)
    n = len(SEEDS)
    for i, r in enumerate(rs):
        block = tasks[2 * n * i : 2 * n * (i + 1)]
        assert [t.scenario_name for t in block] == ["paper-5.1"] * n + ["paper-5.2"] * n
        assert [t.seed for t in block] == [*SEEDS, *SEEDS]
        assert all(dict(t.overrides) == dict(r.overrides) for t in block)


def test_scores_are_zero_on_the_papers_own_numbers_and_grow_away_from_them():
    path = paper_path()
    assert np.allclose(row_residuals(Rec(path)), 0)
    path[20] += [0.0, 0.03, 0.04]
    assert np.isclose(row_residuals(Rec(path)).max(), 0.05)
    assert sums_error(Rec(), paper.SEC51) < 1e-9
    assert np.isclose(sums_error(Rec(sums=(57.2, 4.1783, 1.2232)), paper.SEC51), 10 / 3)
    assert sums_error(Rec(success=False), paper.SEC51) == 100.0
    short = np.tile(T4_ROWS[0][1], (5, 1))  # a path that ends early is scored by its end
    assert row_residuals(Rec(short))[0] == 0 and row_residuals(Rec(short))[-1] > 1


def test_fits_rank_by_the_fit_loss_only():
    rs = readings()[:3]
    good = paper_path()
    n = len(SEEDS)

    def block(offset, sums52):
        return [Rec(good, (52 * offset, 4.1783, 1.2232)) for _ in range(n)] + [
            Rec(good, sums52) for _ in range(n)
        ]

    # the second reading fits best; the third is worse on 5.1 but best on 5.2 (held out)
    recs = block(1.2, (59, 4.2158, 1.44)) + block(1.0, (80, 6, 2)) + block(1.5, (59, 4.2158, 1.44))
    ranked = fits(rs, recs)
    assert [f.reading for f in ranked] == [rs[1], rs[0], rs[2]]
    assert ranked[0].e51 < 1e-9 and ranked[0].e52 > 10 and ranked[-1].e52 < 1e-9


def test_lattice_share_counts_whole_multiples_of_lambda():
    lam = PlannerParams().step
    recs = [
        Rec(sums=(10, 7 * lam, 1)),
        Rec(sums=(10, 7.367 * lam, 1), ext=(3,)),
        Rec(sums=(10, 9 * lam, 1), ext=(4,)),
        Rec(sums=(10, 5.5 * lam, 1), success=False),
    ]
    assert lattice_share(recs) == {"no": (1, 1), "yes": (1, 2)}
    # the paper's own shares, from its tables: all but one improved "No" row and one of
    # its five "Yes" rows (Table 6 row 2) are whole multiples; every baseline row is
    assert LATTICE_PAPER == {"no": (18, 19), "yes": (10, 11)}
