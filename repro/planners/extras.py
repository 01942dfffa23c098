"""The optional extras some planners need, and whether they are installed."""

from __future__ import annotations

import importlib.util

DISTRIBUTION = "zhaolv-apf"
"""The name the package is installed under (``pyproject.toml``'s ``[project] name``; PyPI's
``repro`` is another project).  The import package and the command stay ``repro``."""
EXTRAS = {"ompl": "ompl", "dask": "distributed"}
"""The package each optional extra (:func:`install_command`) installs, by extra."""


def install_command(extra: str) -> str:
    """The command that adds the optional extra ``extra`` to the environment the package is
    installed in: ``pip install 'zhaolv-apf[EXTRA]'``."""
    return f"pip install '{DISTRIBUTION}[{extra}]'"


def installed(extra: str) -> bool:
    """Is the optional extra ``extra``'s package importable?"""
    return importlib.util.find_spec(EXTRAS[extra]) is not None


def ompl_installed() -> bool:
    """Is the extra ``[ompl]`` (the ``ompl`` package) installed?"""
    return installed("ompl")
