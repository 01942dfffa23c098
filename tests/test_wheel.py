"""A wheel installed anywhere reproduces the paper in an empty folder.

The wheel is built from a copy of the sources (``pip wheel``, with build isolation, as a
user would build it) and installed without its dependencies into a fresh virtual
environment; the dependencies come from this test's own environment through a ``.pth``
line, so the test does not download and compile them again.  Nothing of the source tree
is on that environment's path: ``import repro`` finds the installed wheel only.
"""

import shutil
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TEXT_OUTPUTS = (
    "REPORT.md",
    "figures/*.md",
    "figures/*.csv",
    "figures/*.json",
    "scenarios/**/*.toml",
)
"""Outputs that must come out byte for byte as committed."""
PER_RUN = ("figures/resources.md",)
"""Outputs that say what the run cost on its machine: made, but different every run."""
RENDERS = ("figures/fig02_bullet.png", "figures/fig04_bullet.png")
"""PyBullet's renders, compared pixel by pixel within :data:`RENDER_TOLERANCE`; every
other picture byte for byte."""
RENDER_TOLERANCE = (0.001, 8)
"""(share of pixels, channel levels of 255): a render may differ from the committed one in
at most 0.1 % of its pixels, each by at most 8 levels.  One made on a second machine with
the same CPU model differed in 10 pixels by at most 3 levels (docs/reproduce.md)."""


def _run(cmd: list, cwd: Path, timeout: float) -> subprocess.CompletedProcess:
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, f"{cmd}: exit {done.returncode}\n{done.stderr[-3000:]}"
    return done


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The ``bin`` folder of a fresh environment with the wheel installed."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
    shutil.copytree(ROOT / "repro", src / "repro", ignore=ignore)
    pip = [sys.executable, "-m", "pip"]
    _run([*pip, "wheel", "--no-deps", "-q", "-w", str(tmp / "dist"), str(src)], tmp, 600)
    (wheel,) = (tmp / "dist").glob("zhaolv_apf-*.whl")  # the distribution's own name
    env = tmp / "env"
    venv.create(env, with_pip=False)
    python = env / "bin" / "python"
    purelib = _run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                   tmp, 60).stdout.strip()
    (Path(purelib) / "repro-test-dependencies.pth").write_text(
        sysconfig.get_paths()["purelib"] + "\n"
    )
    _run([*pip, "--python", str(python), "install", "--no-deps", "-q", str(wheel)], tmp, 600)
    where = _run([str(python), "-c", "import repro; print(repro.__file__)"], tmp, 60).stdout
    assert Path(where.strip()).is_relative_to(purelib), where
    name = "import importlib.metadata as m; print(m.distribution('zhaolv-apf').entry_points)"
    assert "repro.cli:entry" in _run([str(python), "-c", name], tmp, 60).stdout
    return env / "bin"


@pytest.mark.slow
def test_reproduce_from_a_wheel_in_an_empty_folder(installed, tmp_path):
    run = tmp_path / "empty"
    run.mkdir()
    _run([str(installed / "repro"), "reproduce", "--no-progress"], run, 1800)
    for n in range(2, 15):
        for ext in ("png", "pdf"):
            assert (run / "figures" / f"fig{n:02d}.{ext}").is_file(), (n, ext)
    for name in ("table4", "table5", "table6", "table7", "sweep", "calibration"):
        assert (run / "figures" / f"{name}.md").is_file(), name
    for gif in ("anim_paper-5.1.gif", "anim_paper-5.2.gif"):
        assert (run / "figures" / gif).is_file(), gif
    for rel in PER_RUN:
        assert (run / rel).is_file(), rel
    made = [
        p
        for pattern in TEXT_OUTPUTS
        for p in sorted(run.glob(pattern))
        if str(p.relative_to(run)) not in PER_RUN
    ]
    assert len(made) >= 1 + 4 + 36, [str(p) for p in made]
    for path in made:
        rel = path.relative_to(run)
        committed = ROOT / rel
        assert committed.is_file(), f"{rel} is made but not committed"
        assert path.read_bytes() == committed.read_bytes(), f"{rel} differs from the committed one"
    for path in sorted((run / "figures").glob("*.png")):
        rel = str(path.relative_to(run))
        if rel in RENDERS:
            share, levels = render_difference(path, ROOT / rel)
            assert share <= RENDER_TOLERANCE[0], (rel, share, levels)
            assert levels <= RENDER_TOLERANCE[1], (rel, share, levels)
        else:
            assert path.read_bytes() == (ROOT / rel).read_bytes(), f"{rel} differs as committed"


def render_difference(made: Path, committed: Path) -> tuple[float, int]:
    """(share of pixels that differ, largest difference in channel levels) of two PNGs."""
    import numpy as np
    from matplotlib.image import imread

    a, b = (np.round(imread(p) * 255).astype(int) for p in (made, committed))
    assert a.shape == b.shape, (made, a.shape, b.shape)
    diff = np.abs(a - b).max(axis=-1)
    return float((diff > 0).mean()), int(diff.max())


@pytest.mark.slow
def test_wheel_commands_write_only_where_told(installed, tmp_path):
    """``repro urdf`` with no ``--out`` writes under the current folder, and a builder's
    ``--out-dir`` takes all its outputs there, the scenario sets it generates included."""
    _run([str(installed / "repro"), "urdf"], tmp_path, 120)
    assert (tmp_path / "urdf" / "puma560.urdf").read_text() == (
        ROOT / "urdf" / "puma560.urdf"
    ).read_text()
    out = tmp_path / "made" / "here"
    _run([str(installed / "repro"), "tables", "table5", "--no-progress", "--out-dir", str(out),
          "--backend", "analytic", "--workers", "1"], tmp_path, 600)
    assert (out / "figures" / "table5.md").is_file()
    assert (out / "scenarios" / "table5" / "s1.toml").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["made", "urdf"]
