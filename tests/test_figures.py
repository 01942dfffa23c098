"""The figures as a reader needs them: Figs. 2 and 4 (3-D with depth cues, and the PyBullet
renders) with labels, units and a closest approach measured on the executed path, never
typed; the animations rendered from the PyBullet world, wide and small; the benchmark
figures' planners in legends of at most seven, the families named; and every file the
same bytes when drawn again."""

import dataclasses
import hashlib

import numpy as np
import pybullet
import pytest
from numpy.testing import assert_allclose
from PIL import Image

from repro.paper.figures import fig_arm, fig_bullet
from repro.planners.registry import PLANNERS
from repro.runs.execute import execute
from repro.runs.store import ResultDir
from repro.runs.task import Task
from repro.studies import benchmark_figures
from repro.viz.animate import animate
from repro.viz.approach import closest_approach, profile
from repro.viz.bullet_figure import bullet_figure
from repro.viz.depth import hidden, runs
from repro.viz.plan import plan_figure
from repro.viz.scene import Camera
from repro.viz.style import pyplot
from repro.world.obstacles import Ball

MAX_LEGEND = 7


@pytest.fixture(scope="module")
def plan(tmp_path_factory):
    """The improved planner's run of Sec. 5.2 (three balls), planned on the analytic world."""
    store = ResultDir(tmp_path_factory.mktemp("res"))
    (record,) = execute([Task.make("paper-5.2", "improved", 0, "analytic")], store, 1, False)
    assert record.success and record.min_clearance is not None
    return record


@pytest.fixture(scope="module")
def no_balls(plan):
    sd = dataclasses.replace(plan.scenario_data, balls=())
    return dataclasses.replace(plan, scenario_data=sd, min_clearance=None)


def digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def texts(fig) -> list[str]:
    """Every text of a figure: titles, labels, annotations, legend entries."""
    return [t.get_text() for t in fig.findobj(lambda a: hasattr(a, "get_text"))]


def legend_sizes(fig) -> list[int]:
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    return [len(leg.get_texts()) for leg in legends]


def test_the_closest_approach_is_the_records_min_clearance(plan):
    ap = closest_approach(plan.joints, plan.scenario_data.balls, plan.link_radius)
    assert_allclose(ap.clearance, plan.min_clearance, rtol=0, atol=1e-12)
    assert_allclose(np.linalg.norm(ap.on_ball - ap.on_link), ap.clearance, atol=1e-12)
    ball = plan.scenario_data.balls[ap.ball]
    assert_allclose(np.linalg.norm(ap.on_ball - ball.c), ball.radius, atol=1e-12)
    prof = profile(plan.joints, plan.scenario_data.balls, plan.link_radius)
    assert prof.clearance.shape == (len(prof.s), 3) and prof.s[-1] == len(plan.joints) - 1
    assert np.all(np.diff(prof.s) > 0) and prof.clearance.min() == ap.clearance


def test_a_ball_hides_what_lies_behind_it():
    ball = [Ball((0.0, 0.0, 0.0), 1.0)]
    pts = [[0, 0, -2.0], [0, 0, 2.0], [2.0, 0, 0], [0.3, 0, 0], [0.9, 0, -3.0]]
    assert hidden(pts, ball, [0, 0, 1]).tolist() == [True, False, False, True, True]
    line = np.arange(6.0)[:, None] * [1.0, 0, 0]
    parts = list(runs(line, np.array([0, 0, 1, 1, 0, 0], dtype=bool)))
    assert [m for m, _ in parts] == [False, True, False]
    assert [len(r) for _, r in parts] == [3, 3, 2]  # each run ends where the next begins


def test_the_camera_is_pybullets():
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        cam = Camera((0.3, -0.1, 0.2), 2.5, 40.0, -18.0, 760, 640)
        view = pybullet.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=cam.target,
            distance=cam.distance,
            yaw=cam.yaw,
            pitch=cam.pitch,
            roll=0,
            upAxisIndex=2,
            physicsClientId=cid,
        )
        proj = pybullet.computeProjectionMatrixFOV(
            fov=cam.fov, aspect=760 / 640, nearVal=0.05, farVal=20.0, physicsClientId=cid
        )
    finally:
        pybullet.disconnect(cid)
    assert_allclose(np.reshape(view, (4, 4)).T, cam.view(), atol=1e-6)
    assert_allclose(np.reshape(proj, (4, 4)).T, cam.projection(), atol=1e-6)
    (px,) = cam.project([cam.target])
    assert_allclose(px, [380, 320], atol=1e-6)


def test_the_3d_figure_has_depth_cues_labels_and_the_clearance(plan):
    fig = plan_figure(plan, "Fig. 4: path plan of three obstacles (Sec. 5.2)")
    try:
        ax3 = next(ax for ax in fig.axes if ax.name == "3d")
        assert (ax3.get_xlabel(), ax3.get_ylabel(), ax3.get_zlabel()) == ("x [m]", "y [m]", "z [m]")
        assert ax3._focal_length == np.inf  # orthographic: hidden parts are computed for it
        flat = [ax for ax in fig.axes if ax.name != "3d"]
        assert len(flat) == 3
        for ax in flat:  # every axis has its unit, but the step count
            assert ax.get_xlabel() in ("step s", "x [m]") and ax.get_ylabel().endswith("]")
        assert any(ax.get_ylabel() == "clearance [mm]" for ax in flat)
        words = " ".join(texts(fig))
        mm = f"{1e3 * plan.min_clearance:.1f} mm"
        assert mm in fig._suptitle.get_text() and f"closest: {mm}" in words
        assert "where a ball hides it" in words and "top view" in words and "side view" in words
        for b in range(1, 4):
            assert f"ball {b}" in words
        assert max(legend_sizes(fig)) <= 11
        w, h = fig.get_size_inches() * pyplot().rcParams["savefig.dpi"]
        assert w >= 1600 and h >= 900
    finally:
        pyplot().close(fig)


