"""Strict YAML reading for user input files: duplicate keys are errors, not silently merged.

Problems are raised as :class:`~lmatt_sim.errors.InputError` lines ``FILE: what``; the
pydantic errors of a validated document become ``FILE: key.path: what`` lines via
:func:`validation_problems`.
"""

from __future__ import annotations

import math
from pathlib import Path

import yaml

from .errors import InputError

__all__ = ["read_yaml", "validation_problems", "describe_value", "key_path"]


class _UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader that refuses duplicate mapping keys."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False):
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} (first at line {seen[key] + 1})",
                key_node.start_mark)
        seen[key] = key_node.start_mark.line
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
                                 _construct_mapping)


def read_yaml(path: str | Path):
    """Parse one YAML document; unreadable or malformed files raise :class:`InputError`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{p}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise InputError(f"{p}: cannot read: not UTF-8 text") from None
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        what = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InputError(f"{p}: {where}invalid YAML: {what}") from None


def key_path(loc) -> str:
    """('schemes', 'radar', 'channels', 0, 'instrument') → schemes.radar.channels[0].instrument"""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def describe_value(v) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return f"the boolean {str(v).lower()}"
    if isinstance(v, str):
        return f"the string {v[:40]!r}"
    if isinstance(v, float) and not math.isfinite(v):
        return f"the non-finite number {v}"
    if isinstance(v, (int, float)):
        return f"the number {v}"
    if isinstance(v, list):
        return f"a list of {len(v)}"
    if isinstance(v, dict):
        return "a mapping"
    return type(v).__name__


def _looks_numeric(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def validation_problems(source: str, exc) -> list[str]:
    """One ``SOURCE: key.path: what`` line per pydantic error of ``exc``."""
    lines = []
    for err in exc.errors():
        loc = tuple(p for p in err["loc"] if p not in ("function-after",))
        path = key_path(loc)
        typ = err["type"]
        got = err.get("input")
        if typ == "extra_forbidden":
            what = "unknown key"
        elif typ == "missing":
            what = "missing required key"
        elif typ in ("float_type", "int_type", "string_type", "bool_type", "list_type",
                     "dict_type", "model_type", "finite_number", "int_from_float"):
            expected = {"float_type": "a number", "int_type": "an integer",
                        "string_type": "a string", "bool_type": "true or false",
                        "list_type": "a list", "dict_type": "a mapping",
                        "model_type": "a mapping", "finite_number": "a finite number",
                        "int_from_float": "an integer"}[typ]
            what = f"expected {expected}, got {describe_value(got)}"
            if isinstance(got, str) and _looks_numeric(got):
                what += " (numbers must not be quoted; YAML reads 1e-4 as text, write 1.0e-4)"
        elif typ == "value_error":
            what = str(err.get("ctx", {}).get("error", err["msg"]))
        else:
            what = f"{err['msg'][0].lower()}{err['msg'][1:]}, got {describe_value(got)}"
        lines.append(f"{source}: {path}: {what}" if path else f"{source}: {what}")
    return lines
