"""``repro show`` for another arm than the PUMA560 (:mod:`repro.viz.chain_scene`,
:mod:`repro.viz.chain_view`, :mod:`repro.viz.chain_plan`, :mod:`repro.viz.chain_replay`),
on records built here: the shipped UR5 and Panda moving straight in joint space between two
configurations within their limits, past a box and a cylinder.  The stick figure is the
chain's frame origins, the obstacles' polygons lie on their surfaces, the path is sampled
densely, ``plan_figure`` and ``animate`` write their files, and the GUI replay refuses a
DH table on one line (and, under Xvfb, shows the arm and the obstacles)."""

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.colors import rgb_to_hsv, to_rgb
from PIL import Image

from repro.errors import ReproError
from repro.planners.params import PlannerParams
from repro.planners.result import REPLAY_STEP
from repro.robot.arms import arm
from repro.runs.record import Record, ScenarioData
from repro.viz.animate import animate
from repro.viz.chain_replay import gui_urdf
from repro.viz.chain_scene import (
    chain_picture,
    clip_polygon,
    control_index,
    even_poses,
    primitive_faces,
    stick_points,
)
from repro.viz.chain_view import OBSTACLE_COLOUR, draw_arm
from repro.viz.plan import plan_figure
from repro.viz.replay import chain_replay_scene, replay
from repro.viz.style import END_POSE_RGBA, pyplot, save_file
from repro.world.primitives import Primitive

MOVED = {"ur5": 3, "panda": 4}
"""The lattice's joints: the control point is the origin of link k + 1."""
OBSTACLES = (
    Primitive("box", (0.45, -0.4, 0.15), (0.0, 0.0, 0.3826834, 0.9238795), (0.2, 0.3, 0.1)),
    Primitive("cylinder", (-0.45, -0.45, 0.2), (0.3826834, 0.0, 0.0, 0.9238795), (0.4, 0.06)),
)
"""A box turned 45 deg about z and a cylinder tilted 45 deg about x, clear of the arm."""


def arm_record(name: str, states: int = 5, planner: str = "rrtconnect") -> Record:
    """A record of ``name`` moving straight in joint space from 40 % to 60 % of its joint
    ranges in ``states`` states, among :data:`OBSTACLES` (free of them and of itself: from
    30 % to 70 % the UR5's wrist passes through its forearm)."""
    chain = arm(name)
    lo, hi = chain.lower, chain.upper
    q0, q1 = lo + 0.4 * (hi - lo), lo + 0.6 * (hi - lo)
    joints = q0 + np.linspace(0, 1, states)[:, None] * (q1 - q0)
    control = stick_points(chain, joints)[:, MOVED[name] + 1]
    data = ScenarioData(
        f"straight-{name}",
        tuple(control[-1]),
        tuple(q0),
        (),
        name,
        OBSTACLES,
        tuple(q1),
    )
    params = PlannerParams()
    return Record(
        success=True,
        reason="reached the goal configuration",
        planner=planner,
        scenario=data.name,
        seed=3,
        backend="exact",
        s_sum=states - 1,
        dtheta_sum=float(np.abs(q1 - q0).sum()),
        dx_sum=float(np.linalg.norm(np.diff(control, axis=0), axis=1).sum()),
        extreme_points=(),
        link_radius=params.link_radius,
        goal_tolerance=params.goal_tolerance,
        final_distance=0.0,
        warnings=(),
        params=params,
        checks=0,
        motion_checks=0,
        joints=joints,
        end_points=control,
        scenario_data=data,
    )


@pytest.fixture(scope="module", params=["ur5", "panda"])
def record(request) -> Record:
    return arm_record(request.param)


