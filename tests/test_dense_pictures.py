"""Pictures of continuous paths: a path of two far-apart states (a sampling planner's or a
plug-in's) is drawn and animated as the motion it stands for, not as the chord between
its ends."""

import numpy as np
import pytest

from repro.planners.plugins import PluginPlanner
from repro.planners.result import REPLAY_STEP, dense_dx_sum, replay_path
from repro.runs.record import Record
from repro.scenarios.load import load_scenario
from repro.viz.animate import frame_positions
from repro.viz.approach import PlanPicture, picture, snapshot_positions
from repro.world import open_world


def straight(world, problem, params, seed):
    """One straight joint move to the first goal configuration it can reach unhindered."""
    free = [g for g in problem.goal_configurations if problem.checker.free(problem.start, g)]
    return [problem.start[:3], free[0]]


@pytest.fixture(scope="module")
def two_states() -> Record:
    sc = load_scenario("paper-5.2")
    params = sc.params()
    with open_world("analytic", sc.balls, params.link_radius) as world:
        result = PluginPlanner("straight", straight)(world, sc.problem, params, 0)
    assert result.success and len(result.joints) == 2
    return Record.of(result, scenario=sc)


def test_a_two_state_path_is_drawn_as_its_true_wrist_path(two_states):
    """``repro show`` once drew the chord between the two states, which seemed to pass
    through a ball that the arm in fact clears by tens of millimetres."""
    pic = picture(two_states)
    drawn = float(np.sum(np.linalg.norm(np.diff(pic.path, axis=0), axis=1)))
    dense = dense_dx_sum(two_states.joints[:, :3], 1e-4)
    chord = float(np.linalg.norm(np.diff(two_states.end_points, axis=0)))
    assert abs(drawn - dense) < 1e-3
    assert dense - chord > 0.1  # the case matters: the chord is far shorter
    assert len(pic.poses) == 6 and 0 < pic.poses[1] < 1  # arms drawn along the move
    assert pic.states_marked


def test_a_two_state_animation_moves_through_its_frames(two_states):
    """The GIF of a 2-state path once had 2 frames: the arm teleported."""
    pic = PlanPicture(two_states, [0.0, 1.0], None)
    s = frame_positions(pic, 40)
    assert len(s) == 40 and s[0] == 0.0 and s[-1] == 1.0
    moves = np.diff([pic.pose(x)[:3] for x in s], axis=0)
    assert np.ptp(np.max(np.abs(moves), axis=1)) < 0.02  # even steps of joint motion


def test_the_replay_samples_every_move_at_the_stated_resolution():
    q = np.array([[0.0, 0, 0, 0, 0, 0], [1.0, -0.5, 0.7, 0, 0, 0], [1.0, -0.5, 0.71, 0, 0, 0]])
    dense, where = replay_path(q)
    assert list(where) == [0, 100, 101] and np.array_equal(dense[where], q)
    assert np.max(np.abs(np.diff(dense, axis=0))) <= REPLAY_STEP + 1e-12
    assert snapshot_positions(120) == [0.0, 24.0, 48.0, 71.0, 95.0, 119.0]  # lattice paths
