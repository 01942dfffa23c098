"""Worlds that host the arm and the obstacle balls (Sec. 3): the obstacle model of
Sec. 3.1, the collision test of Sec. 3.2 and two backends that answer the same queries.

The names below are imported from their modules the first time one is asked for, so that
``BACKENDS`` (which the command line's parsers offer) costs nothing to import."""

from __future__ import annotations

import importlib

BACKENDS = ("bullet", "analytic")
"""The two backends by name; ``bullet`` is the reproduction's default."""

LAZY = {
    "AnalyticWorld": "analytic",
    "BulletWorld": "bullet",
    "World": "base",
    "bullet_world": "sessions",
    "open_world": "sessions",
    "shared_bullet_world": "sessions",
}
"""The names this package offers, by the module that defines them."""

__all__ = ["BACKENDS", *LAZY]


def __getattr__(name: str):
    """A name of :data:`LAZY`, imported from its module the first time it is asked for."""
    if name in LAZY:
        value = getattr(importlib.import_module(f"{__name__}.{LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *LAZY})
