"""``--out-dir``: the folder a builder works in, so that its outputs land together there.

Every other path option of a builder (``--results``, ``--out``, ``--scenarios``,
``--report``, ``--figures``) is relative to it, and the outputs name each other by those
relative paths (REPORT.md embeds ``figures/fig02.png``), so a reproduction made in any
folder reads the same as the committed one.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from ..errors import ReproError


def add_out_dir(p: argparse.ArgumentParser) -> None:
    """The ``--out-dir DIR`` option (default: the current folder)."""
    p.add_argument(
        "--out-dir",
        default=".",
        metavar="DIR",
        help="output root, created if missing: every other path is relative to it "
        "(default: the current folder)",
    )


def enter_out_dir(path: str) -> None:
    """Create ``path`` if needed and make it the working folder (``repro.cli.main`` moves
    back when the command ends); :class:`ReproError` when it cannot be made or written."""
    root = Path(path)
    if root.exists() and not root.is_dir():
        raise ReproError(f"--out-dir {path}: is a file, not a folder")
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ReproError(f"--out-dir {path}: cannot create it: {exc.strerror}") from None
    if not os.access(root, os.W_OK | os.X_OK):
        raise ReproError(f"--out-dir {path}: the folder is not writable")
    os.chdir(root)
