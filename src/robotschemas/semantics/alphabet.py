"""The alphabet of a plan: every label its LTS can have, read from the plan's text.

A plan's LTS has the labels ``p?v`` (the environment writes ``v`` to input ``p``; ``v``
in ``p``'s domain), ``q!v`` (it reads ``v`` from output ``q``; a process may write any
value), ``c.v`` (a visible transfer on connection ``c`` of a network, ``##`` or ``#``
that no assemblage encloses), ``tau`` and, in timed mode, ``tick``.  :func:`alphabet`
finds the ports and connections without exploring, so that a label that cannot occur
at all (``req1=1`` for ``req1?1``, a port that does not exist) is an error before any
work is done, rather than a trace answered "impossible".

Examples
--------
>>> from robotschemas.loader import parse_text, resolve_target
>>> model, term = resolve_target(parse_text("port a: 0..2, b\\nT = (IN[a]<v> : OUT[x, v], "
...                                         "IN[x]<w> : OUT[b, w])"), "T", None)
>>> al = alphabet(model, term)
>>> al.ins, al.outs, al.connections
({'a': (0, 1, 2)}, ('b',), ('x',))
>>> check_labels(["a?2", "x.1", "b!1", "tick"], al)
>>> try:
...     check_labels(["a=1", "b!1"], al)
... except RSError as e:
...     print(str(e).partition(" (inputs")[0])
'a=1' cannot occur: a label is p?v (input), q!v (output), c.v (connection) or tick
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..errors import RSError
from ..expressions import Value, format_value
from ..syntax import ast as A
from ..syntax.interface import concurrent_parts, is_concurrent, term_interface, wire
from ..syntax.model import Model

__all__ = ["Alphabet", "alphabet", "check_labels", "visible_connections"]


@dataclass(frozen=True)
class Alphabet:
    """The ports and visible connections of a plan (the labels its LTS can have)."""

    ins: dict[str, tuple[Value, ...]]  # input port -> the values the environment writes
    outs: tuple[str, ...]
    connections: tuple[str, ...]  # names c of the labels c.v
    timed: bool = True

    def describe(self) -> str:
        """``inputs: a, b; outputs: c; connections: none``."""
        def names(items: Sequence[str]) -> str:
            return ", ".join(items) if items else "none"
        return (f"inputs: {names(list(self.ins))}; outputs: {names(self.outs)}; "
                f"connections: {names(self.connections)}")


def visible_connections(model: Model, term: A.Term) -> tuple[str, ...]:
    """The names of the connections whose transfers ``term``'s LTS shows, sorted.

    Connections of networks, ``##`` and ``#`` anywhere in the term and in the bodies of
    the definitions it instantiates, except inside an assemblage (which hides them).
    """
    found: set[str] = set()
    seen: set[str] = set()
    stack = [term]
    while stack:
        t = stack.pop()
        if isinstance(t, A.Assemblage | A.Primitive):
            continue
        if isinstance(t, A.Instance):
            info = model.schemas.get(t.name)
            if info is not None and info.body is not None and t.name not in seen:
                seen.add(t.name)
                stack.append(info.body)
            continue
        if is_concurrent(t):
            comps, conn, expose, hide = concurrent_parts(t)
            w = wire([term_interface(c, model, strict=False) for c in comps], comps, conn,
                     expose, hide)
            found.update(g.name for g in w.groups)
            stack.extend(comps)
        elif isinstance(t, A.Compose):
            stack.extend((t.left, t.right))
    return tuple(sorted(found))


def alphabet(model: Model, term: A.Term, timed: bool = True) -> Alphabet:
    """The :class:`Alphabet` of ``term`` in ``model``."""
    iface = term_interface(term, model, strict=False)
    ins = {p: tuple(model.domain(p)) for p in iface.ins}
    return Alphabet(ins, iface.outs, visible_connections(model, term), timed)


def _fault(label: str, al: Alphabet) -> str | None:
    """Why ``label`` cannot occur, or None when it can."""
    if label == "tick":
        return None if al.timed else "the untimed semantics has no tick"
    if label == "tau":
        return "'tau' is not observable; leave it out of the trace"
    for c in al.connections:
        if label.startswith(c + ".") and len(label) > len(c) + 1:
            return None
    port, q, value = label.partition("?")
    if q and port in al.ins:
        domain = al.ins[port]
        if value in {format_value(v) for v in domain}:
            return None
        shown = ", ".join(format_value(v) for v in domain[:12])
        more = ", ..." if len(domain) > 12 else ""
        return (f"{value or '(nothing)'} is not in the domain of input {port} "
                f"({shown}{more}): the environment writes only values of it")
    if q and port in al.outs:
        return f"{port} is an output port: the environment reads it as {port}!v"
    port, bang, value = label.partition("!")
    if bang and port in al.outs and value:
        return None
    if bang and port in al.ins:
        return f"{port} is an input port: the environment writes it as {port}?v"
    if q or bang:
        kind = "input" if q else "output"
        return f"'{port}' is no {kind} port of this plan"
    name, dot, _ = label.rpartition(".")
    if dot and name:
        return f"'{name}' is no visible connection of this plan"
    return "a label is p?v (input), q!v (output), c.v (connection) or tick"


def check_labels(labels: Sequence[str], al: Alphabet) -> None:
    """Raise :class:`~robotschemas.errors.RSError` for the first label of ``labels``
    that cannot occur in a plan with alphabet ``al``, naming its ports and connections.
    """
    for label in labels:
        fault = _fault(label, al)
        if fault is not None:
            raise RSError(f"'{label}' cannot occur: {fault} ({al.describe()})")
