"""``repro compare`` infers by scenario when it pools scenarios: a scenario's seeds are
not independent draws (a lattice planner may give one path for every seed), so each
scenario weighs one, the intervals resample scenarios and the sign test counts them;
within one scenario the unit is the run."""

import math

import numpy as np
import pytest

from repro.planners.params import PlannerParams
from repro.runs.record import Record
from repro.studies.compare import POOLED, Comparison, markdown
from repro.studies.stats import wilson


def record(planner: str, scenario: str, seed: int, success: bool, dtheta: float) -> Record:
    """A record of a plan: only what a comparison reads is set."""
    return Record(
        success=success,
        reason="reached the goal" if success else "failed",
        planner=planner,
        scenario=scenario,
        seed=seed,
        backend="analytic",
        s_sum=10,
        dtheta_sum=dtheta,
        dx_sum=1.0,
        extreme_points=(),
        link_radius=0.05,
        goal_tolerance=0.03,
        final_distance=0.0 if success else 0.5,
        warnings=(),
        params=PlannerParams(),
        checks=100,
        motion_checks=10,
        joints=None,
        end_points=None,
        timing={"plan_s": 0.001},
    )


def comparison() -> Comparison:
    """Scenario a: five seeds, the baseline 1 rad longer in each (one path for every seed);
    scenario b: one seed solved by both, the baseline 1 rad shorter, four it fails."""
    rs = []
    for s in range(5):
        rs += [record("improved", "a", s, True, 4.0), record("baseline", "a", s, True, 5.0)]
        rs += [record("improved", "b", s, True, 4.0)]
        rs += [record("baseline", "b", s, s == 0, 3.0)]
    return Comparison(tuple(rs), ("improved", "baseline"), ("a", "b"))


def test_pooled_differences_weigh_each_scenario_once():
    theta = next(d for d in comparison().differences(POOLED) if d.metric.name == "dtheta_sum")
    assert theta.n == 6 and theta.scenarios == 2 and theta.dropped == 4
    assert theta.estimate[0] == 0.0  # (+1 + -1) / 2 scenarios, not (5 - 1) / 6 runs
    assert theta.sign[:2] == (1, 1)  # one scenario up, one down


def test_within_a_scenario_the_unit_is_the_run():
    (theta,) = [d for d in comparison().differences("a") if d.metric.name == "dtheta_sum"]
    assert not theta.by_scenario and theta.estimate[0] == 1.0 and theta.sign[:2] == (5, 0)


def test_pooled_success_is_the_mean_of_the_scenarios_shares():
    baseline = comparison().rows(POOLED)[1]
    assert (baseline.successes, baseline.runs) == (6, 10)
    assert baseline.rate[0] == (1.0 + 0.2) / 2
    rate, lo, hi = baseline.rate  # Wilson's interval over the two scenarios, not the 10 runs
    assert (lo, hi) == pytest.approx(wilson(1.2, 2)[1:]) and hi - lo > 0.5
    assert baseline.success_cell() == f"6/10 = 60% [{lo:.0%}, {hi:.0%}]"


def test_ten_scenarios_or_more_are_resampled():
    """Twelve scenarios, the baseline failing every run of one: its rate is 11/12 by
    scenario with Wilson's interval over the 12, and the differences over the eleven both
    solved get a cluster-bootstrap interval; below ten scenarios they get none."""
    rs = []
    for k in range(12):
        for s in range(3):
            rs.append(record("improved", f"s{k}", s, True, 4.0))
            rs.append(record("baseline", f"s{k}", s, k >= 1, 4.0 + 0.1 * k))
    c = Comparison(tuple(rs), ("improved", "baseline"), tuple(f"s{k}" for k in range(12)))
    rate, lo, hi = c.rows(POOLED)[1].rate
    assert rate == 11 / 12 and (lo, hi) == pytest.approx(wilson(11, 12)[1:])
    theta = next(d for d in c.differences(POOLED) if d.metric.name == "dtheta_sum")
    m, lo, hi = theta.estimate
    assert theta.scenarios == 11 and lo < m < hi
    assert m == pytest.approx(np.mean([0.1 * k for k in range(1, 12)]), abs=1e-12)
    few = next(d for d in comparison().differences(POOLED) if d.metric.name == "dtheta_sum")
    assert math.isnan(few.estimate[1])


def test_the_page_names_the_unit():
    text = "\n".join(markdown(comparison(), "repro compare a b"))
    assert "| baseline − improved | 2 (6) | 4 |" in text
    assert "sign test Δθ_sum over scenarios" in text and "sign test Δθ_sum over runs" in text
    assert "success [Wilson 95 %, by scenario]" in text and "Only 2 scenarios" in text


@pytest.mark.slow
def test_a_cost_panel_spanning_more_than_thirty_times_is_drawn_on_a_log_scale(
    tmp_path, monkeypatch
):
    """compare.png once drew the lattice A*'s 250,000 checks beside the others' 2,000 on
    one linear axis, every other bar flat: a cost panel whose medians span more than 30
    times is logarithmic, the others stay linear; the x labels of three groups or more are
    turned, so that they do not run into each other."""
    import dataclasses

    from repro.studies import compare_figure as cf

    rs = []
    for s in range(3):
        a, b = record("improved", "a", s, True, 4.0), record("baseline", "a", s, True, 5.0)
        rs += [a, dataclasses.replace(b, checks=100 * 40)]  # 40 times the improved's checks
    c = Comparison(tuple(rs), ("improved", "baseline"), ("a", "b"))
    drawn = {}
    real = cf.save

    def keep(fig, stem):
        for ax in fig.axes:
            if ax.get_title():
                turned = {t.get_rotation() for t in ax.get_xticklabels()}
                drawn[ax.get_title()] = (ax.get_yscale(), ax.get_ylabel(), turned)
        return real(fig, stem)

    monkeypatch.setattr(cf, "save", keep)
    cf.draw_figure(c, tmp_path / "compare")
    checks = drawn["checks: median [IQR], successful runs"]
    assert checks == ("log", "checks [configurations], log scale", {35.0})  # a, b, pooled
    assert drawn["time: median [IQR], successful runs"][0] == "linear"  # both 1 ms
    assert drawn["Δθ_sum: median [IQR], successful runs"][0] == "linear"
    zero = [dataclasses.replace(r, checks=0) if r.planner == "improved" else r for r in rs]
    cf.draw_figure(Comparison(tuple(zero), ("improved", "baseline"), ("a", "b")), tmp_path / "z")
    # a median of 0 would vanish on a log scale, as if the planner solved nothing
    assert drawn["checks: median [IQR], successful runs"][0] == "linear"
