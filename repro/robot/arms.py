"""The serial arms shipped beside the PUMA560, by name, read from their URDFs
(:mod:`.chain`): MotionBenchMaker's UR5 and Franka Panda (their spherized URDFs from VAMP,
``urdf/ur5``, ``urdf/panda``, with source and licence) and the KUKA LBR iiwa 14 of
PyBullet's own data (``pybullet_data/kuka_iiwa/model.urdf``, zlib licence, installed with
PyBullet).

The UR5's and the Panda's collision models are their URDFs' spheres; the iiwa has no
spherized URDF, so its model is :data:`IIWA_SPHERE_RADIUS` spheres every
:data:`IIWA_SPHERE_SPACING` along the segments between its joint origins
(:func:`~.chain.segment_spheres`), checked against PyBullet's meshes in the tests: 377
of the 400 near-contact configurations of ``tests/robot/test_chain.py`` agree; in 13 the
spheres touch a ball the meshes clear, in 10 the meshes touch one the spheres clear (so
this model is not conservative everywhere).
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

from ..errors import ReproError
from .chain import Chain, read_chain, segment_spheres
from .dh import read_dh
from .srdf import srdf_beside, with_self_collision

URDF_DIR = Path(__file__).resolve().parents[2] / "urdf"
"""The shipped models' folder (``urdf/`` at the top of a checkout)."""
IIWA_SPHERE_RADIUS = 0.08
"""m: the iiwa's links are about 0.13-0.16 m across."""
IIWA_SPHERE_SPACING = 0.04
"""m: the iiwa's spheres' spacing along each link."""


def _pybullet_data(relative: str) -> Path:
    import pybullet_data

    return Path(pybullet_data.getDataPath()) / relative


ARMS: dict[str, tuple[str, str]] = {
    "ur5": ("ur5/ur5_spherized.urdf", "MotionBenchMaker's UR5 (VAMP's spherized URDF)"),
    "panda": ("panda/panda_spherized.urdf", "MotionBenchMaker's Franka Panda (VAMP's)"),
    "iiwa": ("pybullet_data:kuka_iiwa/model.urdf", "KUKA LBR iiwa 14 (PyBullet's data)"),
}
"""Each shipped arm: its URDF (under ``urdf/``, or ``pybullet_data:`` for PyBullet's) and
what it is."""
TIPS = {"ur5": "wrist_3_link", "panda": "panda_link7", "iiwa": "lbr_iiwa_link_7"}
"""Each shipped arm's tip link: its last moving link, as MotionBenchMaker's problems and
the benchmark's figures were made (not the tool links fixed beyond it)."""


def arm_path(name: str) -> Path:
    """The URDF file of the shipped arm ``name``."""
    if name not in ARMS:
        raise ReproError(f"unknown arm {name!r}; use one of {', '.join(ARMS)}")
    where = ARMS[name][0]
    if where.startswith("pybullet_data:"):
        return _pybullet_data(where.split(":", 1)[1])
    return URDF_DIR / where


@functools.cache
def arm(name: str) -> Chain:
    """The shipped arm ``name`` as a :class:`~.chain.Chain` with its collision spheres."""
    if not arm_path(name).is_file():
        raise ReproError(
            f"the {name}'s model is not installed: it ships in a checkout's "
            f"urdf/{name}/ (an installed wheel carries PyBullet's iiwa only)"
        )
    chain = read_chain(arm_path(name), TIPS[name], name=name, meshes_ok=name == "iiwa")
    rough = not chain.spheres
    if rough:
        spheres = segment_spheres(chain, IIWA_SPHERE_RADIUS, IIWA_SPHERE_SPACING)
        chain = dataclasses.replace(chain, spheres=spheres)
    return with_self_collision(chain, srdf_beside(arm_path(name)), rough)


URDF_SPHERE_RADIUS = 0.05
"""m: the spheres given an arm whose URDF has none (:func:`robot_of`)."""
URDF_SPHERE_SPACING = 0.04
"""m: their spacing along each link."""


def robot_of(text: str) -> Chain:
    """The arm ``text`` names: a shipped arm (:data:`ARMS`), a URDF file, read by
    :func:`~.chain.read_chain`, or a DH table (:func:`~.dh.read_dh`); an arm without
    sphere collisions gets spheres of
    :data:`URDF_SPHERE_RADIUS` every :data:`URDF_SPHERE_SPACING` along its links
    (:func:`~.chain.segment_spheres`, a rough model: say so where it matters).  A file's
    arm that calls itself by a shipped arm's name is named with its file too, so that no
    shipped arm's defaults or label reach it.  Its self-collision pairs come from the SRDF
    beside a URDF (same name, ``.srdf``), else every pair of links but adjacent ones, and
    none for the rough model (:mod:`.srdf`)."""
    if text in ARMS:
        return arm(text)
    path = Path(text)
    if path.suffix.lower() not in (".urdf", ".toml") or not path.is_file():
        raise ReproError(
            f"--robot {text!r}: not a shipped arm ({', '.join(['puma560', *ARMS])}), a URDF "
            "file (FILE.urdf) nor a DH table (FILE.toml, repro/robot/dh.py)"
        )
    chain = read_dh(path) if path.suffix.lower() == ".toml" else read_chain(path)
    if chain.name in ARMS or chain.name == "puma560":  # a user's arm, not the shipped one
        chain = dataclasses.replace(chain, name=f"{chain.name} ({path.name})")
    rough = not chain.spheres
    if rough:
        spheres = segment_spheres(chain, URDF_SPHERE_RADIUS, URDF_SPHERE_SPACING)
        chain = dataclasses.replace(chain, spheres=spheres)
    srdf = srdf_beside(path) if path.suffix.lower() == ".urdf" else None
    return with_self_collision(chain, srdf, rough)
