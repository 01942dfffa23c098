"""A scenario as a user names it, read without parsing it: the TOML text of a file or of a
built-in scenario (:func:`read_spec`), and whether it is the PUMA560's or another arm's
(:func:`is_arm_scenario`, :func:`is_other_arm`).  Light (no numpy), so that the command
line checks a scenario argument before it imports anything heavy."""

from __future__ import annotations

import functools
import itertools
import tomllib
from importlib import resources
from pathlib import Path

from ..atomic import shown
from ..errors import ReproError, did_you_mean

BUILTIN = "repro.scenarios.builtin"
"""The package that holds the built-in scenarios."""
PUMA = "puma560"
"""The arm of the paper (Table 1), planned by the planners of :mod:`repro.planners`."""


def builtin_names() -> list[str]:
    """Names of the scenarios that ship with the package."""
    folder = resources.files(BUILTIN)
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def read_spec(spec: str | Path) -> str:
    """The TOML text of a scenario file (a UTF-8 byte-order mark is dropped), or of a
    built-in scenario named ``spec``."""
    spec_str = str(spec)
    if spec_str == "":
        raise ReproError(
            f"{spec_str!r}: the scenario path is empty; give a .toml file or a built-in "
            "scenario name"
        )
    if spec_str in builtin_names() and not Path(spec_str).exists():
        return (resources.files(BUILTIN) / f"{spec_str}.toml").read_text(encoding="utf-8")
    path = Path(spec_str)
    if path.is_dir():
        raise ReproError(
            f"{shown(spec_str)}: is a folder, not a scenario file; give one .toml file "
            "(`repro sweep` takes a folder of them)"
        )
    if path.exists() and not path.is_file():  # a FIFO or device: reading it could block
        raise ReproError(
            f"{shown(spec_str)}: not a regular file (a FIFO or device); give a .toml file"
        )
    if not path.is_file():
        known = ", ".join(builtin_names())
        found = path.parent.glob("*.toml") if path.parent.is_dir() else iter(())
        beside = sorted(p.name for p in itertools.islice(found, 1000))  # a hint, bounded
        hint = did_you_mean(path.name, beside) or did_you_mean(spec_str, builtin_names())
        raise ReproError(
            f"{shown(spec_str)}: no such scenario file; {hint}(built-in scenarios: {known})"
        )
    try:
        return path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise ReproError(f"{shown(spec_str)}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ReproError(
            f"{shown(spec_str)}: not UTF-8 text (byte {exc.start}); save it as UTF-8"
        ) from None


@functools.lru_cache(maxsize=4096)
def is_arm_scenario(text: str) -> bool:
    """Is ``text`` an arm scenario (TOML with a ``robot`` key), not one of the PUMA560's?"""
    try:
        return "robot" in tomllib.loads(text)
    except (tomllib.TOMLDecodeError, RecursionError):  # the scenario loader names either
        return False


def is_other_arm(text: str, robot: str) -> bool:
    """Whether the scenario ``text`` planned on ``robot`` ("" for the scenario's own arm)
    is planned by the arm planners: another arm than the PUMA560 is named, or the
    scenario is an arm scenario.  An arm scenario on the PUMA560 is refused."""
    arm_file = is_arm_scenario(text)
    if robot == PUMA and arm_file:
        raise ReproError(
            "--robot puma560: this is an arm scenario (a joint start and goal among exact "
            "primitives), planned on the arm it names or on another serial arm (--robot "
            "ur5, panda, iiwa, a URDF or a DH table); the PUMA560 plans the paper's "
            "scenarios (e.g. paper-5.1)"
        )
    return arm_file or robot not in ("", PUMA)
