"""How long a world lives: a :class:`~repro.world.bullet.BulletWorld` one per ``with``
block (:func:`bullet_world`) or one per process reused by every plan
(:func:`shared_bullet_world`, what the planners' runs use), and either backend by name
(:func:`open_world`)."""

from __future__ import annotations

import contextlib
import os
import threading
from collections.abc import Iterator, Sequence

from ..robot.chain import Chain
from ..robot.model import DEFAULT_LINK_RADIUS, PUMA560
from .analytic import AnalyticWorld
from .base import World
from .bullet import BulletWorld
from .obstacles import Ball

_SHARED: dict[tuple[int, int, float, Chain], BulletWorld] = {}
"""The worlds :func:`shared_bullet_world` reuses, by process, thread, link radius and robot."""
_BUSY: set[int] = set()
"""The ids of the shared worlds inside a ``with`` block right now."""


@contextlib.contextmanager
def shared_bullet_world(
    balls: Sequence[Ball], link_radius: float = DEFAULT_LINK_RADIUS, robot: Chain = PUMA560
) -> Iterator[BulletWorld]:
    """A :class:`BulletWorld` built once per process and thread (and link radius) and reused
    by every plan: the URDF and the batch body are loaded once, only the balls change.  It
    stays connected on exit.  A forked process and every thread (a Dask worker runs tasks
    in threads) build their own; a ``with`` block nested inside another gets a fresh world
    of its own, so the outer block's balls stay as they were."""
    key = (os.getpid(), threading.get_ident(), float(link_radius), robot)
    world = _SHARED.get(key)
    if world is not None and id(world) in _BUSY:
        with bullet_world(balls, link_radius, robot) as fresh:
            yield fresh
        return
    if world is None or world.client is None:
        world = _SHARED[key] = BulletWorld((), link_radius, robot)
    world.set_balls(balls)
    _BUSY.add(id(world))
    try:
        yield world
    finally:
        _BUSY.discard(id(world))


@contextlib.contextmanager
def bullet_world(
    balls: Sequence[Ball], link_radius: float = DEFAULT_LINK_RADIUS, robot: Chain = PUMA560
) -> Iterator[BulletWorld]:
    """Open a :class:`BulletWorld` and disconnect it on exit."""
    world = BulletWorld(balls, link_radius, robot)
    try:
        yield world
    finally:
        world.close()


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
