"""What a stuck run waits for: each waiting process, described as the trace labels it."""

from __future__ import annotations

from typing import Any

from ._core import Proc
from ._operators import instance_label
from ._stepping import Feeder

__all__ = ["collect_waits", "describe"]


def collect_waits(root: Proc | None, feeders: dict[str, Feeder]) -> list[dict[str, Any]]:
    """Every process still running under ``root`` with what it waits for, and the
    environment's scripted inputs that wait for room."""
    found: list[tuple[Proc, str]] = []
    if root is not None and not root.status:
        root.waits(found)
    out = [{"id": p.id, "name": describe(p), "waits_for": what} for p, what in found]
    for port, feeder in feeders.items():
        for v in feeder.due:
            out.append({"id": 0, "name": "environment",
                        "waits_for": f"room on input {port} (to write {v!r})"})
    return out


def describe(p: Proc) -> str:
    """A process as the trace labels it: ``Jpos[1]``, ``IN[a]<v>``..."""
    bp = p.bp
    schema = getattr(bp, "schema", None)
    if schema is not None:
        return instance_label(schema, getattr(p, "params", None) or {})
    return str(getattr(bp, "text", type(p).__name__))
