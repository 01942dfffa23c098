"""Any serial arm from a DH table, as a :class:`~.chain.Chain`: standard (Denavit and
Hartenberg) or modified (Craig) parameters, per joint a, alpha, d, a theta offset and the
limits, in a TOML file of its own.

Modified (Craig), as Table 1: ^{i-1}T_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i)
TransZ(d_i).  RotZ and TransZ share their axis, so joint i is the fixed origin
RotX(alpha) TransX(a) TransZ(d) RotZ(offset) followed by the rotation about z.

Standard: ^{i-1}T_i = RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i): joint i's
rotation comes first, so its origin is the previous joint's fixed part F_{i-1} =
TransZ(d) TransX(a) RotX(alpha) (the identity for joint 1) times RotZ(offset), and the
last joint's F_n is the tip offset.

A test builds Table 1's PUMA560 from its rows and holds the chain's frames to
:func:`repro.robot.kinematics.link_frames`.

File format (lengths m, angles rad)::

    name = "my-arm"
    convention = "modified"      # or "standard"

    [[joints]]
    a = 0.0
    alpha = 0.0
    d = 0.0
    offset = 0.0                 # optional, default 0
    lower = -2.79
    upper = 2.79

    [[spheres]]                  # optional: the collision model
    link = 2                     # the link of joint 2 (0: the base)
    center = [0.2, 0.0, 0.0]     # in that link's frame
    radius = 0.06
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np

from ..atomic import shown
from ..errors import ReproError, refuse_unknown_keys
from .chain import Chain, ChainJoint, DHLink, Sphere

CONVENTIONS = ("modified", "standard")
"""The DH conventions a table may use."""
Z = np.array([0.0, 0.0, 1.0])


def _rot_x(alpha: float) -> np.ndarray:
    c, s = math.cos(alpha), math.sin(alpha)
    out = np.eye(4)
    out[1:3, 1:3] = [[c, -s], [s, c]]
    return out


def _rot_z(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    out = np.eye(4)
    out[0:2, 0:2] = [[c, -s], [s, c]]
    return out


def _trans(x: float = 0.0, z: float = 0.0) -> np.ndarray:
    out = np.eye(4)
    out[0, 3], out[2, 3] = x, z
    return out


def chain_from_dh(
    rows: list[dict[str, float]],
    convention: str = "modified",
    name: str = "dh-arm",
    spheres: tuple[Sphere, ...] = (),
) -> Chain:
    """The chain of the DH ``rows`` (each with ``a``, ``alpha``, ``d``, ``lower``,
    ``upper`` and optionally ``offset``) under ``convention``; modified rows without
    offsets are kept as its :attr:`~.chain.Chain.dh`."""
    if convention not in CONVENTIONS:
        raise ReproError(f"convention {convention!r}: use one of {', '.join(CONVENTIONS)}")
    joints = []
    fixed = np.eye(4)  # the standard convention's F of the previous joint
    for i, r in enumerate(rows, 1):
        offset = _rot_z(r.get("offset", 0.0))
        if convention == "modified":
            origin = _rot_x(r["alpha"]) @ _trans(x=r["a"]) @ _trans(z=r["d"]) @ offset
        else:
            origin = fixed @ offset
            fixed = _trans(z=r["d"]) @ _trans(x=r["a"]) @ _rot_x(r["alpha"])
        joints.append(ChainJoint(f"joint{i}", f"link{i}", origin, Z, r["lower"], r["upper"]))
    tip = np.eye(4) if convention == "modified" else fixed
    links = ("base", *(j.link for j in joints))
    rows_kept = ()
    if convention == "modified" and not any(r.get("offset", 0.0) for r in rows):
        keys = ("alpha", "a", "d", "lower", "upper")
        rows_kept = tuple(DHLink(*(float(r[k]) for k in keys)) for r in rows)
    return Chain(
        name, np.eye(4), tuple(joints), links[-1], tip, tuple(spheres), links, dh=rows_kept
    )


TOP_KEYS = ("name", "convention", "joints", "spheres")
"""The keys of a DH table file; any other is refused (a misspelt ``convention`` would
otherwise read the table as modified DH)."""
JOINT_KEYS = ("a", "alpha", "d", "offset", "lower", "upper")
SPHERE_KEYS = ("link", "center", "radius")
MAX_JOINTS = 64
"""The most joints a DH table may give."""
MAX_SPHERES = 10_000
"""The most collision spheres a DH table may give (the motion test's buffers grow with
them)."""


def read_dh(path: str | Path) -> Chain:
    """The arm of the DH TOML file ``path`` (module docstring); :class:`ReproError` names
    the file, the key and the fix."""
    where = shown(path)
    try:
        d = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise ReproError(f"{where}: cannot read it: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ReproError(f"{where}: not TOML: {exc}") from None
    except RecursionError:
        raise ReproError(f"{where}: nests too deeply; no DH table key does") from None
    refuse_unknown_keys(d, TOP_KEYS, where)
    convention = d.get("convention", "modified")
    if convention not in CONVENTIONS:
        raise ReproError(f"{where}: 'convention' {convention!r}: use {' or '.join(CONVENTIONS)}")
    raw = d.get("joints")
    if not isinstance(raw, list) or not raw:
        raise ReproError(f"{where}: no [[joints]]; give one table per joint (a, alpha, d, ...)")
    if len(raw) > MAX_JOINTS or len(d.get("spheres", [])) > MAX_SPHERES:
        raise ReproError(
            f"{where}: at most {MAX_JOINTS} [[joints]] and {MAX_SPHERES} [[spheres]]"
        )
    rows = []
    for i, j in enumerate(raw):
        if not isinstance(j, dict):
            raise ReproError(f"{where}: joints[{i}] must be a [[joints]] table")
        refuse_unknown_keys(j, JOINT_KEYS, f"{where}: joints[{i}]")
        row = {}
        for key in ("a", "alpha", "d", "offset", "lower", "upper"):
            value = j.get(key, 0.0 if key == "offset" else None)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ReproError(f"{where}: joints[{i}].{key} must be a number (m or rad)")
            if not math.isfinite(value):
                raise ReproError(f"{where}: joints[{i}].{key} = {value} is not finite")
            row[key] = float(value)
        if not row["lower"] < row["upper"]:
            raise ReproError(f"{where}: joints[{i}]: lower must be below upper")
        rows.append(row)
    spheres = []
    for i, s in enumerate(d.get("spheres", [])):
        if not isinstance(s, dict):
            raise ReproError(f"{where}: spheres[{i}] must be a [[spheres]] table")
        refuse_unknown_keys(s, SPHERE_KEYS, f"{where}: spheres[{i}]")
        try:
            link, center, radius = (
                int(s["link"]),
                [float(v) for v in s["center"]],
                float(s["radius"]),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise ReproError(f"{where}: spheres[{i}]: {exc}") from None
        finite = all(math.isfinite(v) for v in (*center, radius))
        if not 0 <= link <= len(rows) or len(center) != 3 or not radius > 0 or not finite:
            raise ReproError(
                f"{where}: spheres[{i}]: link 0..{len(rows)}, a centre of 3 finite numbers "
                "and a positive finite radius"
            )
        spheres.append(Sphere(link, np.array(center), radius))
    name = str(d.get("name", Path(path).stem))
    return chain_from_dh(rows, convention, name, tuple(spheres))
