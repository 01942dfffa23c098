"""``requirements.lock`` pins every package the dev install needs, each to one version with
the hashes of its files, and ``figures/resources.md`` names the versions a run used."""

import re
import tomllib
from pathlib import Path

from repro.paper.resources import SHAPING, versions

ROOT = Path(__file__).resolve().parents[1]


def _name(requirement: str) -> str:
    return re.split(r"[<>=!~\[; ]", requirement, maxsplit=1)[0].lower().replace("_", "-")


def test_the_lock_pins_every_dependency_with_hashes():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    wanted = {_name(r) for r in project["dependencies"] + project["optional-dependencies"]["dev"]}
    entries = re.split(r"\n(?=\S)", (ROOT / "requirements.lock").read_text().strip())
    pinned = {}
    for entry in entries:
        m = re.match(r"([A-Za-z0-9_.-]+)==(\S+)", entry)
        assert m, f"requirements.lock: not an exact pin: {entry[:60]!r}"
        assert "--hash=sha256:" in entry, f"requirements.lock: {m[1]} has no hash"
        pinned[m[1].lower().replace("_", "-")] = m[2]
    assert wanted <= set(pinned), sorted(wanted - set(pinned))
    assert {"llvmlite", "pillow"} <= set(pinned)  # what numba and matplotlib bring


def test_a_run_records_the_versions_its_outputs_depend_on():
    from importlib import metadata

    text = versions()
    assert text.startswith(f"numpy {metadata.version('numpy')}, scipy ")
    assert [part.split()[0] for part in text.split(", ")] == list(SHAPING)
