"""The cache key sees every planning source: a change to any module below the presentation
layers (the kernels and top-level modules included) changes it; a change to a figure,
report or command-line module does not; a plug-in's own sources join it."""

import shutil

import pytest

from repro.planners.registry import PLANNERS, PlannerSpec
from repro.runs.task import PACKAGE, PRESENTATION, Task, code_hash, planning_sources, source_hash


@pytest.fixture(scope="module")
def copy(tmp_path_factory):
    root = tmp_path_factory.mktemp("pkg") / "repro"
    shutil.copytree(PACKAGE, root, ignore=shutil.ignore_patterns("__pycache__"))
    return root


def _touched(path, root):
    before = path.read_bytes()
    path.write_bytes(before + b"\n# touched\n")
    try:
        return source_hash(root)
    finally:
        path.write_bytes(before)


def test_the_planning_sources_are_everything_below_the_presentation_layers(copy):
    sources = {p.relative_to(copy).as_posix() for p in planning_sources(copy)}
    every = {p.relative_to(copy).as_posix() for p in copy.rglob("*.py")}
    must = {"kernels/step.py", "kernels/motion.py", "numbers.py", "errors.py"}
    must |= {"planners/field.py", "world/analytic.py", "robot/kinematics.py"}
    assert must <= sources
    assert every - sources == {s for s in every if s.split("/")[0] in PRESENTATION}


@pytest.mark.slow
def test_touching_any_planning_source_changes_the_key(copy):
    base = source_hash(copy)
    unchanged = [p for p in planning_sources(copy) if _touched(p, copy) == base]
    assert unchanged == []
    assert source_hash(copy) == base  # every file restored


@pytest.mark.parametrize("layer", PRESENTATION)
def test_touching_a_presentation_module_keeps_the_key(copy, layer):
    base = source_hash(copy)
    for path in sorted((copy / layer).rglob("*.py")):
        assert _touched(path, copy) == base, path


def test_a_plug_in_planners_sources_key_its_tasks(tmp_path, monkeypatch):
    module = tmp_path / "my_planner.py"
    module.write_text("STEP = 1\n")
    spec = PlannerSpec("plug-in", PLANNERS["improved"].solve, "a plug-in", sources=(module,))
    monkeypatch.setitem(PLANNERS, "plug-in", spec)
    first = Task.make("paper-5.1", "plug-in", 0, "analytic")
    assert first.code != code_hash()
    module.write_text("STEP = 2\n")
    code_hash.cache_clear()
    assert Task.make("paper-5.1", "plug-in", 0, "analytic").task_id != first.task_id
    assert Task.make("paper-5.1", "improved", 0, "analytic").code == code_hash()


def test_the_fallback_installed_keys_improved_complete_only(monkeypatch):
    import repro.planners.complete as complete

    ids = {}
    for ompl in (True, False):
        monkeypatch.setattr(complete, "ompl_installed", lambda ompl=ompl: ompl)
        ids[ompl] = {p: Task.make("paper-5.1", p).task_id for p in ("improved", "baseline")}
        ids[ompl]["complete"] = Task.make("paper-5.1", "improved-complete").task_id
    assert ids[True]["complete"] != ids[False]["complete"]
    assert ids[True]["improved"] == ids[False]["improved"]
    assert ids[True]["baseline"] == ids[False]["baseline"]


def test_a_task_without_a_variant_keeps_its_id():
    """The ids of tasks before planners had variants (committed results are keyed by them)."""
    assert Task("t", "n").task_id == "cc5635e6c9bf3aaa64e5"
    task = Task("t", "n", "improved-complete", 3, "analytic", (("b", 1.0),), (), "abc")
    assert task.task_id == "984b20b5a8b6a0ff7793"


def test_a_plug_in_keys_the_same_wherever_it_is_installed(tmp_path):
    here, there = tmp_path / "a" / "site", tmp_path / "b" / "other" / "site"
    for root in (here, there):
        (root / "pkg" / "sub").mkdir(parents=True)
        (root / "pkg" / "__init__.py").write_text("X = 1\n")
        (root / "pkg" / "sub" / "m.py").write_text("Y = 2\n")
    files = ("pkg/__init__.py", "pkg/sub/m.py")
    keys = [source_hash(PACKAGE, tuple(root / f for f in files)) for root in (here, there)]
    assert keys[0] == keys[1] != source_hash(PACKAGE)
    (there / "pkg" / "sub" / "m.py").write_text("Y = 3\n")
    assert source_hash(PACKAGE, tuple(there / f for f in files)) != keys[0]
