"""The README's two examples run as they stand, on the analytic backend: the Python API
example, and the plug-in example installed as a throw-away distribution (its module and a
hand-written ``*.dist-info`` whose entry points are the README's TOML) and planned through
``repro.plan``."""

import re
import sys
import tomllib
from pathlib import Path

import pytest

import repro
from repro.planners import catalogue
from repro.planners.catalogue import GROUP

README = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")


def fenced(marker: str, language: str) -> list[str]:
    """The ``language`` code blocks between ``<!-- marker -->`` and ``<!-- /marker -->``."""
    m = re.search(rf"<!-- {marker} -->(.*?)<!-- /{marker} -->", README, re.S)
    assert m, f"README.md has no <!-- {marker} --> block"
    return re.findall(rf"^```{language}\n(.*?)^```", m.group(1), re.S | re.M)


def test_the_api_example_runs(tmp_path, monkeypatch, capsys) -> None:
    (code,) = fenced("api-example", "python")
    assert 'backend="analytic"' in code
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md (api-example)", "exec"), {"__name__": "__main__"})
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("True ")
    assert [line.split()[0] for line in out[-2:]] == ["improved", "baseline"]


@pytest.fixture
def plugin(tmp_path, monkeypatch):
    """The README's plug-in installed on ``sys.path``: its planner names, by entry point."""
    (code,) = fenced("plugin-example", "python")
    (toml,) = fenced("plugin-example", "toml")
    points = tomllib.loads(toml)["project"]["entry-points"][GROUP]
    modules = {value.partition(":")[0] for value in points.values()}
    assert len(modules) == 1, points
    (module,) = modules
    file = tmp_path.joinpath(*module.split(".")).with_suffix(".py")
    file.parent.mkdir(parents=True, exist_ok=True)
    for folder in file.relative_to(tmp_path).parents[:-1]:
        (tmp_path / folder / "__init__.py").touch()
    file.write_text(code, encoding="utf-8")
    info = tmp_path / "readme_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: readme-plugin\nVersion: 0.1\n")
    lines = [f"{name} = {value}" for name, value in points.items()]
    (info / "entry_points.txt").write_text(f"[{GROUP}]\n" + "\n".join(lines) + "\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    catalogue.plugin_points.cache_clear()
    yield list(points)
    catalogue.plugin_points.cache_clear()
    for name in [m for m in sys.modules if m == module or m.startswith(module + ".")]:
        del sys.modules[name]


@pytest.mark.parametrize("scenario", ["paper-5.1", "paper-5.2"])
def test_the_plugin_example_plans(plugin, scenario) -> None:
    (name,) = plugin
    assert name in repro.planner_names()
    result = repro.plan(scenario, planner=name, backend="analytic", seed=0)
    assert result.success, result.reason
    assert result.planner == name and result.joints.shape[1] == 6
    assert result.final_distance <= result.params.goal_tolerance
    assert result.checks > 0  # its own use of the checker, counted


@pytest.mark.slow
def test_the_quick_start_reaches_a_plan_and_its_picture(tmp_path) -> None:
    """The README's quick start, its ``repro`` lines run as they stand by the console
    script of this environment (``make install`` and ``source`` make that environment)."""
    import shlex
    import subprocess

    (block,) = fenced("quick-start", "sh")
    lines = [line.split("#")[0].strip() for line in block.splitlines()]
    assert lines[:2] == ["make install", "source .venv/bin/activate"]
    script = Path(sys.executable).with_name("repro")
    for line in lines[2:]:
        argv = shlex.split(line)
        assert argv[0] == "repro", line
        done = subprocess.run([str(script), *argv[1:]], cwd=tmp_path, capture_output=True,
                              text=True, timeout=300)
        assert done.returncode == 0, (line, done.stderr)
    with open(tmp_path / "p.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
