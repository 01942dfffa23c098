"""numba's cache cannot keep a kernel compiled against another kernel's old source."""

from __future__ import annotations

import shutil
from pathlib import Path

from repro.kernels import jit
from repro.kernels.walk import walk_steps

KERNELS = Path(jit.__file__).parent


def test_every_kernels_cache_entry_is_keyed_by_all_kernel_sources():
    stamp = jit.ForgivingCache(walk_steps.py_func)._cache_file._source_stamp
    assert stamp[1] == jit.kernels_digest()


def test_editing_any_kernel_file_changes_the_digest(tmp_path):
    folder = tmp_path / "kernels"
    shutil.copytree(KERNELS, folder, ignore=shutil.ignore_patterns("__pycache__"))
    before = jit.kernels_digest(folder)
    assert before == jit.kernels_digest(KERNELS)
    for name in ("motion.py", "geometry.py"):  # files walk.py does not live in
        path = folder / name
        text = path.read_text()
        path.write_text(text + "\n# edited\n")
        jit.kernels_digest.cache_clear()
        assert jit.kernels_digest(folder) != before, name
        path.write_text(text)
        jit.kernels_digest.cache_clear()
        assert jit.kernels_digest(folder) == before
