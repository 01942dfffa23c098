"""How long a :class:`~repro.world.bullet.BulletWorld` lives: one per ``with`` block
(:func:`bullet_world`), or one per process reused by every plan (:func:`shared_bullet_world`,
what the planners' runs use)."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator, Sequence

from ..robot.model import DEFAULT_LINK_RADIUS, PUMA560, Robot
from .bullet import BulletWorld
from .obstacles import Ball

_SHARED: dict[tuple[int, float, Robot], BulletWorld] = {}
"""The worlds :func:`shared_bullet_world` reuses, by process, link radius and robot."""


@contextlib.contextmanager
def shared_bullet_world(
    balls: Sequence[Ball], link_radius: float = DEFAULT_LINK_RADIUS, robot: Robot = PUMA560
) -> Iterator[BulletWorld]:
    """A :class:`BulletWorld` built once per process (and link radius) and reused by every
    plan: the URDF and the batch body are loaded once, only the balls change.  It stays
    connected on exit.  A forked process builds its own."""
    key = (os.getpid(), float(link_radius), robot)
    world = _SHARED.get(key)
    if world is None or world.client is None:
        world = _SHARED[key] = BulletWorld((), link_radius, robot)
    world.set_balls(balls)
    yield world


@contextlib.contextmanager
def bullet_world(
    balls: Sequence[Ball], link_radius: float = DEFAULT_LINK_RADIUS, robot: Robot = PUMA560
) -> Iterator[BulletWorld]:
    """Open a :class:`BulletWorld` and disconnect it on exit."""
    world = BulletWorld(balls, link_radius, robot)
    try:
        yield world
    finally:
        world.close()
