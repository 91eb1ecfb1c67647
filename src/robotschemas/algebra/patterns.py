"""Term patterns with metavariables: matching, substitution, and positions in terms.

A pattern is an ordinary term in which instances named by a metavariable (``A``, ``B``,
``C`` with no arguments) stand for any term.  :func:`match` finds a substitution that
makes a pattern equal to a term; :func:`substitute` applies one.

Examples
--------
>>> from ..syntax.parser import parse_term
>>> from ..syntax.printer import format_term
>>> s = match(parse_term("A ; (B ; C)"), parse_term("X ; (Y ; (Z : W))"))
>>> sorted((k, format_term(v)) for k, v in s.items())
[('A', 'X'), ('B', 'Y'), ('C', 'Z : W')]
>>> format_term(substitute(parse_term("(A ; B) ; C"), s))
'(X ; Y) ; Z : W'
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping

from ..syntax import ast as A
from .laws import METAVARIABLES

__all__ = ["is_metavariable", "map_term", "match", "positions", "replace_at", "substitute"]

Position = tuple[int, ...]


def is_metavariable(t: A.Term, names: tuple[str, ...] = METAVARIABLES) -> bool:
    return isinstance(t, A.Instance) and t.name in names and not t.args and \
        t.ins is None and not t.results and t.label is None


def children(t: A.Term) -> tuple[A.Term, ...]:
    if isinstance(t, A.Compose):
        return (t.left, t.right)
    if isinstance(t, A.Network | A.Assemblage):
        return t.components
    return ()


def rebuild(t: A.Term, kids: tuple[A.Term, ...]) -> A.Term:
    if isinstance(t, A.Compose):
        return A.Compose(t.op, kids[0], kids[1])
    if isinstance(t, A.Network):
        return A.Network(kids, t.connect)
    if isinstance(t, A.Assemblage):
        return A.Assemblage(kids, t.connect, t.expose)
    return t


def map_term(t: A.Term, fn: Callable[[A.Term], A.Term | None]) -> A.Term:
    """Replace, top-down, every subterm for which ``fn`` returns a term."""
    found = fn(t)
    if found is not None:
        return found
    kids = children(t)
    if not kids:
        return t
    return rebuild(t, tuple(map_term(k, fn) for k in kids))


def substitute(pattern: A.Term, subst: Mapping[str, A.Term]) -> A.Term:
    """``pattern`` with every metavariable replaced by its term in ``subst``."""
    def fill(t: A.Term) -> A.Term | None:
        if isinstance(t, A.Instance) and is_metavariable(t, tuple(subst)):
            return subst[t.name]
        return None

    return map_term(pattern, fill)


def match(pattern: A.Term, term: A.Term, subst: dict[str, A.Term] | None = None
          ) -> dict[str, A.Term] | None:
    """A substitution ``s`` with ``substitute(pattern, s) == term``, or None."""
    s: dict[str, A.Term] = {} if subst is None else subst
    if is_metavariable(pattern):
        assert isinstance(pattern, A.Instance)
        bound = s.get(pattern.name)
        if bound is None:
            s[pattern.name] = term
            return s
        return s if bound == term else None
    if type(pattern) is not type(term):
        return None
    if isinstance(pattern, A.Compose):
        assert isinstance(term, A.Compose)
        if pattern.op != term.op:
            return None
    elif isinstance(pattern, A.Network | A.Assemblage):
        assert isinstance(term, A.Network | A.Assemblage)
        if len(pattern.components) != len(term.components):
            return None
        if pattern.connect != term.connect:
            return None
        if isinstance(pattern, A.Assemblage) and pattern.expose != term.expose:  # type: ignore[union-attr]
            return None
    else:
        return s if pattern == term else None
    for p, t in zip(children(pattern), children(term), strict=True):
        if match(p, t, s) is None:
            return None
    return s


def positions(t: A.Term, at: Position = ()) -> Iterator[tuple[Position, A.Term]]:
    """Every subterm with its position (child indices from the root), pre-order."""
    yield at, t
    for i, k in enumerate(children(t)):
        yield from positions(k, (*at, i))


def replace_at(t: A.Term, at: Position, new: A.Term) -> A.Term:
    if not at:
        return new
    kids = list(children(t))
    kids[at[0]] = replace_at(kids[at[0]], at[1:], new)
    return rebuild(t, tuple(kids))
