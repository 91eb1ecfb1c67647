"""Why a run ended: the processes whose own ends decided its status, and what the one
at the bottom said.

Every process that ends by itself tells its composite (``Proc.end`` sets the
composite's ``ended_part`` and, for an abort, ``aborted_part``; a kill sets neither).
When the root ends, the run's status was decided by a chain: the root, the part of it
whose end ended it, that part's deciding part, and so on down to a process that ended
on its own account (a schema instance, a primitive, an automaton, or a composite that
failed by itself).  An ok end follows the part that ended last; an abort end follows
the part that aborted last (a network ends abort when its last part ends, because an
earlier one aborted).  A reference to a shared SI (Definition 7) continues into the SI,
unless that SI was killed from another context.

:func:`explain` gives the chain as data (the ``cause`` of ``rs run --json``) and as
one line (the run's ``reason``), e.g. ``Locate["ball"] (schema Locate, instance 3)
ended abort at t=1.5: no ball in view; that ended ':', then PickPlace["ball", 0]
(schema PickPlace, instance 1), then '#'``.
"""

from __future__ import annotations

from typing import Any

from ..expressions import format_value
from ._automaton import AutoProc
from ._core import KILLED, OK, STATUS_TEXT, Proc
from ._operators import InstanceProc
from ._python import PyProc
from ._sharing import RefProc
from ._stuck import describe

__all__ = ["describe_part", "explain", "part_text", "who_text"]

#: how the operators are named in explanations
OPERATORS = {"net": "the network", "asm": "the assemblage"}


def explain(decider: Proc | None, errors: list[tuple[int, str]],
            last_error: tuple[Any, str] | None = None) -> tuple[str, dict[str, Any] | None]:
    """``(reason, cause)`` for a run whose root ended because ``decider`` did (its
    root, or the root's last stand-in); ``errors`` are the run's ``(id, message)``
    errors and ``last_error`` the last ``(process, message)`` recorded."""
    if decider is None:
        return "", None
    chain: list[Proc] = []
    seen: set[int] = set()
    p: Proc | None = decider
    while p is not None and id(p) not in seen:
        seen.add(id(p))
        chain.append(p)
        p = _deciding_part(p)
    leaf = chain[-1]
    by = describe_part(leaf)
    message = _message(leaf, errors, last_error)
    if message:
        by["message"] = message
    by["time"] = leaf.ended_at
    by["status"] = STATUS_TEXT[leaf.status]
    path = [describe_part(q) for q in reversed(chain[:-1])]
    status = STATUS_TEXT[decider.status]
    text = f"{part_text(by)} ended {by['status']} at t={leaf.ended_at:g}"
    if message:
        text += f": {message}"
    if path:
        text += "; that ended " + ", then ".join(part_text(q) for q in path)
    return text, {"status": status, "by": by, "path": path}


def _deciding_part(p: Proc) -> Proc | None:
    """The part whose own end decided how ``p`` ended (None: ``p`` decided itself)."""
    if isinstance(p, RefProc):
        e = p.entry
        if e is None or e.si is None or e.status == KILLED:
            return None
        return e.si
    if p.status == OK:
        return p.ended_part
    return p.aborted_part or p.ended_part


def describe_part(p: Proc) -> dict[str, Any]:
    """A process as explanations name it: an instance by its label (with the values
    of its arguments), its schema and its id; a primitive by its label and id; an
    operator by its symbol."""
    bp = p.bp
    if isinstance(p, PyProc | AutoProc | InstanceProc):
        kind = "python" if isinstance(p, PyProc) else (
            "automaton" if isinstance(p, AutoProc) else "defined")
        return {"id": p.id, "label": describe(p), "schema": bp.schema, "kind": kind}
    if isinstance(p, RefProc):
        return {"op": "shared", "label": str(bp.text)}
    node = getattr(bp, "node", None)
    if p.id and node is not None and getattr(bp, "schema", None) is not None:
        # an instance placed on another node (the distributed kernel's stand-in)
        return {"id": p.id, "label": describe(p), "schema": bp.schema, "kind": "remote",
                "node": str(node)}
    if p.id:
        label = bp.label_for(p.value) if getattr(bp, "name", "") == "OUT" and \
            hasattr(p, "value") else describe(p)
        return {"id": p.id, "label": str(label), "primitive": str(bp.name)}
    op = getattr(bp, "op", None) or getattr(bp, "kind", "?")
    return {"op": str(op)}


def part_text(d: dict[str, Any]) -> str:
    """One line for :func:`describe_part`'s dict.

    >>> part_text({"id": 3, "label": 'Grasp[1]', "schema": "Grasp", "kind": "python"})
    'Grasp[1] (schema Grasp, instance 3)'
    >>> part_text({"op": "#"}), part_text({"op": "net"}), part_text({"id": 2,
    ...     "label": "ABORT", "primitive": "ABORT"})
    ("'#'", 'the network', 'ABORT (#2)')
    """
    if "schema" in d:
        return f"{d['label']} (schema {d['schema']}, instance {d['id']})"
    if d.get("op") == "shared":
        return f"the shared SI {d['label']} (Definition 7)"
    if "op" in d:
        return OPERATORS.get(d["op"], f"'{d['op']}'")
    return f"{d['label']} (#{d['id']})"


def who_text(who: dict[str, Any] | None, message: str) -> str:
    """A note or error ``message`` with who said it (None: an environment, whose
    messages name it).

    >>> who_text({"id": 2, "label": "Grasp[1]", "schema": "Grasp", "kind": "python"},
    ...          "RuntimeError: jammed")
    'Grasp[1] (schema Grasp, instance 2): RuntimeError: jammed'
    """
    return message if who is None else f"{part_text(who)}: {message}"


def _message(p: Proc, errors: list[tuple[int, str]],
             last_error: tuple[Any, str] | None) -> str:
    """What the process at the bottom of the chain said about its end."""
    if last_error is not None and last_error[0] is p:
        return last_error[1]
    if isinstance(p, RefProc):
        e = p.entry
        if e is not None and e.status == KILLED:
            return "the shared SI was killed from another context (Definition 7)"
    if isinstance(p, PyProc) and p.said:
        return p.said
    if p.id:
        for pid, message in reversed(errors):
            if pid == p.id:
                return message
    if isinstance(p, AutoProc) and p.state:
        args = f"[{', '.join(format_value(a) for a in p.args)}]" if p.args else ""
        return f"it reached its {STATUS_TEXT[p.status]} state {p.state}{args}"
    return ""
