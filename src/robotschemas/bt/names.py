"""RS names for BehaviorTree.CPP names, and RS literals for attribute values.

Examples
--------
>>> rs_name("Nav2-Main tree"), rs_name("3D"), rs_name("IN")
('Nav2_Main_tree', '_3D', 'IN_')
>>> rs_literal("12"), rs_literal("2.5"), rs_literal("true"), rs_literal('a "b"')
('12', '2.5', 'true', '"a \\\\"b\\\\""')
"""

from __future__ import annotations

import re

from ..syntax.ast import PRIMITIVES
from ..syntax.printer import RESERVED_WORDS

__all__ = ["RESERVED", "parse_number", "rs_literal", "rs_name", "rs_string"]

RESERVED = frozenset({*RESERVED_WORDS, "true", "false", "pi", "e", *PRIMITIVES})


def rs_name(text: str) -> str:
    """``text`` as an RS name: characters not allowed in RS names become ``_``; a
    leading digit gets a ``_`` before it; a reserved word gets one after it."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", text) or "_"
    if name[0].isdigit():
        name = "_" + name
    if name in RESERVED:
        name += "_"
    return name


def rs_string(text: str) -> str:
    """An RS string literal holding ``text``."""
    escaped = (text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
               .replace("\t", "\\t"))
    return f'"{escaped}"'


def parse_number(text: str) -> int | float | None:
    """The number ``text`` writes (``"3"``, ``"-2.5"``, ``"1e3"``), else None."""
    t = text.strip()
    if re.fullmatch(r"[+-]?\d+", t):
        return int(t)
    if re.fullmatch(r"[+-]?(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?", t):
        return float(t)
    return None


def rs_literal(text: str) -> str:
    """An attribute value as an RS literal: a number, a boolean, or a string."""
    n = parse_number(text)
    if n is not None:
        return repr(n) if isinstance(n, float) else str(n)
    if text in ("true", "false"):
        return text
    return rs_string(text)
