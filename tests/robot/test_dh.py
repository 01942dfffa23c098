"""An arm from a DH table: both conventions against independent products, Table 1's
PUMA560 against its own kinematics, the file's errors, and a plan with it."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from repro.errors import ReproError
from repro.robot.arms import robot_of
from repro.robot.chain import Sphere
from repro.robot.dh import chain_from_dh, read_dh
from repro.robot.kinematics import link_frames
from repro.robot.model import PUMA560

CORKE_PUMA = [  # the PUMA560 in standard DH (Corke's Robotics Toolbox), m and rad
    dict(a=0.0, alpha=math.pi / 2, d=0.0),
    dict(a=0.4318, alpha=0.0, d=0.0),
    dict(a=0.0203, alpha=-math.pi / 2, d=0.15005),
    dict(a=0.0, alpha=math.pi / 2, d=0.4318),
    dict(a=0.0, alpha=-math.pi / 2, d=0.0),
    dict(a=0.0, alpha=0.0, d=0.0),
]


def standard_product(rows, q):
    """The standard DH product written out, one 4x4 per joint."""
    M = np.eye(4)
    for r, th in zip(rows, q, strict=True):
        ct, st = math.cos(th + r.get("offset", 0.0)), math.sin(th + r.get("offset", 0.0))
        ca, sa = math.cos(r["alpha"]), math.sin(r["alpha"])
        M = M @ np.array(
            [
                [ct, -st * ca, st * sa, r["a"] * ct],
                [st, ct * ca, -ct * sa, r["a"] * st],
                [0.0, sa, ca, r["d"]],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
    return M


def test_table_1_as_modified_dh_rows_is_the_puma560():
    rows = [dict(a=k.a, alpha=k.alpha, d=k.d, lower=k.lower, upper=k.upper) for k in PUMA560.dh]
    chain = chain_from_dh(rows, "modified", "puma")
    q = np.random.default_rng(0).uniform(PUMA560.lower, PUMA560.upper, (100, 6))
    assert np.abs(chain.frames(q)[:, 1:] - link_frames(q)).max() < 1e-12


def test_standard_dh_is_the_written_out_product():
    rows = [dict(r, lower=-3.0, upper=3.0, offset=0.1 * i) for i, r in enumerate(CORKE_PUMA)]
    chain = chain_from_dh(rows, "standard")
    for q in np.random.default_rng(1).uniform(-3, 3, (50, 6)):
        assert np.abs(chain.tip_frame(q) - standard_product(rows, q)).max() < 1e-12


def write_table(tmp_path, body: str):
    path = tmp_path / "arm.toml"
    path.write_text(body)
    return path


def corke_toml() -> str:
    lines = ['name = "corke-puma"', 'convention = "standard"']
    for r in CORKE_PUMA:
        lines += [
            "[[joints]]",
            *(f"{k} = {v!r}" for k, v in r.items()),
            "lower = -2.7",
            "upper = 2.7",
        ]
    return "\n".join(lines) + "\n"


@pytest.mark.slow
def test_a_dh_file_reads_and_plans(tmp_path):
    path = write_table(tmp_path, corke_toml())
    chain = read_dh(path)
    assert chain.name == "corke-puma" and chain.dof == 6 and not chain.spheres
    assert robot_of(str(path)).spheres  # spheres along its links, as a URDF without any
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "repro.cli",
            "plan",
            "paper-5.1",
            "--robot",
            str(path),
            "--planner",
            "baseline",
        ],
        capture_output=True,
        text=True,
    )
    # planned on the table's arm, named by its file; its spheres along the links meet
    # paper-5.1's ball at the zero configuration, so the walk cannot start
    assert p.returncode == 1, p.stderr
    assert "(arm.toml, 6 joints, lattice joints 1-3): FAILED: the start configuration collides" in (
        p.stderr
    )


@pytest.mark.parametrize(
    "body, words",
    [
        ('convention = "craig"\n[[joints]]\na=0\nalpha=0\nd=0\nlower=-1\nupper=1\n', "convention"),
        ("name = 'x'\n", "no [[joints]]"),
        ("[[joints]]\na=0\nalpha=0\nd='x'\nlower=-1\nupper=1\n", "joints[0].d must be a number"),
        ("[[joints]]\na=0\nalpha=0\nd=0\nlower=1\nupper=-1\n", "lower must be below upper"),
        (
            "[[joints]]\na=0\nalpha=0\nd=0\nlower=-1\nupper=1\n[[spheres]]\nlink=3\n"
            "center=[0,0,0]\nradius=0.1\n",
            "spheres[0]: link 0..1",
        ),
        ("[[joints\n", "not TOML"),
    ],
)
def test_a_bad_dh_file_is_named(tmp_path, body, words):
    with pytest.raises(ReproError, match=None) as e:
        read_dh(write_table(tmp_path, body))
    assert words in str(e.value) and "arm.toml" in str(e.value)


def _standard_a(theta: float, r: dict) -> np.ndarray:
    """Standard DH's A_i = RotZ(theta) TransZ(d) TransX(a) RotX(alpha), written out."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(r["alpha"]), math.sin(r["alpha"])
    return np.array(
        [
            [ct, -st * ca, st * sa, r["a"] * ct],
            [st, ct * ca, -ct * sa, r["a"] * st],
            [0.0, sa, ca, r["d"]],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def test_a_standard_tables_sphere_sits_in_the_frame_its_joint_turns():
    """docs/arms.md: a standard table's sphere of ``link = i`` sits at ^0T_{i-1} RotZ(θ_i) c,
    checked against an independent product of the written-out A matrices, not standard
    frame i (which differs by d_i and a_i)."""
    rng = np.random.default_rng(3)
    rows = [
        dict(a=float(a), alpha=float(al), d=float(d), lower=-3.0, upper=3.0)
        for a, al, d in zip(
            rng.uniform(0.1, 0.4, 4),
            rng.uniform(-1.5, 1.5, 4),
            rng.uniform(0.1, 0.3, 4),
            strict=True,
        )
    ]
    c = np.array([0.05, -0.02, 0.03])
    spheres = tuple(Sphere(i, c, 0.01) for i in range(1, 5))
    chain = chain_from_dh(rows, "standard", "std", spheres)
    for q in rng.uniform(-2, 2, (20, 4)):
        T = np.eye(4)
        for i in range(4):
            turned = T @ _standard_a(q[i], dict(a=0.0, alpha=0.0, d=0.0))  # ^0T_{i-1} RotZ
            ours = chain.sphere_centres(q)[i]
            assert np.allclose(ours, (turned @ [*c, 1.0])[:3], atol=1e-12)
            standard_frame_i = T @ _standard_a(q[i], rows[i])
            assert not np.allclose(ours, (standard_frame_i @ [*c, 1.0])[:3], atol=1e-3)
            T = standard_frame_i
