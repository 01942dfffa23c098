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

import re
import tarfile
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


def _matrix(pose: dict[str, Any]) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = rotation_of(pose["orientation"])
    m[:3, 3] = pose["position"]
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
        base = _matrix(co["pose"]) if "pose" in co else np.eye(4)
        prim, pose = co["primitives"][0], base @ _matrix(co["primitive_poses"][0])
        dims = tuple(float(x) for x in prim["dimensions"])
        center = tuple(float(x) for x in pose[:3, 3])
        out.append(Primitive(prim["type"], center, _quaternion(pose[:3, :3]), dims, co["id"]))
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
    files: dict[tuple[str, int], dict[str, Any]] = {}
    try:
        with tarfile.open(tarball, "r:*") as tar:
            for member in tar.getmembers():
                m = re.fullmatch(
                    r"(?:.*/)?(\w+?)_" + robot + r"/(scene|request)(\d+)\.yaml", member.name
                )
                if not member.isfile() or m is None:
                    continue
                data = tar.extractfile(member).read()
                files.setdefault((m[1], int(m[3])), {})[m[2]] = _yaml(
                    data, f"{tarball}:{member.name}"
                )
    except (OSError, tarfile.TarError) as exc:
        raise ReproError(f"{shown(tarball)}: cannot read it as a tar archive: {exc}") from None
    if not files:
        raise ReproError(
            f"{shown(tarball)}: no {robot} problems (SET_{robot}/sceneNNNN.yaml) in it"
        )
    sets: dict[str, list[ArmScenario]] = {}
    for (name, index), parts in sorted(files.items()):
        if set(parts) != {"scene", "request"}:
            raise ReproError(f"{shown(tarball)}: {name} problem {index} lacks its scene or request")
        start, goal = request_joints(parts["request"], joints)
        source = {"benchmark": SOURCE, "set": name, "problem": index}
        sc = ArmScenario(
            f"{name}-{index:04d}",
            robot,
            tuple(start),
            tuple(goal),
            scene_obstacles(parts["scene"]),
            source,
        )
        sets.setdefault(name, []).append(sc)
    return [Converted(name, tuple(scs)) for name, scs in sets.items()]


def write_sets(converted: list[Converted], out: str | Path) -> list[Path]:
    """Each set's scenarios as ``out/SET/SET-NNNN.toml``; their paths."""
    paths = []
    for c in converted:
        for sc in c.scenarios:
            path = Path(out) / c.name / f"{sc.name}.toml"
            write_text_atomic(path, to_toml(sc))
            paths.append(path)
    return paths
