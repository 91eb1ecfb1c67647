"""Guardedness: a recursive reference must come after some process that takes a step.

For every term we compute, statically and conservatively, (a) which defined schemas it
starts before any step is taken and (b) whether it can end before any step.  ``NULL``,
``STOP``, ``ABORT``, ``EXISTS``/``LOCATE`` and ``DELAY[0]`` can end at once; every other
primitive and every basic schema is taken to run at least one step.  A definition that can
reach itself through "starts at once" edges is unguarded (``X = X ; A``,
``X = NULL ; X``, ``X = (X, A)``), and so is ``P :: Q`` whose P can end at once, or
``P :; Q`` whose P and Q both can.

Examples
--------
>>> from .parser import parse_program
>>> from .model import build_model
>>> m, _ = build_model(parse_program("schema A\\nX = A ; X\\nY = NULL ; Y"))
>>> [d.message for d in check_guarded(m)]
["unguarded recursion: 'Y' can reach itself before any process takes a step"]
"""

from __future__ import annotations

from ..errors import Diagnostic
from . import ast as A
from .interface import concurrent_parts, is_concurrent
from .model import Model

__all__ = ["check_guarded", "starts_at_once"]

_INSTANT = {"NULL", "STOP", "ABORT", "EXISTS", "LOCATE"}


def _is_zero(e: A.Expr) -> bool:
    return isinstance(e, A.Num) and e.value == 0


def starts_at_once(
    t: A.Term, instant: dict[str, bool], refs: list[A.Instance] | None = None
) -> bool:
    """Whether ``t`` can end before any step; appends the defined-schema instances it
    starts at once to ``refs``.  ``instant`` says which definitions can end at once."""
    ok, abort = _ends_at_once(t, instant, [] if refs is None else refs)
    return ok or abort


def _ends_at_once(t: A.Term, instant: dict[str, bool], refs: list[A.Instance]
                  ) -> tuple[bool, bool]:
    """(can end ok at once, can end abort at once), conservatively."""
    if isinstance(t, A.Primitive):
        if t.name == "DELAY":
            return (bool(t.args) and _is_zero(t.args[0]), False)
        if t.name == "ABORT":
            return (False, True)
        return (t.name in _INSTANT, False)
    if isinstance(t, A.Instance):
        if t.name in instant:
            refs.append(t)
            return (instant[t.name], instant[t.name])
        return (False, False)
    if isinstance(t, A.Compose):
        if t.op == ";":
            lo, la = _ends_at_once(t.left, instant, refs)
            if lo or la:
                return _ends_at_once(t.right, instant, refs)
            return (False, False)
        if t.op == ":":
            lo, la = _ends_at_once(t.left, instant, refs)
            if lo:
                ro, ra = _ends_at_once(t.right, instant, refs)
                return (ro, la or ra)
            return (False, la)  # P aborting at once ends P : Q at once
        if t.op in ("::", ":;"):
            lo, la = _ends_at_once(t.left, instant, refs)
            if lo:
                _ends_at_once(t.right, instant, refs)
            return (False, la)
    if is_concurrent(t):
        comps, _, _, _ = concurrent_parts(t)
        ends = [_ends_at_once(c, instant, refs) for c in comps]
        if isinstance(t, A.Compose) and t.op == "##":
            return ends[0]
        if isinstance(t, A.Compose) and t.op == "#":
            return (any(o for o, _ in ends), any(a for _, a in ends))
        every = all(o or a for o, a in ends)
        return (every and all(o for o, _ in ends), every and any(a for _, a in ends))
    return (False, False)


def check_guarded(model: Model) -> list[Diagnostic]:
    """Diagnostics for unguarded recursion and unguarded recurring operators.

    Linear in the program's size: "can end at once" is a least fixpoint computed with a
    worklist (a definition is looked at again only when one it starts changes), and
    "reaches itself" is membership in a cycle of the "starts at once" graph, found with
    one pass of Tarjan's strongly connected components.
    """
    defs = {n: s.body for n, s in model.schemas.items() if s.body is not None}
    instant = _instant_definitions(defs)
    edges: dict[str, list[A.Instance]] = {}
    for n, body in defs.items():
        assert body is not None
        refs: list[A.Instance] = []
        starts_at_once(body, instant, refs)
        edges[n] = [r for r in refs if r.name in defs]
    component = _components({n: [r.name for r in rs] for n, rs in edges.items()})
    diags: list[Diagnostic] = []
    for n in defs:
        # n reaches itself iff it starts at once a definition of its own strongly
        # connected component (itself, or another member of a cycle through it)
        hit = next((r for r in edges[n] if component[r.name] == component[n]), None)
        if hit is not None:
            diags.append(Diagnostic(
                "error", f"unguarded recursion: '{n}' can reach itself before any process "
                "takes a step", hit.span))
    for body in defs.values():
        assert body is not None
        for s in A.subterms(body):
            if isinstance(s, A.Compose) and s.op == "::" and starts_at_once(s.left, instant):
                diags.append(Diagnostic(
                    "error", "unguarded '::': its left operand can end without taking a "
                    "step, so it would start copies forever", s.span))
            if isinstance(s, A.Compose) and s.op == ":;" and starts_at_once(
                    s.left, instant) and starts_at_once(s.right, instant):
                diags.append(Diagnostic(
                    "error", "unguarded ':;': both operands can end without taking a step, "
                    "so it would repeat forever", s.span))
    return diags


def _instant_definitions(defs: dict[str, A.Term]) -> dict[str, bool]:
    """Which definitions can end before any step: the least fixpoint, by worklist.

    ``starts_at_once`` is monotone in ``instant`` (False -> True can only turn results
    to True), so each definition changes at most once and is re-examined only when a
    definition its body names has changed.
    """
    instant = dict.fromkeys(defs, False)
    users: dict[str, list[str]] = {}
    for n, body in defs.items():
        for m in {s.name for s in A.subterms(body) if isinstance(s, A.Instance)}:
            if m in defs:
                users.setdefault(m, []).append(n)
    todo = list(defs)
    queued = set(todo)
    while todo:
        n = todo.pop()
        queued.discard(n)
        if not instant[n] and starts_at_once(defs[n], instant):
            instant[n] = True
            for u in users.get(n, ()):
                if u not in queued and not instant[u]:
                    queued.add(u)
                    todo.append(u)
    return instant


def _components(graph: dict[str, list[str]]) -> dict[str, int]:
    """Tarjan's strongly connected components, iteratively: node -> component number."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    comp: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    counter = 0
    for root in graph:
        if root in index:
            continue
        work = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, i = work[-1]
            succ = graph.get(v, ())
            if i < len(succ):
                work[-1] = (v, i + 1)
                w = succ[i]
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, 0))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
            if low[v] == index[v]:
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp[w] = index[v]
                    if w == v:
                        break
    return comp

