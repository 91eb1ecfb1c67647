"""Dwyer's specification patterns as LTL (docs/properties.md lists every expansion).

The patterns of Dwyer, Avrunin and Corbett (ICSE 1999) with their five scopes, written
with the same operators as a hand-written formula: ``unless`` is the weak until
(``F unless G`` holds when F holds until G, or for ever).  ``response(P, S) within N``
replaces each "eventually S" of the response pattern by its bounded form (S within N
ticks); it is a safety property.

Examples
--------
>>> from .parse import parse_ltl
>>> from .formula import render
>>> render(expand(parse_ltl("absence(drop!_) between grasp?_ and release?_")))
'always (grasp?_ and not release?_ and eventually release?_ -> not drop!_ until release?_)'
>>> render(expand(parse_ltl("precedence(ready?_, go!_)")))
'not go!_ unless ready?_'
"""

from __future__ import annotations

from . import formula as F

__all__ = ["expand"]


def _atom(text: str) -> F.Atom:
    return F.Atom("word", text)


def _not(f: F.Formula) -> F.Formula:
    return F.Unary("not", f)


def _and(*fs: F.Formula) -> F.Formula:
    out = fs[0]
    for f in fs[1:]:
        out = F.Binary("and", out, f)
    return out


def _or(a: F.Formula, b: F.Formula) -> F.Formula:
    return F.Binary("or", a, b)


def _imp(a: F.Formula, b: F.Formula) -> F.Formula:
    return F.Binary("->", a, b)


def _always(f: F.Formula) -> F.Formula:
    return F.Unary("always", f)


def _ev(f: F.Formula, bound: int | None = None) -> F.Formula:
    return F.Unary("eventually", f, bound)


def _until(a: F.Formula, b: F.Formula, bound: int | None = None) -> F.Formula:
    return F.Binary("until", a, b, bound)


def _unless(a: F.Formula, b: F.Formula) -> F.Formula:
    return F.Binary("unless", a, b)


def expand(f: F.Formula) -> F.Formula:
    """``f`` with every pattern replaced by its LTL expansion (recursively)."""
    if isinstance(f, F.Atom):
        return f
    if isinstance(f, F.Unary):
        return F.Unary(f.op, expand(f.arg), f.bound, col=f.col)
    if isinstance(f, F.Binary):
        return F.Binary(f.op, expand(f.left), expand(f.right), f.bound, col=f.col)
    args = [expand(a) for a in f.args]
    scope = f.scope or F.Scope("globally")
    q = expand(scope.first) if scope.first is not None else None
    r = expand(scope.second) if scope.second is not None else None
    if scope.kind == "before":  # `before R`: R is the scope's only formula
        q, r = None, q
    return _pattern(f.name, args, f.within, scope.kind, q, r)


def _pattern(name: str, args: list[F.Formula], within: int | None, kind: str,
             q: F.Formula | None, r: F.Formula | None) -> F.Formula:
    """The LTL of pattern ``name`` in scope ``kind`` (Q opens it, R closes it)."""
    if name == "absence":
        return _universality(_not(args[0]), kind, q, r)
    if name == "universality":
        return _universality(args[0], kind, q, r)
    if name == "existence":
        return _existence(args[0], kind, q, r)
    if name == "precedence":
        return _precedence(args[0], args[1], kind, q, r)
    return _response(args[0], args[1], within, kind, q, r)


def _universality(p: F.Formula, kind: str, q: F.Formula | None,
                  r: F.Formula | None) -> F.Formula:
    # absence(P) is universality(not P) in every scope
    if kind == "globally":
        return _always(p)
    if kind == "before":
        assert r is not None
        return _imp(_ev(r), _until(p, r))
    assert q is not None
    if kind == "after":
        return _always(_imp(q, _always(p)))
    assert r is not None
    if kind == "between":
        return _always(_imp(_and(q, _not(r), _ev(r)), _until(p, r)))
    return _always(_imp(_and(q, _not(r)), _unless(p, r)))  # after Q until R


def _existence(p: F.Formula, kind: str, q: F.Formula | None,
               r: F.Formula | None) -> F.Formula:
    if kind == "globally":
        return _ev(p)
    if kind == "before":
        assert r is not None
        return _unless(_not(r), _and(p, _not(r)))
    assert q is not None
    if kind == "after":
        return _or(_always(_not(q)), _ev(_and(q, _ev(p))))
    assert r is not None
    if kind == "between":
        return _always(_imp(_and(q, _not(r)), _unless(_not(r), _and(p, _not(r)))))
    return _always(_imp(_and(q, _not(r)), _until(_not(r), _and(p, _not(r)))))


def _precedence(s: F.Formula, p: F.Formula, kind: str, q: F.Formula | None,
                r: F.Formula | None) -> F.Formula:
    """S precedes P: P does not happen before S has."""
    if kind == "globally":
        return _unless(_not(p), s)
    if kind == "before":
        assert r is not None
        return _imp(_ev(r), _until(_not(p), _or(s, r)))
    assert q is not None
    if kind == "after":
        return _or(_always(_not(q)), _ev(_and(q, _unless(_not(p), s))))
    assert r is not None
    if kind == "between":
        return _always(_imp(_and(q, _not(r), _ev(r)), _until(_not(p), _or(s, r))))
    return _always(_imp(_and(q, _not(r)), _unless(_not(p), _or(s, r))))


def _response(p: F.Formula, s: F.Formula, within: int | None, kind: str,
              q: F.Formula | None, r: F.Formula | None) -> F.Formula:
    """S responds to P: every P is followed by S (within N ticks with ``within``)."""
    if kind in ("globally", "after"):
        body = _always(_imp(p, _ev(s, within)))
        if kind == "globally":
            return body
        assert q is not None
        return _always(_imp(q, body))
    assert r is not None
    # "S before R" after a P, bounded by N ticks when `within` is given
    answer = _imp(p, _until(_not(r), _and(s, _not(r)), within))
    if kind == "before":
        return _imp(_ev(r), _until(answer, r))
    assert q is not None
    if kind == "between":
        return _always(_imp(_and(q, _not(r), _ev(r)), _until(answer, r)))
    return _always(_imp(_and(q, _not(r)), _unless(answer, r)))
