"""``repro show --gui``: a saved plan replayed in PyBullet's window.  Without a display it
is refused on one line; under Xvfb the window draws the arm, the balls and the wrist path
(a screenshot shows them in their colours), ends after ``--gui-seconds``, and ends cleanly
when quit or closed.  The playback and the drawing of debug lines into a screenshot are
tested without a window."""

import os
import shutil
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from matplotlib.colors import rgb_to_hsv, to_rgb
from PIL import Image

from repro.cli import main
from repro.planners.result import REPLAY_STEP
from repro.robot.kinematics import wrist_centre
from repro.runs.saved import saved_plan
from repro.viz.playback import HOLD_S, RATE, SPEEDS, Playback
from repro.viz.replay import replay_scene, thinned
from repro.viz.screenshot import GRID_STEP, Line, captioned, draw_line, floor_and_axes
from repro.viz.style import END_POSE_RGBA, PATH_COLOUR, ball_colour
from repro.viz.window import Controls

XVFB = shutil.which("xvfb-run")
needs_xvfb = pytest.mark.skipif(
    XVFB is None,
    reason="xvfb-run is not on PATH (apt-get install xvfb): the GUI replay needs a display",
)
X11 = sys.platform not in ("darwin", "win32")
NO_DISPLAY = (
    "repro: error: show --gui needs a display (DISPLAY is not set); run it under xvfb-run "
    "or on a desktop"
)
TIMEOUT_S = 300


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("plan") / "plan.json"
    assert main(["plan", "paper-5.2", "--backend", "analytic", "--out", str(path)]) == 0
    return path


