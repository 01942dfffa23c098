"""Positions along a path and counts are printed as a label gives them: a configuration's step
whole (``step 3``, once ``step 3.0``), a point between two to the hundredth, one move."""

import numpy as np

from repro.viz.approach import Approach, position_text


def _approach(s: float) -> Approach:
    z = np.zeros(3)
    return Approach(0.0589, s, np.zeros(6), 2, 1, z, z)


def test_a_closest_approach_names_its_step_as_a_label_does():
    assert _approach(3.0).text() == "58.9 mm (forearm, ball 2, step 3)"
    assert _approach(41.3).text().endswith("step 41.3)")
    assert [position_text(s) for s in (259.0, 0.4, 12.25)] == ["259", "0.4", "12.25"]
    assert position_text(3.999) == "4"  # rounded to the hundredth, not "4."


def test_a_count_of_one_is_singular_in_the_plan_summaries():
    """``s_sum 1 path segments`` and another arm's ``s_sum 1 moves`` once."""
    from repro.cli.plan_run import counted

    assert [counted(n, "move") for n in (0, 1, 2)] == ["0 moves", "1 move", "2 moves"]
    assert counted(1, "path segment") == "1 path segment"
