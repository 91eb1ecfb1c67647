"""Weak trace equivalence: subset construction over ``tau``-closures.

A trace is a sequence of visible labels (every label but ``tau``; ``tick`` is
visible); ``s =w=> t`` allows ``tau``-moves anywhere.  Status counts as a final
pseudo-action: ``w . ok`` is a trace of ``s`` when ``s =w=> t`` with ``t`` ended ok (and
likewise ``abort``; with ``ignore_status`` both are the pseudo-action ``ended``).

* :func:`trace_difference` searches the pairs of reachable subsets of two LTSs
  breadth first and returns a shortest trace of exactly one of them;
* :func:`determinize` builds the subset automaton as an LTS (end statuses become
  ``tau``-moves to an ok or abort sink), whose strong minimisation is the minimal
  trace-equivalent LTS;
* :func:`trace_partition` groups the states of one LTS by trace set.

The subset construction is exponential in the worst case (trace equivalence is
PSPACE-complete); it is linear in the size of the subset automaton it builds.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> p = LTS.from_edges(4, [(0, "a", 1), (1, "b", 2), (1, "c", 3)])
>>> q = LTS.from_edges(5, [(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "c", 4)])
>>> trace_difference(p, q) is None
True
>>> trace_difference(p, LTS.from_edges(2, [(0, "a", 1)]))
(('a', 'b'), 0)
"""

from __future__ import annotations

from collections import deque

import numpy as np

from robotschemas.equivalence._common import IntArray, canonical, reachable, restrict
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING, TAU

__all__ = ["determinize", "has_trace", "trace_difference", "trace_partition"]

Subset = frozenset[int]


class _Moves:
    """Successors of one LTS by label text, with ``tau``-closure."""

    def __init__(self, lts: LTS, ignore_status: bool) -> None:
        self.lts = lts
        self.ignore_status = ignore_status
        self.by_label: list[dict[str, list[int]]] = [{} for _ in range(lts.num_states)]
        self.tau: list[list[int]] = [[] for _ in range(lts.num_states)]
        for s, a, t in lts.transitions():
            if a == TAU:
                self.tau[s].append(t)
            else:
                self.by_label[s].setdefault(a, []).append(t)
        self.status: list[int] = lts.status.tolist()

    def closure(self, states: set[int]) -> Subset:
        todo = list(states)
        seen = set(states)
        while todo:
            for t in self.tau[todo.pop()]:
                if t not in seen:
                    seen.add(t)
                    todo.append(t)
        return frozenset(seen)

    def step(self, subset: Subset, label: str) -> Subset:
        out: set[int] = set()
        for s in subset:
            out.update(self.by_label[s].get(label, ()))
        return self.closure(out) if out else frozenset()

    def labels(self, subset: Subset) -> set[str]:
        out: set[str] = set()
        for s in subset:
            out.update(self.by_label[s])
        return out

    def ends(self, subset: Subset) -> set[str]:
        out: set[str] = set()
        for s in subset:
            st = self.status[s]
            if st != RUNNING:
                out.add("ended" if self.ignore_status else ("ok" if st == OK else "abort"))
        return out


def has_trace(lts: LTS, trace: tuple[str, ...], ignore_status: bool = False) -> bool:
    """Whether ``trace`` (possibly ending in ``ok``/``abort``/``ended``) is a trace.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS, OK
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)], status=[0, 0, OK])
    >>> has_trace(lts, ("a", "ok")), has_trace(lts, ("a", "abort")), has_trace(lts, ("b",))
    (True, False, False)
    """
    moves = _Moves(lts, ignore_status)
    current = moves.closure({lts.initial})
    for i, a in enumerate(trace):
        if i == len(trace) - 1 and a in ("ok", "abort", "ended"):
            return a in moves.ends(current)
        current = moves.step(current, a)
        if not current:
            return False
    return True