# the geometry ------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["ur5", "panda", "iiwa"])
def test_the_stick_figure_is_the_chains_frame_origins_then_its_tip(name):
    chain = arm(name)
    rng = np.random.default_rng(560)
    q = rng.uniform(chain.lower, chain.upper, (50, chain.dof))
    pts = stick_points(chain, q)
    assert pts.shape == (50, chain.dof + 2, 3)
    np.testing.assert_allclose(pts[:, :-1], chain.frames(q)[:, :, :3, 3], atol=1e-12)
    np.testing.assert_allclose(pts[:, -1], chain.tip_frame(q)[:, :3, 3], atol=1e-12)
    np.testing.assert_allclose(stick_points(chain, q[7]), pts[7], atol=1e-12)


def test_the_drawn_arm_is_its_stick_figure_from_joint_1(record):
    pic = chain_picture(record)
    fig = pyplot().figure()
    ax = fig.add_subplot(projection="3d")
    for i in pic.poses:
        line, dots = draw_arm(ax, pic.sticks[i], "k", 2.0)
        np.testing.assert_allclose(np.array(line.get_data_3d()).T, pic.sticks[i, 1:])
        np.testing.assert_allclose(np.array(dots.get_data_3d()).T, pic.sticks[i, 1:-1])
    pyplot().close(fig)


def test_the_control_point_is_found_among_the_frame_origins(record):
    chain = arm(record.scenario_data.robot)
    k = MOVED[chain.name] + 1
    assert control_index(chain, record.joints, record.end_points) == k
    pic = chain_picture(record)
    np.testing.assert_allclose(pic.control_path, pic.sticks[:, k])
    off = record.end_points + [0.0, 0.0, 0.05]  # a point of its own: drawn as it is given
    assert control_index(chain, record.joints, off) is None


def test_the_path_is_sampled_densely_its_states_in_it(record):
    pic = chain_picture(record)
    assert np.abs(np.diff(pic.dense, axis=0)).max() <= REPLAY_STEP + 1e-12
    np.testing.assert_allclose(pic.dense[pic.states], record.joints, atol=1e-12)
    assert pic.poses[0] == 0 and pic.poses[-1] == len(pic.dense) - 1 and len(pic.poses) == 6
    assert np.all(np.diff(pic.length) >= 0) and pic.states_marked
    assert len(pic.clearance) == len(pic.dense) and np.all(pic.clearance > 0)
    chord = pic.tip_path[-1] - pic.tip_path[0]  # a straight joint move bends in space
    off = np.linalg.norm(np.cross(pic.tip_path - pic.tip_path[0], chord), axis=1)
    assert off.max() / np.linalg.norm(chord) > 0.01


def test_poses_are_spread_evenly_over_the_joint_motion():
    length = np.r_[0.0, np.cumsum(np.r_[np.full(10, 0.01), [3.0], np.full(10, 0.01)])]
    at = even_poses(length, 6)
    assert at[0] == 0 and at[-1] == len(length) - 1
    assert even_poses(np.zeros(4)) == [0, 3] and even_poses(np.zeros(1)) == [0]


@pytest.mark.parametrize(
    "prim", [*OBSTACLES, Primitive("sphere", (0.1, 0.2, 0.3), (0, 0, 0, 1), (0.2,))]
)
def test_the_obstacles_polygons_lie_on_their_surfaces(prim):
    faces = primitive_faces(prim)
    pts = np.concatenate(faces)
    tol = 0.02 * max(prim.dims) if prim.kind != "box" else 1e-9  # chords of round faces
    assert np.abs(prim.distance(pts)).max() <= tol
    np.testing.assert_allclose(pts.mean(axis=0), prim.center, atol=0.02)


def test_a_polygon_is_cut_to_the_view_box():
    square = np.array([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]])
    lo, hi = np.array([0.0, -2.0, -1.0]), np.array([2.0, 0.5, 1.0])
    cut = clip_polygon(square, lo, hi)
    assert np.all(cut >= lo - 1e-12) and np.all(cut <= hi + 1e-12)
    np.testing.assert_allclose(
        sorted(map(tuple, cut.round(12))), [(0, -1, 0), (0, 0.5, 0), (1, -1, 0), (1, 0.5, 0)]
    )
    assert clip_polygon(square, lo + 5, hi + 5).shape == (0, 3)


