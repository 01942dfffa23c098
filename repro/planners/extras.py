"""The optional extras some planners need, and whether they are installed."""

from __future__ import annotations

import importlib.util

EXTRAS = {"ompl": "ompl"}
"""The package each optional extra (``pip install 'repro[EXTRA]'``) installs, by extra."""


def installed(extra: str) -> bool:
    """Is the optional extra ``extra``'s package importable?"""
    return importlib.util.find_spec(EXTRAS[extra]) is not None


def ompl_installed() -> bool:
    """Is ``repro[ompl]`` (the ``ompl`` package) installed?"""
    return installed("ompl")
