"""Overrides of the planner parameters by name: a scenario's ``[planner]`` table
(:func:`params_from_mapping`) and ``--set KEY=VALUE`` options (:func:`parse_set_option`),
each value checked against its field's type and an unknown name answered with the closest
valid ones (:func:`unknown_parameter`)."""

from __future__ import annotations

import dataclasses
from dataclasses import fields
from typing import Any

from ..errors import ReproError, did_you_mean
from ..numbers import read_float, read_int
from .params import PlannerParams


def _coerce(name: str, value: Any, kind: type, where: str) -> Any:
    if kind is bool:
        if not isinstance(value, bool):
            raise ReproError(f"{where}: '{name}' must be true or false, got {value!r}")
        return value
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ReproError(f"{where}: '{name}' must be an integer, got {value!r}")
        return value
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ReproError(f"{where}: '{name}' must be a number, got {value!r}")
        return float(value)
    if not isinstance(value, str):
        raise ReproError(f"{where}: '{name}' must be a string, got {value!r}")
    return value


_TYPES = {"float": float, "int": int, "str": str, "bool": bool}


def field_types() -> dict[str, type]:
    """Each parameter's type, by name."""
    return {
        f.name: _TYPES[f.type] if isinstance(f.type, str) else f.type for f in fields(PlannerParams)
    }


def unknown_parameter(name: str) -> str:
    """The message for a parameter ``name`` that :class:`PlannerParams` lacks: the closest
    names first (when some are close), then every valid name."""
    names = list(field_types())
    hint = did_you_mean(name, names)
    if not hint and len(name) >= 3:
        near = [n for n in names if n.startswith(name[:3])]
        hint = f"did you mean {', '.join(near)}? " if near else ""
    return f"unknown planner parameter '{name}'; {hint}valid names: {', '.join(names)}"


def params_from_mapping(
    overrides: dict[str, Any], base: PlannerParams | None = None, where: str = "[planner]"
) -> PlannerParams:
    """Apply a mapping of overrides; unknown keys and wrong types raise :class:`ReproError`."""
    types = field_types()
    clean = {}
    for name, value in overrides.items():
        if name not in types:
            raise ReproError(f"{where}: {unknown_parameter(name)}")
        clean[name] = _coerce(name, value, types[name], where)
    return dataclasses.replace(base or PlannerParams(), **clean).validated(where)


def split_assignment(item: str, flag: str, form: str) -> tuple[str, str]:
    """``KEY=RAW`` of option ``flag`` split into (KEY, RAW); raises :class:`ReproError`
    without a ``=`` (expected ``form``) or for a KEY that is no planner parameter."""
    if "=" not in item:
        raise ReproError(f"{flag} {item!r}: expected {form}")
    key, raw = item.split("=", 1)
    key = key.strip()
    if key not in field_types():
        raise ReproError(f"{flag}: {unknown_parameter(key)}")
    return key, raw


def parse_set_option(items: list[str]) -> dict[str, Any]:
    """Parse ``--set KEY=VALUE`` strings to typed values using the parameter types; numbers
    are read strictly (:mod:`repro.numbers`: plain ASCII, no ``1_0``, no spaces)."""
    types = field_types()
    out: dict[str, Any] = {}
    for item in items:
        key, raw = split_assignment(item, "--set", "KEY=VALUE")
        if key in out:
            raise ReproError(f"--set: '{key}' given twice")
        kind = types[key]
        try:
            if kind is float:
                out[key] = read_float(raw)
            elif kind is int:
                out[key] = read_int(raw)
            elif kind is bool:
                if raw.lower() not in ("true", "false"):
                    raise ValueError
                out[key] = raw.lower() == "true"
            else:
                out[key] = raw
        except ValueError:
            raise ReproError(f"--set {key}: cannot read {raw!r} as {kind.__name__}") from None
    return out