def repro(*argv, env=None, cwd=None, timeout=120):
    return subprocess.run(
        [sys.executable, "-m", "repro.cli", *map(str, argv)],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def under_xvfb(script: str, cwd, timeout=TIMEOUT_S):
    """``script`` (bash) run under a fresh Xvfb server of 1280 x 1024 at 24 bits."""
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env["REPRO"] = f"{sys.executable} -m repro.cli"
    return subprocess.run(
        [XVFB, "-a", "-s", "-screen 0 1280x1024x24", "bash", "-c", script],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


# without a display ------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.skipif(not X11, reason="macOS and Windows need no DISPLAY")
def test_without_a_display_it_says_so_on_one_line(plan_file, tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    done = repro("show", plan_file, "--gui", env=env, cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == [NO_DISPLAY]
    assert done.stdout == ""


@pytest.mark.slow
@pytest.mark.skipif(not X11, reason="macOS and Windows need no DISPLAY")
def test_a_display_that_does_not_answer_is_refused_on_one_line(plan_file, tmp_path):
    env = {**os.environ, "DISPLAY": ":7391"}
    done = repro("show", plan_file, "--gui", "--gui-seconds", "1", env=env, cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    (line,) = done.stderr.splitlines()
    assert line.startswith("repro: error: show --gui needs a display (")
    assert "run it under xvfb-run or on a desktop" in line


def refused(capsys, argv, *wanted):
    assert main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in lines[0], lines
    for piece in wanted:
        assert piece in lines[0], lines[0]


def test_the_gui_options_are_checked_before_any_window(plan_file, tmp_path, capsys):
    plan = str(plan_file)
    shot = str(tmp_path / "s.png")
    refused(capsys, ["show", plan], "give --out", "--gui")
    refused(capsys, ["show", plan, "--gui", "--out", shot], "not both")
    refused(capsys, ["show", plan, "--gui", "--screenshot", shot], "--gui-seconds")
    refused(
        capsys,
        ["show", plan, "--gui", "--gui-seconds", "1", "--screenshot", str(tmp_path / "s.jpg")],
        ".png",
    )
    refused(
        capsys, ["show", plan, "--gui-seconds", "1", "--out", shot], "--gui-seconds needs --gui"
    )
    refused(capsys, ["show", plan, "--screenshot", shot, "--out", shot], "--screenshot needs --gui")
    refused(capsys, ["show", str(tmp_path / "none.json"), "--gui"], "no such file")
    for bad in ("0", "-1", "nan", "100000"):
        with pytest.raises(SystemExit):
            main(["show", plan, "--gui", "--gui-seconds", bad])
    for bad in (str(SPEEDS[0] / 2), str(SPEEDS[1] * 2)):
        with pytest.raises(SystemExit):
            main(["show", plan, "--gui", "--gui-speed", bad])
    assert not (tmp_path / "s.png").exists()


def test_the_help_gives_the_gui_options_with_their_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["show", "--help"])
    text = " ".join(capsys.readouterr().out.split())  # as one line: wrapping aside
    for piece in (
        "--gui ",
        "--gui-speed",
        "--gui-seconds",
        "--screenshot",
        "xvfb-run",
        "default 1",
        f"{SPEEDS[0]:g} to {SPEEDS[1]:g}",
        "space",
    ):
        assert piece in text, piece


# the playback, without a window ------------------------------------------------------------


def playback(**kw) -> Playback:
    """A path of 5 planned states, 100 dense configurations apart but the last 40."""
    return Playback(np.array([0, 100, 200, 300, 340]), 341, **kw)


def test_playback_moves_at_its_rate_and_loops_after_a_rest():
    play = playback()
    play.advance(1.0)
    assert play.pos == pytest.approx(RATE) and play.state == 0
    play.advance(100.0)
    assert play.index == 340 and play.state == 4 and play.playing
    play.advance(HOLD_S / 2)
    assert play.index == 340  # resting at the goal
    play.advance(HOLD_S)
    assert play.index == 0 and play.playing


def test_playback_without_loop_stops_at_the_goal_and_play_starts_it_again():
    play = playback(loop=False)
    play.advance(100.0)
    play.advance(0.1)
    assert not play.playing and play.index == 340
    play.act("play")
    assert play.playing and play.index == 0


def test_step_goes_from_planned_state_to_planned_state_and_pauses():
    play = playback()
    play.advance(0.5)
    play.act("step")
    assert not play.playing and play.index == 100 and play.state == 1
    play.act("step")
    assert play.index == 200
    play.act("back")
    play.act("back")
    assert play.index == 0
    play.act("back")
    assert play.index == 0
    for _ in range(6):
        play.act("step")
    assert play.index == 340 and play.state == 4
    play.advance(10.0)
    assert play.index == 340  # paused


def test_speed_keys_double_and_halve_within_the_limits():
    play = playback(speed=1.0)
    play.act("faster")
    assert play.multiple == 2.0
    play.act("slower")
    play.act("slower")
    assert play.multiple == 0.5
    for _ in range(20):
        play.act("faster")
    assert play.multiple == SPEEDS[1]
    play.act("loop")
    assert not play.loop
    play.advance(0.5)
    play.act("restart")
    assert play.index == 0
    with pytest.raises(ValueError, match="no replay action"):
        play.act("jump")


def test_a_path_of_one_state_stays_put():
    play = Playback(np.array([0]), 1)
    play.advance(5.0)
    play.act("step")
    play.act("back")
    assert play.index == 0 and play.state == 0


class FakeGui:
    """The few pybullet calls :class:`Controls` makes, with scripted keys and clicks."""

    B3G_RIGHT_ARROW, B3G_LEFT_ARROW = 65296, 65295
    KEY_IS_DOWN, KEY_WAS_TRIGGERED, KEY_WAS_RELEASED = 1, 2, 4
    COV_ENABLE_GUI = 1

    def __init__(self):
        self.params, self.values, self.keys, self.gui = [], {}, {}, None

    def addUserDebugParameter(self, name, lo, hi, start, physicsClientId):
        self.params.append(name)
        self.values[len(self.params) - 1] = start
        return len(self.params) - 1

    def readUserDebugParameter(self, item, physicsClientId):
        return self.values[item]

    def getKeyboardEvents(self, physicsClientId):
        keys, self.keys = self.keys, {}
        return keys

    def configureDebugVisualizer(self, flag, value, physicsClientId):
        self.gui = value


def test_controls_read_taps_held_keys_and_every_click():
    gui = FakeGui()
    world = type("World", (), {"pybullet": gui, "client": 0})()
    controls = Controls(world, 1.0)
    gui.keys = {ord(" "): 3, gui.B3G_RIGHT_ARROW: 4}  # space down; a tap seen only released
    assert controls.read() == ["play", "step"]
    gui.keys = {ord(" "): 4}  # the release of a press already counted
    assert controls.read() == []
    gui.keys = {ord("g"): 4, ord("x"): 3}  # the side panel; a key of no action
    assert controls.read() == [] and gui.gui is True
    gui.values[0] = 2  # play / pause clicked twice
    gui.values[len(gui.params) - 1] = 3.5  # the speed slider
    seen = [a for _ in range(len(gui.params)) for a in controls.read()]
    assert seen == ["play", "play"] and controls.speed == 3.5
    gui.keys = {ord("q"): 3}
    assert controls.read() == ["quit"]


# debug lines in a screenshot ----------------------------------------------------------------


def test_a_screenshot_has_a_caption_a_floor_grid_and_the_base_axes():
    """The screenshot once had no overlay, floor or axes: a caption band names the plan
    and the status line above the image, a grid on multiples of its step lies under the
    scene's extent at the floor's height, and the base frame's axes stand at the origin."""
    image = np.full((60, 200, 3), 90, dtype=np.uint8)
    out = captioned(image, ["paper-5.1: improved, seed 0; reached the goal", "state 3 of 9"])
    band = out.shape[0] - 60
    assert out.shape[1:] == (200, 3) and band > 30 and (out[band:] == image).all()
    assert (out[:band] == 255).mean() > 0.8 and (out[:band] < 100).any()  # dark text on white
    lines = floor_and_axes(np.array([[-0.3, -0.1, 0.5], [0.6, 0.4, 0.2]]), -0.7)
    grid, axes = lines[:-3], lines[-3:]
    ends = np.concatenate([g.points for g in grid])
    assert (ends[:, 2] == -0.7).all()
    assert np.allclose(ends[:, :2] / GRID_STEP, np.round(ends[:, :2] / GRID_STEP))
    assert ends[:, 0].min() <= -0.3 - GRID_STEP and ends[:, 0].max() >= 0.6 + GRID_STEP
    assert [tuple(a.points[1].round(3)) for a in axes] == [(0.2, 0, 0), (0, 0.2, 0), (0, 0, 0.2)]
    wide = floor_and_axes(np.array([[-900.0, -900.0, 0.0], [900.0, 900.0, 1.0]]), 0.0)
    assert len(wide) <= 2 * 40 + 3  # wider squares, not 14,000 lines


def test_a_debug_line_is_drawn_where_nothing_nearer_hides_it():
    w = h = 64
    view = np.eye(4)  # the camera at the origin looking along -z
    near, far = 0.01, 100.0
    proj = np.array(
        [
            [1.0, 0, 0, 0],
            [0, 1.0, 0, 0],
            [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
            [0, 0, -1.0, 0],
        ]
    )

    def buffer(distance):  # OpenGL's depth of a surface ``distance`` in front
        ndc = (-(far + near) / (near - far) * distance + 2 * far * near / (near - far)) / distance
        return (ndc + 1) / 2

    depth = np.full((h, w), 1.0)
    depth[:, : w // 2] = buffer(2.0)  # a wall 2 m away fills the left half
    image = np.zeros((h, w, 3), dtype=np.uint8)
    line = Line(np.array([[-1.5, 0.0, -3.0], [1.5, 0.0, -3.0]]), (1.0, 0.0, 0.0), 3.0)
    draw_line(image, depth, view, proj, line)  # 3 m away: behind the wall, in front elsewhere
    red = image[..., 0] == 255
    assert not red[:, : w // 2 - 1].any()  # (a line 3 px wide reaches 1 px past its end)
    assert red[:, w // 2 :].sum() > 40
    rows = np.flatnonzero(red.any(axis=1))
    assert rows.min() >= h // 2 - 3 and rows.max() <= h // 2 + 2  # 3 px wide, at the middle


def test_a_path_of_two_far_apart_states_is_replayed_as_its_motion(plan_file):
    record = saved_plan(plan_file)
    ends = record.joints[[0, -1]]
    two = replace(record, joints=ends, end_points=wrist_centre(ends))
    scene = replay_scene(two)
    span = np.abs(ends[1] - ends[0]).max()
    assert len(scene.dense) >= span / REPLAY_STEP and list(scene.states) == [
        0,
        len(scene.dense) - 1,
    ]
    assert np.abs(np.diff(scene.dense, axis=0)).max() <= REPLAY_STEP + 1e-12
    path = scene.lines[0].points
    np.testing.assert_allclose(path[[0, -1]], wrist_centre(ends), atol=1e-12)
    chord = path[-1] - path[0]  # the wrist's path bends: it is the joint motion's, not a jump
    off = np.linalg.norm(np.cross(path - path[0], chord), axis=1) / np.linalg.norm(chord)
    assert len(path) > 100 and off.max() > 0.01
    assert len(scene.clearance) == len(scene.dense)


def test_a_long_path_is_thinned_to_its_segments_with_its_ends():
    pts = np.random.default_rng(0).normal(size=(5000, 3))
    out = thinned(pts, 100)
    assert len(out) == 101
    np.testing.assert_array_equal(out[[0, -1]], pts[[0, -1]])
    np.testing.assert_array_equal(thinned(pts[:50], 100), pts[:50])


# under Xvfb -------------------------------------------------------------------------------


def hue_pixels(image: np.ndarray, colour, tol_deg: float = 6.0) -> int:
    """The pixels of ``image`` (h, w, 3) whose hue is within ``tol_deg`` of ``colour``'s and
    that are coloured (saturation > 0.35) and not black: a shaded surface of that colour."""
    hsv = rgb_to_hsv(image / 255.0)
    hue = rgb_to_hsv(np.asarray(to_rgb(colour)))[0]
    d = np.abs(hsv[..., 0] - hue)
    d = np.minimum(d, 1 - d)
    return int(((d < tol_deg / 360) & (hsv[..., 1] > 0.35) & (hsv[..., 2] > 0.15)).sum())


@pytest.mark.slow
@needs_xvfb
def test_the_window_draws_the_arm_the_balls_and_the_path(plan_file, tmp_path):
    done = under_xvfb(
        f'$REPRO show "{plan_file}" --gui --gui-seconds 3 --screenshot shot.png', tmp_path
    )
    assert done.returncode == 0, done.stderr
    err = done.stderr.splitlines()
    assert err[0].startswith("repro show --gui: keys: space play/pause")
    assert "wrote shot.png" in err[-1] and "Traceback" not in done.stderr
    assert done.stdout == ""  # PyBullet's chatter is dropped
    with Image.open(tmp_path / "shot.png") as im:
        assert im.format == "PNG" and im.size[0] >= 640
        image = np.asarray(im.convert("RGB"))
    assert (image[:30] == 255).mean() > 0.8 and (image[:30] < 100).any(), "the caption"
    assert hue_pixels(image, END_POSE_RGBA[:3]) > 1000, "the arm"
    for b in range(3):
        assert hue_pixels(image, ball_colour(b)) > 1000, f"ball {b + 1}"
    path = np.round(255 * np.asarray(to_rgb(PATH_COLOUR))).astype(np.uint8)
    assert (image == path).all(axis=2).sum() > 300, "the wrist path"


XDOTOOL = shutil.which("xdotool")
needs_xdotool = pytest.mark.skipif(
    XDOTOOL is None, reason="xdotool is not on PATH (apt-get install xdotool): it presses keys"
)
WINDOW = 'W=$(xdotool search --sync --name "Bullet" | head -1); sleep 4'
"""Wait for PyBullet's window (and a little for the scene in it)."""


@pytest.mark.slow
@needs_xvfb
@needs_xdotool
def test_q_ends_the_replay(plan_file, tmp_path):
    script = (
        f'$REPRO show "{plan_file}" --gui --gui-seconds 60 & {WINDOW}; '
        "xdotool windowfocus $W key q; wait $!"
    )
    done = under_xvfb(script, tmp_path)
    assert done.returncode == 0, done.stderr
    assert "until quit" in done.stderr.splitlines()[-1], done.stderr


@pytest.mark.slow
@needs_xvfb
@needs_xdotool
def test_closing_the_window_ends_the_command_cleanly(plan_file, tmp_path):
    script = (
        f'$REPRO show "{plan_file}" --gui --gui-seconds 60 & {WINDOW}; '
        "xdotool windowkill $W; wait $!"
    )  # what a window manager does
    done = under_xvfb(script, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stderr.splitlines()[-1].endswith("until the window was closed"), done.stderr
    assert "Traceback" not in done.stderr
