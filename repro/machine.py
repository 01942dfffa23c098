"""What machine this is, for the pages that report a measured time: the CPU's model name
and the memory (``figures/resources.md``, ``docs/speed.md``, BENCHMARK.md)."""

from __future__ import annotations

import functools
import os
import platform
from pathlib import Path


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo`` on Linux), else what :mod:`platform` knows."""
    try:
        lines = Path("/proc/cpuinfo").read_text(errors="replace").splitlines()
    except OSError:
        lines = []
    for line in lines:
        key, _, value = line.partition(":")
        if key.strip() in ("model name", "Model", "Hardware") and value.strip():
            return value.strip()
    return platform.processor() or platform.machine() or "unknown CPU"


def memory_gib() -> float | None:
    """The machine's memory, GiB (None where it cannot be read)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    except (ValueError, OSError, AttributeError):
        return None


@functools.cache
def machine_line() -> str:
    """This machine in a few words: the CPU's model and its core count."""
    return f"{cpu_model()}, {os.cpu_count() or 1} cores"