def trace_difference(
    lts1: LTS, lts2: LTS, ignore_status: bool = False
) -> tuple[tuple[str, ...], int] | None:
    """A shortest trace of exactly one LTS and which (0 or 1), or None if trace-equal."""
    m1, m2 = _Moves(lts1, ignore_status), _Moves(lts2, ignore_status)
    start = (m1.closure({lts1.initial}), m2.closure({lts2.initial}))
    parent: dict[tuple[Subset, Subset], tuple[tuple[Subset, Subset], str] | None] = {start: None}
    queue = deque([start])

    def path(node: tuple[Subset, Subset]) -> list[str]:
        out: list[str] = []
        link = parent[node]
        while link is not None:
            node, a = link
            out.append(a)
            link = parent[node]
        return out[::-1]

    while queue:
        node = queue.popleft()
        s1, s2 = node
        e1, e2 = m1.ends(s1), m2.ends(s2)
        if e1 != e2:
            side = 0 if e1 - e2 else 1
            end = sorted((e1 - e2) or (e2 - e1))[0]
            return (*path(node), end), side
        for a in sorted(m1.labels(s1) | m2.labels(s2)):
            t1, t2 = m1.step(s1, a), m2.step(s2, a)
            if not t1 or not t2:
                return (*path(node), a), 0 if t1 else 1
            nxt = (t1, t2)
            if nxt not in parent:
                parent[nxt] = (node, a)
                queue.append(nxt)
    return None


def _subset_automaton(
    lts: LTS, starts: list[Subset], moves: _Moves
) -> tuple[LTS, dict[Subset, int]]:
    index: dict[Subset, int] = {}
    order: list[Subset] = []
    for s in starts:
        if s not in index:
            index[s] = len(order)
            order.append(s)
    edges: list[tuple[int, str, int]] = []
    ends: list[tuple[int, str]] = []
    i = 0
    while i < len(order):
        subset = order[i]
        for a in sorted(moves.labels(subset)):
            t = moves.step(subset, a)
            if t not in index:
                index[t] = len(order)
                order.append(t)
            edges.append((i, a, index[t]))
        ends.extend((i, e) for e in sorted(moves.ends(subset)))
        i += 1
    k = len(order)
    sink = {"ok": k, "ended": k, "abort": k + 1}
    status = [RUNNING] * k + [OK, ABORT]
    edges.extend((i, TAU, sink[e]) for i, e in ends)
    result = LTS.from_edges(
        k + 2, edges, status=status, initial=0, labels=lts.labels, complete=lts.complete
    )
    return result, index


def determinize(lts: LTS, ignore_status: bool = False) -> LTS:
    """The subset automaton of ``lts`` as an LTS (trace-equivalent to it).

    State ``i < k`` is a reachable ``tau``-closed subset; the last two states are an ok
    sink and an abort sink, reached by a ``tau``-move from every subset that holds a
    state of that status (with ``ignore_status``: the ok sink for any ended state).

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS, OK
    >>> lts = LTS.from_edges(3, [(0, "a", 1), (0, "a", 2)], status=[0, OK, 0])
    >>> sorted(determinize(lts).transitions())
    [(0, 'a', 1), (1, 'tau', 2)]
    """
    moves = _Moves(lts, ignore_status)
    result, _ = _subset_automaton(lts, [moves.closure({lts.initial})], moves)
    return restrict(result, reachable(result))


def trace_partition(lts: LTS, ignore_status: bool = False) -> IntArray:
    """Group the states of ``lts`` by their sets of traces (canonical block ids).

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(4, [(0, "a", 1), (2, "tau", 3), (3, "a", 1)])
    >>> trace_partition(lts).tolist()
    [0, 1, 0, 0]
    """
    from robotschemas.equivalence.signature import strong_signature

    moves = _Moves(lts, ignore_status)
    starts = [moves.closure({s}) for s in range(lts.num_states)]
    auto, index = _subset_automaton(lts, starts, moves)
    blocks = strong_signature(auto)
    return canonical(np.asarray([blocks[index[s]] for s in starts], dtype=np.int64))
