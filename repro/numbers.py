"""Numbers typed by a user, read strictly.

Python's ``int()`` and ``float()`` accept ``1_0`` (as 10), full-width and other Unicode
digits, and surrounding whitespace.  A typo such as ``--set b=1_0`` must not become a
different number silently, so every number read from the command line goes through
:func:`read_int` or :func:`read_float`, which accept plain ASCII notation only.
"""

from __future__ import annotations

import re

_INT = re.compile(r"[+-]?[0-9]+")
_FLOAT = re.compile(
    r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|[+-]?(?:inf|infinity|nan)",
    re.IGNORECASE,
)
MAX_DIGITS = 100
"""Longer integers are refused as unreadable rather than parsed (no value of any range
this package allows has more digits)."""


def read_int(text: str) -> int:
    """An integer in plain decimal ASCII (``-12``, ``+3``); raises ``ValueError`` otherwise."""
    if not isinstance(text, str) or not _INT.fullmatch(text) or len(text) > MAX_DIGITS:
        raise ValueError(f"not an integer: {text!r}")
    return int(text)


def read_float(text: str) -> float:
    """A number in plain ASCII decimal or exponent notation (``0.5``, ``1e-3``, ``-2``,
    ``inf``, ``nan``: the last two are left to range checks to refuse with the key named);
    raises ``ValueError`` otherwise."""
    if not isinstance(text, str) or not _FLOAT.fullmatch(text) or len(text) > MAX_DIGITS:
        raise ValueError(f"not a number: {text!r}")
    return float(text)
