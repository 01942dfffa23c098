"""Closed-form wrist-centre inverse kinematics against forward kinematics and a joint grid."""

import numpy as np
import pytest
from conftest import random_joints

from repro.robot.ik import branches, goal_configurations, reach, solutions
from repro.robot.kinematics import wrist_centre
from repro.robot.model import PUMA560, within_limits


def test_fk_of_ik_is_identity_on_random_reachable_points(rng):
    """3,000 configurations (the grid test below covers the limits' corners and edges); the
    same check on 10,000 found nothing more."""
    q = random_joints(rng, 3_000, 3)
    goals = wrist_centre(q)
    worst = 0.0
    for goal, q_true in zip(goals, q, strict=True):
        sols = solutions(goal)
        assert len(sols) >= 1
        assert np.all(within_limits(sols))
        worst = max(worst, float(np.max(np.abs(wrist_centre(sols) - goal))))
        # the configuration the point came from is among the solutions
        assert np.min(np.max(np.abs(sols - q_true), axis=1)) < 1e-7
    assert worst < 1e-10


def test_every_solution_within_the_limits_is_found_on_a_joint_grid():
    lo, hi = PUMA560.lower[:3], PUMA560.upper[:3]
    grid = np.stack(np.meshgrid(*[np.linspace(lo[i], hi[i], 9) for i in range(3)]), -1)
    grid = grid.reshape(-1, 3)
    goals = wrist_centre(grid)
    for goal in goals[::7]:
        sols = solutions(goal)
        # every grid configuration with (almost) the same wrist centre is a found solution
        same = grid[np.linalg.norm(goals - goal, axis=1) < 1e-12]
        for q in same:
            assert np.min(np.max(np.abs(sols - q), axis=1)) < 1e-7
        # and the solutions are distinct
        d = np.max(np.abs(sols[:, None] - sols[None]), axis=2) + np.eye(len(sols))
        assert np.all(d > 1e-9)


def test_four_branches_in_general_position():
    goal = wrist_centre(np.array([0.3, -0.4, 0.5]))
    assert len(branches(goal)) == 4
    assert np.max(np.abs(wrist_centre(np.array(branches(goal))) - goal)) < 1e-12


@pytest.mark.parametrize(
    "goal, why",
    [
        ((1.5, 0.0, 0.0), "out of the arm's reach"),
        ((0.0, 0.0, 0.05), "reach shell"),
        ((0.0, 0.0, 0.5), "shoulder offset"),
    ],
)
def test_unreachable_points_are_reported(goal, why):
    verdict = reach(goal)
    assert not verdict.reachable
    assert why in verdict.reason
    assert solutions(goal).shape == (0, 3)


def test_points_reachable_only_outside_the_limits_are_unreachable(rng):
    q = rng.uniform([np.deg2rad(161), -0.5, 0.0], [np.deg2rad(199), 0.5, 1.0], (2000, 3))
    unreachable = [g for g in wrist_centre(q) if not reach(g).reachable]
    assert unreachable, "expected goals reachable only with joint 1 beyond +-160 deg"
    lo, hi = PUMA560.lower[:3], PUMA560.upper[:3]
    for goal in unreachable:
        assert "joint limits" in reach(goal).reason
        for t in branches(goal):  # no whole-turn shift of any branch fits the limits
            fits = [
                any(lo[i] <= a + k * 2 * np.pi <= hi[i] for k in (-1, 0, 1))
                for i, a in enumerate(t)
            ]
            assert not all(fits)


def test_goal_configurations_drop_colliding_solutions():
    goal = wrist_centre(np.array([0.3, -0.4, 0.5]))
    all_sols = solutions(goal)
    first = all_sols[0]
    kept = goal_configurations(goal, lambda q: bool(np.allclose(q, first)))
    assert len(kept) == len(all_sols) - 1


def test_a_solution_on_a_joint_limit_is_kept():
    # rounding puts the closed form 1.5e-11 rad below joint 2's lower limit here
    q = np.array([-0.7231117891014203, PUMA560.lower[1], 1.6193852143946406])
    sols = solutions(wrist_centre(q))
    assert np.min(np.max(np.abs(sols - q), axis=1)) < 1e-9
    assert np.all(within_limits(sols, tol=0.0))


def test_singular_branches_are_merged():
    # a goal on the shoulder-singular cylinder x^2 + y^2 = d2^2 (joint 1 axis at distance d2)
    d2 = PUMA560.dh[1].d
    goal = np.array([d2 * np.cos(0.3), d2 * np.sin(0.3), 0.5])
    sols = solutions(goal)
    d = np.max(np.abs(sols[:, None] - sols[None]), axis=2) + np.eye(len(sols))
    assert len(sols) >= 1 and np.all(d > 1e-6)
    assert np.max(np.abs(wrist_centre(sols) - goal)) < 1e-10


def test_an_unreachable_goal_is_named_with_the_reach_shell_repro_check_gives():
    """Two reach figures once disagreed: the shell 0.149-0.821 m of `repro check`, and an
    error's 0.002-0.865 m (a distance in the arm plane, without the limits)."""
    from repro.robot.kinematics import reach_shell

    lo, hi = reach_shell()
    for goal in ((0.6, 0.4, 0.5), (0.0, 0.0, 0.8651), (0.9, 0.0, 0.0)):
        why = reach(goal).reason
        assert f"outside the reach shell of {lo:.3f} m to {hi:.3f} m" in why, why
        assert "arm spans" not in why
