"""Worlds that host the arm and the obstacle balls (Sec. 3): the obstacle model of
Sec. 3.1, the collision test of Sec. 3.2 and two backends that answer the same queries."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence

from ..robot.model import DEFAULT_LINK_RADIUS
from .analytic import AnalyticWorld
from .base import World
from .bullet import BulletWorld
from .obstacles import Ball
from .sessions import bullet_world, shared_bullet_world

BACKENDS = ("bullet", "analytic")
"""The two backends by name; ``bullet`` is the reproduction's default."""


@contextlib.contextmanager
def open_world(
    backend: str, balls: Sequence[Ball], link_radius: float = DEFAULT_LINK_RADIUS
) -> Iterator[World]:
    """Either backend by name, ``"bullet"`` or ``"analytic"``, as a context manager (the
    bullet world is the process's shared one, :func:`shared_bullet_world`)."""
    if backend == "bullet":
        with shared_bullet_world(balls, link_radius) as world:
            yield world
    elif backend == "analytic":
        yield AnalyticWorld(balls, link_radius)
    else:
        raise ValueError(f"unknown backend {backend!r}; use 'bullet' or 'analytic'")


__all__ = [
    "BACKENDS",
    "AnalyticWorld",
    "BulletWorld",
    "World",
    "bullet_world",
    "open_world",
    "shared_bullet_world",
]