# the pictures ------------------------------------------------------------------------------


@pytest.mark.slow
def test_plan_figure_draws_another_arm(record, tmp_path):
    out = save_file(plan_figure(record, f"{record.scenario} (test)"), tmp_path / "p.png", "png")
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size[0] > 1200 and im.size[1] > 700
        image = np.asarray(im.convert("RGB"))
    assert hue_pixels(image, END_POSE_RGBA[:3]) > 200, "the arm at the end"
    assert hue_pixels(image, OBSTACLE_COLOUR, sat=0.1) > 1000, "the obstacles"


@pytest.mark.slow
def test_animate_writes_a_gif_of_another_arm(record, tmp_path):
    out = animate(record, tmp_path / "a.gif", fps=10, max_frames=3)
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 3 and im.size == (880, 760)


def test_the_replay_scene_draws_both_paths_through_the_dense_path(record):
    scene = chain_replay_scene(record)
    pic = scene.picture
    tip, control = (line.points for line in scene.lines)
    np.testing.assert_allclose(tip[[0, -1]], pic.tip_path[[0, -1]])
    np.testing.assert_allclose(control[[0, -1]], record.end_points[[0, -1]], atol=1e-12)


def test_the_gui_needs_a_urdf_and_says_so_on_one_line(record, tmp_path):
    from dataclasses import replace

    table = tmp_path / "arm.toml"
    data = replace(record.scenario_data, robot=str(table))
    with pytest.raises(ReproError, match="needs the arm's URDF") as info:
        replay(replace(record, scenario_data=data), seconds=1.0)
    assert "\n" not in str(info.value) and "DH table" in str(info.value)
    assert gui_urdf("ur5").name == "ur5_spherized.urdf"
    with pytest.raises(ReproError, match="not there"):
        gui_urdf(str(tmp_path / "none.urdf"))


def hue_pixels(image: np.ndarray, colour, tol_deg: float = 6.0, sat: float = 0.35) -> int:
    """The pixels of ``image`` (h, w, 3) of about ``colour``'s hue, coloured (saturation
    over ``sat``) and not black."""
    hsv = rgb_to_hsv(image / 255.0)
    hue = rgb_to_hsv(np.asarray(to_rgb(colour)))[0]
    d = np.abs(hsv[..., 0] - hue)
    d = np.minimum(d, 1 - d)
    return int(((d < tol_deg / 360) & (hsv[..., 1] > sat) & (hsv[..., 2] > 0.15)).sum())


# under Xvfb --------------------------------------------------------------------------------

XVFB = shutil.which("xvfb-run")
SHOW = """
import json, sys
from pathlib import Path
from repro.runs.record import Record
from repro.viz.replay import replay
record = Record.from_json(json.loads(Path(sys.argv[1]).read_text()))
done = replay(record, seconds=2.0, screenshot_to=Path(sys.argv[2]))
print(done.why, done.frames)
"""


@pytest.mark.slow
@pytest.mark.skipif(XVFB is None, reason="xvfb-run is not on PATH (apt-get install xvfb)")
def test_the_window_shows_the_arm_and_the_obstacles(record, tmp_path):
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps(record.to_json()))
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    done = subprocess.run(
        [XVFB, "-a", "-s", "-screen 0 1280x1024x24", sys.executable, "-c", SHOW, plan, "s.png"],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[0] == "time"
    with Image.open(tmp_path / "s.png") as im:
        image = np.asarray(im.convert("RGB"))
    assert hue_pixels(image, END_POSE_RGBA[:3]) > 1000, "the arm"
    assert hue_pixels(image, OBSTACLE_COLOUR, sat=0.2) > 1000, "the obstacles"
