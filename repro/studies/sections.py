"""File sections that one command writes and another keeps: BENCHMARK.md's sections for
other arms sit between marker lines, ``<!-- benchmark-KEY: begin ... -->`` and
``<!-- benchmark-KEY: end -->`` (KEY ``mbm`` for ``repro benchmark-mbm``, ``arm-ROBOT``
for ``repro bench --robot ROBOT``), so that ``repro bench`` keeps them when it rewrites the
PUMA560's part of the file and each command replaces only its own."""

from __future__ import annotations

import re
from pathlib import Path

from ..atomic import write_text_atomic

MBM = "mbm"
"""The key of ``repro benchmark-mbm``'s block."""


def begin(key: str) -> str:
    """The first line of the block ``key``."""
    return f"<!-- benchmark-{key}: begin (written by `{_writer(key)}`) -->"


def end(key: str) -> str:
    """The last line of the block ``key``."""
    return f"<!-- benchmark-{key}: end -->"


def _writer(key: str) -> str:
    if key == MBM:
        return "make benchmark-mbm"
    return f"repro bench obstacles --robot {key.removeprefix('arm-')}"


BEGIN, END = begin(MBM), end(MBM)
_BLOCK = re.compile(r"<!-- benchmark-(\S+): begin .*?-->.*?<!-- benchmark-\1: end -->", re.S)


def _read(path: Path) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError:
        return ""


def kept_block(path: Path) -> str:
    """Every block of the file ``path`` (markers included), one after the other, or ""."""
    return "\n\n".join(m.group(0) for m in _BLOCK.finditer(_read(path)))


def replace_block(path: Path, block: str, key: str = MBM) -> None:
    """Put ``block`` (markers included) in place of the file's block ``key``, or at its
    end."""
    text = _read(path)
    i, j = text.find(begin(key)), text.find(end(key))
    if 0 <= i < j:
        text = text[:i] + block + text[j + len(end(key)) :]
    else:
        text = text.rstrip("\n") + ("\n\n" if text else "") + block + "\n"
    write_text_atomic(Path(path), text)
