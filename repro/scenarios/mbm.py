"""MotionBenchMaker's problems (Chamzas et al., 2022), as VAMP ships them
(``{ur5,panda}/problems.tar.bz2``), converted to arm scenarios (:mod:`.arm`).

A problem is a MoveIt PlanningScene (``sceneNNNN.yaml``: collision objects, each one
primitive, a box of full sizes or a cylinder of length and radius, posed by the object's
``pose`` times the primitive's pose, orientation as x, y, z, w) and a MotionPlanRequest
(``requestNNNN.yaml``: the start's joint state and the goal's joint constraints).  This
reads them as VAMP's ``resources/problem_tar_to_pkl_json.py`` does: the arm's joints in
the order of its chain, the first primitive of each object.
"""

from __future__ import annotations

import lzma
import re
import tarfile
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..atomic import shown, write_text_atomic
from ..errors import ReproError
from ..robot.arms import ARMS, arm
from ..world.primitives import Primitive, rotation_of
from .arm import ArmScenario, to_toml

SETS = (
    "table_pick",
    "table_under_pick",
    "box",
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "cage",
)
"""MotionBenchMaker's scenes, 100 problems each."""

SOURCE = "MotionBenchMaker (Chamzas et al., 2022), from KavrakiLab/vamp resources/ (Apache-2.0)"

MAX_MEMBER_BYTES = 1 << 20
"""The largest scene or request read, bytes (VAMP's largest is about 9 kB)."""
MAX_ARCHIVE_BYTES = 64 << 20
"""What all members of a tarball may hold together, bytes (VAMP's: about 6 MB)."""
MAX_MEMBERS = 100_000
"""The most members a tarball may list (VAMP's: 1,408)."""
MAX_ID = 64
"""The longest collision object id kept, characters."""
MEMBER = r"(?:.*/)?(\w+?)_{robot}/(scene|request)([0-9]{{1,6}})\.yaml"
"""A problem's member, ``SET_ROBOT/sceneNNNN.yaml``, as a pattern to format with the robot
(ASCII only: ``١`` is not 1; ``0001`` and ``1`` are one problem, refused when both come)."""


def _yaml(data: bytes, where: str) -> Any:
    try:
        import yaml
    except ImportError:
        raise ReproError("repro scenarios import-mbm needs PyYAML: pip install pyyaml") from None
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    try:
        return yaml.load(data, Loader=loader)
    except yaml.YAMLError as exc:
        raise ReproError(f"{where}: not YAML: {exc}") from None


def _numbers(value: Any, sizes: tuple[int, ...], what: str) -> list[float]:
    """``value`` as a flat list of one of ``sizes`` real numbers, checked before numpy sees
    it (a nested alias bomb would have numpy walk 10^9 leaves)."""
    if not isinstance(value, list) or len(value) not in sizes:
        raise ValueError(f"{what} is a list of {' or '.join(map(str, sizes))} numbers")
    if not all(isinstance(x, int | float) and not isinstance(x, bool) for x in value):
        raise ValueError(f"{what} holds something that is not a number")
    return [float(x) for x in value]


def _matrix(pose: dict[str, Any]) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = rotation_of(_numbers(pose["orientation"], (4,), "an orientation"))
    m[:3, 3] = _numbers(pose["position"], (3,), "a position")
    return m