@pytest.mark.slow
def test_the_render_shows_two_views_every_ball_and_the_closest_approach(plan):
    fig = bullet_figure(plan, "Fig. 4")
    try:
        views = [ax for ax in fig.axes if ax.get_images()]
        assert len(views) == 2
        for ax in views:
            img = ax.get_images()[0].get_array()
            assert img.shape[1] >= 700 and img.shape[2] == 3
            words = [t.get_text() for t in ax.texts]
            for b, ball in enumerate(plan.scenario_data.balls, start=1):
                assert f"ball {b}, r = {ball.radius:.2f} m" in words
            assert f"closest: {1e3 * plan.min_clearance:.0f} mm" in words
            assert ax.get_title().startswith("view ") and "azimuth" in ax.get_title()
        assert f"{1e3 * plan.min_clearance:.1f} mm" in fig._suptitle.get_text()
        assert max(legend_sizes(fig)) <= 8
    finally:
        pyplot().close(fig)


@pytest.mark.slow
def test_figs_2_and_4_are_the_same_bytes_when_drawn_again(plan, tmp_path):
    paths = {}
    for run in ("a", "b"):
        (tmp_path / run).mkdir()
        out = fig_arm(plan, tmp_path / run / "fig04", "Fig. 4")
        out.append(fig_bullet(plan, tmp_path / run / "fig04_bullet", "Fig. 4"))
        paths[run] = out
    for a, b in zip(paths["a"], paths["b"], strict=True):
        assert digest(a) == digest(b), a.name
    with Image.open(paths["a"][2]) as im:
        assert im.size[0] >= 1400


@pytest.mark.slow
def test_the_animation_is_rendered_wide_small_and_the_same_again(plan, tmp_path):
    a, b = tmp_path / "a.gif", tmp_path / "b.gif"
    animate(plan, a, max_frames=4)
    animate(plan, b, max_frames=4)
    assert digest(a) == digest(b)
    with Image.open(a) as im:
        assert im.size[0] >= 800 and im.n_frames == 4
        im.seek(1)
        frame = np.asarray(im.convert("RGB"))
    assert a.stat().st_size < 3e6 / 7  # 30 frames stay under 3 MB
    colours = len(np.unique(frame.reshape(-1, 3), axis=0))
    assert colours > 30  # shaded balls and arms, not a line drawing


@pytest.mark.slow
def test_a_plan_without_balls_is_drawn_too(no_balls, tmp_path):
    assert closest_approach(no_balls.joints, (), no_balls.link_radius) is None
    for make in (plan_figure, bullet_figure):
        fig = make(no_balls, "no balls")
        assert not any(t.startswith("closest:") for t in texts(fig))
        pyplot().close(fig)
    animate(no_balls, tmp_path / "n.gif", max_frames=2)
    with Image.open(tmp_path / "n.gif") as im:
        assert im.n_frames == 2


def _bench_records(plan):
    """Benchmark-like records (every built-in planner, both families, two counts), made up
    from one real record: only what the figures read varies."""
    rng = np.random.default_rng(7)
    out = []
    for fam in ("head-on", "paper-like"):
        for c in (1, 2):
            for i in range(3):
                for p in PLANNERS:
                    out.append(
                        dataclasses.replace(
                            plan,
                            planner=p,
                            scenario=f"bench-{fam}-{c}b-{i}",
                            success=bool(rng.random() < 0.8),
                            checks=int(rng.integers(10, 10_000)),
                            dx_sum=float(rng.uniform(1, 3)),
                            timing={"plan_s": float(rng.uniform(1e-4, 0.5))},
                            tags={"obstacles": c, "family": fam},
                        )
                    )
    return out


@pytest.mark.slow
def test_the_benchmark_figures_keep_legends_short_and_name_the_family(plan, tmp_path, monkeypatch):
    records = _bench_records(plan)
    planners = list(PLANNERS)
    groups = benchmark_figures.planner_groups(planners)
    members = [p for _, m in groups for p in m]
    assert sorted(members) == sorted(planners) and len(members) == len(set(members))
    assert all(len(m) <= MAX_LEGEND for _, m in groups)
    drawn = {}
    save = benchmark_figures.save

    def keep(fig, stem):
        drawn[stem.name] = (legend_sizes(fig), " ".join(texts(fig)))
        return save(fig, stem)

    monkeypatch.setattr(benchmark_figures, "save", keep)
    paths = benchmark_figures.write_figures(records, tmp_path)
    assert set(drawn) == {"benchmark_success", "benchmark_budget", "benchmark_distributions"}
    for name, (sizes, words) in drawn.items():
        assert sizes and max(sizes) <= MAX_LEGEND, (name, sizes)
        assert "head-on" in words and "paper-like" in words, name
    assert "[%]" in drawn["benchmark_success"][1] and "[s]" in drawn["benchmark_budget"][1]
    first = [digest(p) for p in paths]
    monkeypatch.setattr(benchmark_figures, "save", save)
    (tmp_path / "again").mkdir()
    again = benchmark_figures.write_figures(records, tmp_path / "again")
    assert [digest(p) for p in again] == first
