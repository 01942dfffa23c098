"""A plan's details are typed: every field goes to JSON and back, a non-finite number
comes back as NaN, and what no planner reports is refused."""

import json
import math

import pytest

from repro.atomic import finite_json
from repro.planners.details import KINDS, Details


def test_every_field_round_trips_through_json():
    full = Details(
        status="optimal path on the lattice", cost="dtheta", optimal_cost=1.5, expanded=7,
        generated=9, lattice_nodes=100, goal_nodes=2, path_states=4, goal_configurations=3,
        time_guard_hit=False, moved_joints=3, reached_point=True, control_goal=(0.1, 0.2, 0.3),
        field_balls=12, fallback_ran=True, walk_reason="trapped", ik_s=0.01, ik_starts=2,
        ik_found=True, raw_path=(0.0, 0.5, 1.0, 1.5), raw_joint_length=1.5, simplify_s=0.02,
        simplify_motion_checks=30,
    )
    assert set(full.to_json()) == set(KINDS)  # the test sets every field
    assert Details.from_json(json.loads(json.dumps(full.to_json()))) == full
    assert Details().to_json() == {}


def test_a_non_finite_number_comes_back_as_nan():
    text = json.dumps(finite_json(Details(optimal_cost=-math.inf).to_json()))
    assert math.isnan(Details.from_json(json.loads(text)).optimal_cost)


@pytest.mark.parametrize(
    "d, words",
    [
        ([1], "is not a table"),
        ({"novel": 1}, "no planner reports 'novel'"),
        ({"expanded": True}, "expanded True is not a count"),
        ({"reached_point": 1}, "reached_point 1 is not true or false"),
        ({"control_goal": ["x"]}, "is not a point"),
    ],
)
def test_what_no_planner_reports_is_refused(d, words):
    with pytest.raises(ValueError, match=words):
        Details.from_json(d)
