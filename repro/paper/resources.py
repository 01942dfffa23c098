"""``figures/resources.md``: what a run of the reproduction cost on this machine.

The time of the planning and of each target's drawing, the disk of the result cache, the
machine (CPU model, cores, memory) and the date, measured by the run that writes it.  It is
the one output that differs from run to run (REPORT.md and the figures do not), so a check
that two runs are byte-identical leaves it out; REPORT.md's table "How to check each claim"
links to it.
"""

from __future__ import annotations

import datetime
import os
import platform
from collections.abc import Mapping
from pathlib import Path

from ..atomic import write_text_atomic
from ..machine import cpu_model, memory_gib

RESOURCES_FILE = "resources.md"
SHAPING = ("numpy", "scipy", "pybullet", "matplotlib", "pillow", "numba", "llvmlite", "ompl")
"""The installed packages whose versions the outputs' bytes can depend on (the planning
arithmetic, the renders, the figures' encoding); ``requirements.lock`` pins them."""


def versions() -> str:
    """``numpy 2.4.6, scipy 1.17.1, ...``: the installed versions of :data:`SHAPING`."""
    from importlib import metadata

    def version(name: str) -> str:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return "not installed"

    return ", ".join(f"{name} {version(name)}" for name in SHAPING)


def disk_use(folder: Path) -> tuple[int, int]:
    """(files, bytes) under ``folder``."""
    files = size = 0
    for root, _dirs, names in os.walk(folder):
        for name in names:
            try:
                size += os.path.getsize(os.path.join(root, name))
                files += 1
            except OSError:
                pass
    return files, size


def _duration(seconds: float) -> str:
    m, s = divmod(seconds, 60.0)
    return f"{int(m)} min {s:.0f} s" if m else f"{s:.1f} s"


def resources_text(
    command: str, wall: float, spent: Mapping[str, float], results: Path, workers: int | None
) -> str:
    """The file's Markdown for a run of ``command`` that took ``wall`` seconds."""
    files, size = disk_use(results)
    mem = memory_gib()
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    L = [
        "# What the last run cost",
        "",
        f"Written by `{command}` on {now} (rewritten by every such run; REPORT.md and the "
        "figures do not change from run to run, this file does).",
        "",
        f"- machine: {cpu_model()}, {os.cpu_count()} cores"
        + (f", {mem:.0f} GiB" if mem else "")
        + f"; Python {platform.python_version()}; workers {workers or os.cpu_count()}",
        f"- packages: {versions()}",
        f"- wall time of the whole run: {_duration(wall)}",
        f"- result cache `{results}/`: {files} files, {size / 2**20:.0f} MiB",
        "",
        "| step | seconds |",
        "|---|---|",
    ]
    for name, seconds in spent.items():
        what = "planning every missing run (cached runs are read)" if name == "planning" else name
        L.append(f"| {what} | {seconds:.1f} |")
    L += [
        "",
        "A target drawn from unchanged runs and code is not drawn again, so a second run "
        "lists only the planning (reading the cache).",
    ]
    return "\n".join(L) + "\n"


def write_resources(folder: Path, text: str) -> Path:
    """Write ``folder/resources.md``."""
    path = Path(folder) / RESOURCES_FILE
    write_text_atomic(path, text)
    return path