def _quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """The unit quaternion (x, y, z, w) of the rotation ``r`` (w >= 0)."""
    w = np.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = np.copysign(np.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
    q = np.array([x, y, z, w])
    return tuple(float(v) for v in q / np.linalg.norm(q))  # type: ignore[return-value]


def scene_obstacles(scene: dict[str, Any]) -> tuple[Primitive, ...]:
    """The primitives of a PlanningScene's collision objects."""
    out = []
    for co in scene["world"]["collision_objects"]:
        name = co["id"]
        if not isinstance(name, str):  # never str() it: an alias bomb is 10^9 items long
            raise ValueError(
                f"a collision object's id is a line of 1 to {MAX_ID} printable characters, "
                f"not a {type(name).__name__}"
            )
        if not 0 < len(name) <= MAX_ID or not name.isprintable():
            raise ValueError(
                f"a collision object's id is a line of 1 to {MAX_ID} printable characters, "
                f"not {name[:40]!r}"
            )
        base = _matrix(co["pose"]) if "pose" in co else np.eye(4)
        prim, pose = co["primitives"][0], base @ _matrix(co["primitive_poses"][0])
        dims = tuple(_numbers(prim["dimensions"], (1, 2, 3), "a primitive's dimensions"))
        center = tuple(float(x) for x in pose[:3, 3])
        out.append(Primitive(prim["type"], center, _quaternion(pose[:3, :3]), dims, name))
    return tuple(out)


def request_joints(request: dict[str, Any], joints: list[str]) -> tuple[list, list]:
    """A MotionPlanRequest's start and goal in the order of ``joints``."""
    js = request["start_state"]["joint_state"]
    start = [float(js["position"][js["name"].index(j)]) for j in joints]
    goal_of = {
        c["joint_name"]: c["position"] for c in request["goal_constraints"][0]["joint_constraints"]
    }
    return start, [float(goal_of[j]) for j in joints]


@dataclass(frozen=True)
class Converted:
    """One converted set: its name and scenarios, in problem order."""

    name: str
    scenarios: tuple[ArmScenario, ...]


def read_problems(tarball: str | Path, robot: str) -> list[Converted]:
    """Every problem of a MotionBenchMaker tarball for the shipped arm ``robot``, by set."""
    if robot not in ARMS or robot == "iiwa":
        raise ReproError(f"--robot {robot!r}: MotionBenchMaker's problems are for ur5 and panda")
    joints = [j.name for j in arm(robot).joints]
    pattern = re.compile(MEMBER.format(robot=re.escape(robot)), re.ASCII)
    files: dict[tuple[str, int], dict[str, Any]] = {}
    total = 0
    try:
        with tarfile.open(tarball, "r:*") as tar:
            for count, member in enumerate(tar, 1):  # read as they come: no member list first
                if count > MAX_MEMBERS:
                    raise ReproError(f"{shown(tarball)}: more than {MAX_MEMBERS:,} members")
                if not member.isfile():
                    continue
                total += member.size  # skipped members too: reading past them inflates them
                if total > MAX_ARCHIVE_BYTES:
                    raise ReproError(
                        f"{shown(tarball)}: its members hold more than "
                        f"{MAX_ARCHIVE_BYTES >> 20} MiB (VAMP's hold about 6 MB)"
                    )
                m = pattern.fullmatch(member.name)
                if m is None:
                    continue
                parts = files.setdefault((m[1], int(m[3])), {})
                if m[2] in parts:
                    raise ReproError(
                        f"{shown(tarball)}: {m[1]} problem {int(m[3])} has two {m[2]}s "
                        f"({parts[m[2]][1]} and {member.name})"
                    )
                if member.size > MAX_MEMBER_BYTES:
                    raise ReproError(
                        f"{shown(tarball)}:{member.name}: larger than a problem's file may "
                        f"be ({MAX_MEMBER_BYTES >> 20} MiB)"
                    )
                data = tar.extractfile(member).read(MAX_MEMBER_BYTES + 1)
                parts[m[2]] = (_yaml(data, f"{tarball}:{member.name}"), member.name)
    except (OSError, EOFError, tarfile.TarError, zlib.error, lzma.LZMAError) as exc:
        raise ReproError(f"{shown(tarball)}: cannot read it as a tar archive: {exc}") from None
    if not files:
        raise ReproError(
            f"{shown(tarball)}: no {robot} problems (SET_{robot}/sceneNNNN.yaml) in it"
        )
    sets: dict[str, list[ArmScenario]] = {}
    for (name, index), parts in sorted(files.items()):
        if set(parts) != {"scene", "request"}:
            raise ReproError(f"{shown(tarball)}: {name} problem {index} lacks its scene or request")
        (scene, scene_member), (request, request_member) = parts["scene"], parts["request"]
        try:
            obstacles = scene_obstacles(scene)
        except (KeyError, IndexError, TypeError, ValueError, AttributeError) as exc:
            raise ReproError(
                f"{shown(tarball)}:{scene_member}: not a PlanningScene: {_why(exc)}"
            ) from None
        try:
            start, goal = request_joints(request, joints)
        except (KeyError, IndexError, TypeError, ValueError, AttributeError) as exc:
            raise ReproError(
                f"{shown(tarball)}:{request_member}: not a MotionPlanRequest for the {robot}'s "
                f"joints: {_why(exc)}"
            ) from None
        source = {"benchmark": SOURCE, "set": name, "problem": index}
        sc = ArmScenario(f"{name}-{index:04d}", robot, tuple(start), tuple(goal), obstacles, source)
        sets.setdefault(name, []).append(sc)
    return [Converted(name, tuple(scs)) for name, scs in sets.items()]


def _why(exc: Exception) -> str:
    """What a malformed scene or request lacks, in a few words."""
    if isinstance(exc, KeyError):
        return f"no key {exc.args[0]!r} where one is needed"
    return str(exc)[:200] or type(exc).__name__


def write_sets(converted: list[Converted], out: str | Path) -> list[Path]:
    """Each set's scenarios as ``out/SET/SET-NNNN.toml``; their paths."""
    paths = []
    for c in converted:
        for sc in c.scenarios:
            path = Path(out) / c.name / f"{sc.name}.toml"
            write_text_atomic(path, to_toml(sc))
            paths.append(path)
    return paths
