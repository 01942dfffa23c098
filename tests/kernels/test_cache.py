"""numba's on-disk cache is a convenience: with no writable cache folder, a damaged entry or
an entry that cannot be written, the kernels compile without it and say why, once."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import repro

TINY = """\
import sys
sys.path.insert(0, {package!r})
from repro.kernels.jit import kernel

@kernel
def twice(x):
    return 2 * x

print(twice(21))
"""
"""A module with one kernel, quick to compile."""


def run(args, env, cwd=None):
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1", **env}
    return subprocess.run(args, capture_output=True, text=True, env=env, cwd=cwd)


def unwritable(tmp_path: Path) -> dict[str, str]:
    """The environment of a process for which no folder numba caches in is writable (a path
    under a regular file cannot be created, also by root)."""
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    return {"NUMBA_CACHE_DIR": str(blocker / "numba"), "XDG_CACHE_HOME": str(blocker / "xdg")}


def installed_copy(tmp_path: Path) -> Path:
    """A copy of the package whose own folders hold no writable ``__pycache__``."""
    root = tmp_path / "site"
    shutil.copytree(Path(repro.__file__).parent, root / "repro",
                    ignore=shutil.ignore_patterns("__pycache__"))
    for folder in [root / "repro", *(root / "repro").rglob("*")]:
        if folder.is_dir():
            (folder / "__pycache__").write_text("")
    return root


@pytest.mark.slow
def test_no_writable_cache_folder_is_one_line_not_an_error(tmp_path):
    site = installed_copy(tmp_path)
    env = {**unwritable(tmp_path), "PYTHONPATH": str(site)}
    help_ = run([sys.executable, "-m", "repro.cli", "--help"], env, cwd=tmp_path)
    assert (help_.returncode, help_.stderr) == (0, "")  # --help compiles nothing
    (site / "__pycache__").write_text("")
    (site / "tiny.py").write_text(TINY.format(package=str(site)))
    tiny = run([sys.executable, str(site / "tiny.py")], env)
    assert (tiny.returncode, tiny.stdout, tiny.stderr.count("\n")) == (0, "42\n", 1), tiny.stderr
    assert "no writable folder for numba's cache" in tiny.stderr


@pytest.mark.slow
def test_damaged_entry_is_recompiled_and_rewritten(tmp_path):
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    (tmp_path / "tiny.py").write_text(TINY.format(package=str(Path(repro.__file__).parents[1])))
    tiny = [sys.executable, str(tmp_path / "tiny.py")]
    first = run(tiny, env)
    assert (first.returncode, first.stdout, first.stderr) == (0, "42\n", "")
    (entry,) = (tmp_path / "cache").rglob("*.nbc")
    entry.write_bytes(entry.read_bytes()[:20])
    damaged = run(tiny, env)
    assert (damaged.returncode, damaged.stdout) == (0, "42\n"), damaged.stderr
    assert damaged.stderr.count("\n") == 1 and "is damaged" in damaged.stderr
    again = run(tiny, env)
    assert (again.returncode, again.stdout, again.stderr) == (0, "42\n", "")


@pytest.mark.slow
def test_cache_entry_that_cannot_be_written_is_one_line(tmp_path):
    full = (
        "import errno, os\n"
        "from numba.core.caching import IndexDataCacheFile\n"
        "def no_space(self, name, data):\n"
        "    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))\n"
        "IndexDataCacheFile._save_data = no_space\n"
    )
    (tmp_path / "tiny.py").write_text(
        full + TINY.format(package=str(Path(repro.__file__).parents[1]))
    )
    out = run([sys.executable, str(tmp_path / "tiny.py")], {"NUMBA_CACHE_DIR": str(tmp_path / "c")})
    assert (out.returncode, out.stdout) == (0, "42\n"), out.stderr
    assert out.stderr.count("\n") == 1
    assert "cannot be written (No space left on device)" in out.stderr
    assert str(tmp_path / "c") in out.stderr


def test_the_compile_notice_says_whether_later_runs_load_the_cache(monkeypatch, capsys):
    import repro.kernels.jit as jit
    from repro.cli.warmup import NOTICE, NOTICE_NO_CACHE, say_compiling

    say_compiling()
    monkeypatch.setattr(jit, "_off", True)
    say_compiling()
    assert capsys.readouterr().err.splitlines() == [NOTICE, NOTICE_NO_CACHE]


def test_an_arm_command_says_it_compiles_the_arm_kernels(monkeypatch, capsys):
    import repro.kernels.jit as jit
    from repro.cli.warmup import ARM_NOTICE, ARM_NOTICE_NO_CACHE, say_compiling_arm

    say_compiling_arm()
    monkeypatch.setattr(jit, "_off", True)
    say_compiling_arm()
    assert capsys.readouterr().err.splitlines() == [ARM_NOTICE, ARM_NOTICE_NO_CACHE]
    assert ARM_NOTICE.startswith("repro: compiling the arm kernels once, about ")
