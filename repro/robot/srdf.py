"""Which pairs of an arm's own links are checked for self-collision.

MoveIt's semantic robot description (SRDF) lists the pairs of links whose collisions are
never checked (``<disable_collisions link1= link2= reason=>``: adjacent, never or always in
contact); every other pair of the arm's links is checked, as MoveIt and VAMP check them.
The shipped UR5 and Panda carry VAMP's SRDFs (``urdf/ur5/ur5.srdf``,
``urdf/panda/panda.srdf``); a user's URDF brings its own beside it (``arm.srdf`` beside
``arm.urdf``).  Without one, the pairs of adjacent links (one joint between their rigid
bodies) are left out and every other pair checked.  Either way, two spheres on one rigid
body (links joined by fixed joints) are never a pair: their distance cannot change.

A pair of spheres collides when their distance is at most the sum of their radii; its
clearance enters the checker and the exact motion test beside the spheres' clearances from
the world (:meth:`~repro.robot.chain.Chain.bounds`).
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from collections import Counter
from itertools import combinations
from pathlib import Path

from ..errors import ReproError
from .chain import Chain, read_xml

MAX_SRDF_BYTES = 4 << 20
"""The largest SRDF read (an arm's is kilobytes)."""


def disabled_pairs(root: ET.Element, path: Path) -> frozenset[frozenset[str]]:
    """The link pairs the SRDF ``root`` (read from ``path``) disables, each as a set of
    two link names."""
    out = set()
    for d in root.iter("disable_collisions"):
        a, b = d.get("link1"), d.get("link2")
        if not a or not b:
            raise ReproError(f"{path}: a <disable_collisions> needs link1 and link2")
        out.add(frozenset((a, b)))
    return frozenset(out)


ROUGH = (
    "not checked: the arm's spheres are a rough model along its links (spheres every few "
    "centimetres from joint to joint), which overlap across short links"
)
"""The rule of an arm whose spheres were not given but laid along its links
(:func:`~.chain.segment_spheres`): its own links are not checked against each other."""


def named_states(
    root: ET.Element, path: Path, chain: Chain
) -> tuple[tuple[str, tuple[float, ...]], ...]:
    """The SRDF's (``root``, read from ``path``) ``<group_state>`` configurations that set
    some of the chain's joints (the others at 0), by name, in the file's order."""
    names = [j.name for j in chain.joints]
    out = []
    for g in root.iter("group_state"):
        values = {j.get("name"): j.get("value") for j in g.iter("joint")}
        if not set(values) & set(names):
            continue
        try:
            q = tuple(float(values.get(n, 0.0)) for n in names)
        except ValueError:
            raise ReproError(
                f"{path}: group_state {g.get('name')!r}: a joint value is not a number"
            ) from None
        out.append((g.get("name") or "", q))
    return tuple(out)


MAX_SELF_PAIRS = 200_000
"""The most sphere pairs an arm's self-collision check may hold (the Panda's: 690); more
is refused before they are listed."""


def with_self_collision(chain: Chain, srdf: Path | None, rough: bool = False) -> Chain:
    """``chain`` with its self-collision pairs (:attr:`~.chain.Chain.self_pairs`): every
    pair of spheres on two rigid bodies that are not adjacent, less the SRDF's disabled
    link pairs.  An SRDF that names none of the arm's links is refused
    (a wrong file would check the wrong pairs).  A ``rough`` model gets no pairs
    (:data:`ROUGH`)."""
    if rough:
        return dataclasses.replace(chain, self_pairs=(), self_rule=ROUGH)
    spheres = chain.spheres
    root = read_xml(srdf, MAX_SRDF_BYTES, "an SRDF", "an SRDF") if srdf is not None else None
    if srdf is not None:
        disabled = disabled_pairs(root, srdf)
        named = sorted({n for pair in disabled for n in pair})
        if named and not set(named) & ({s.link for s in spheres} | set(chain.links)):
            raise ReproError(
                f"{srdf}: names none of the arm's links (e.g. {named[0]!r}); is it this "
                "arm's SRDF?"
            )
        rule = (
            f"checked between every pair of links but adjacent ones and the {len(disabled)} "
            f"pairs the SRDF {srdf.name} disables"
        )

        def checked(a: str, b: str) -> bool:
            return frozenset((a, b)) not in disabled
    else:
        rule = "checked between every pair of links but adjacent ones (no SRDF beside it)"

        def checked(a: str, b: str) -> bool:
            return True

    groups = Counter((s.link, s.frame) for s in spheres)  # few: one a link
    count = sum(
        n_a * n_b
        for ((a, fa), n_a), ((b, fb), n_b) in combinations(groups.items(), 2)
        if abs(fa - fb) > 1 and checked(a, b)
    )
    if count > MAX_SELF_PAIRS:
        raise ReproError(
            f"{chain.name}: {count} pairs of spheres to check for self-collision, more than "
            f"{MAX_SELF_PAIRS}; give the arm fewer spheres, or an SRDF beside its URDF that "
            "disables the pairs of links that cannot touch"
        )
    pairs = tuple(
        (i, j)
        for i, j in combinations(range(len(spheres)), 2)
        if abs(spheres[i].frame - spheres[j].frame) > 1
        and checked(spheres[i].link, spheres[j].link)
    )
    states = named_states(root, srdf, chain) if srdf is not None else ()
    return dataclasses.replace(chain, self_pairs=pairs, self_rule=rule, named_states=states)


def srdf_beside(urdf: Path) -> Path | None:
    """The SRDF beside a URDF (same name, ``.srdf``), if there is one."""
    path = Path(urdf).with_suffix(".srdf")
    return path if path.is_file() else None
