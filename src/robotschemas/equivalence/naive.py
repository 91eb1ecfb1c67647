"""Reference implementations straight from the definitions (for small LTSs only).

These compute the largest bisimulation as the greatest fixpoint of the transfer
conditions over a *relation* (a set of pairs), with no partition refinement: start
from all pairs of equal status and delete pairs that violate the definition until none
does.  They are meant to check the fast algorithms; cost is O(n^4)-ish per sweep.

* strong: ``p R q`` and ``p -a-> p'`` imply ``q -a-> q'`` with ``p' R q'``;
* branching (van Glabbeek–Weijland): ``p R q`` and ``p -a-> p'`` imply either
  ``a = tau`` and ``p' R q``, or ``q -tau->* q'' -a-> q'`` with ``p' R q'`` and ``p``
  related to every state of the ``tau``-path ``q ... q''``.  (Without state predicates
  relating only ``q''`` is the same, by the stuttering lemma; with the status as a
  predicate the lemma fails and the whole path must stay related, as in stuttering
  equivalence and as the inert-``tau`` algorithms assume.)

both symmetric, and related states always have equal status.
:func:`naive_traces` lists the weak traces up to a length.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(4, [(0, "tau", 1), (1, "a", 2), (3, "a", 2)])
>>> naive_strong(lts).tolist(), naive_branching(lts).tolist()
([0, 1, 2, 1], [0, 0, 1, 0])
"""

from __future__ import annotations

import numpy as np

from robotschemas.equivalence._common import (
    IntArray,
    canonical,
    check_bool,
    check_lts,
    status_classes,
)
from robotschemas.semantics.lts import LTS, OK, RUNNING, TAU

from ..errors import RSValueError

__all__ = ["naive_branching", "naive_strong", "naive_traces"]

_LIMIT = 400


def _relation_to_blocks(n: int, rel: set[tuple[int, int]]) -> IntArray:
    blocks = np.arange(n, dtype=np.int64)
    for p in range(n):
        for q in range(p):
            if (p, q) in rel:
                blocks[p] = blocks[q]
                break
    return canonical(blocks)


def _start(
    lts: LTS, ignore_status: bool
) -> tuple[list[list[tuple[int, int]]], set[tuple[int, int]]]:
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    if lts.num_states > _LIMIT:
        raise RSValueError(f"lts has {lts.num_states} states; the naive reference allows {_LIMIT}")
    cls = status_classes(lts, ignore_status).tolist()
    n = lts.num_states
    rel = {(p, q) for p in range(n) for q in range(n) if cls[p] == cls[q]}
    return lts.successors(), rel


def naive_strong(lts: LTS, *, ignore_status: bool = False) -> IntArray:
    """Strong bisimilarity classes as a relation fixpoint (reference)."""
    succ, rel = _start(lts, ignore_status)

    def matched(p: int, q: int) -> bool:
        return all(any(b == a and (p2, q2) in rel for b, q2 in succ[q]) for a, p2 in succ[p])

    changed = True
    while changed:
        changed = False
        for p, q in sorted(rel):
            if (p, q) in rel and not (matched(p, q) and matched(q, p)):
                rel.discard((p, q))
                rel.discard((q, p))
                changed = True
    return _relation_to_blocks(lts.num_states, rel)


def naive_branching(lts: LTS, *, ignore_status: bool = False) -> IntArray:
    """Branching bisimilarity classes as a relation fixpoint (reference)."""
    succ, rel = _start(lts, ignore_status)
    n = lts.num_states
    tau = lts.label_id(TAU)

    def stutter(p: int, q: int) -> set[int]:
        """States reached from q by tau-moves through states all related to p."""
        seen, todo = {q}, [q]
        while todo:
            for a, t in succ[todo.pop()]:
                if a == tau and t not in seen and (p, t) in rel:
                    seen.add(t)
                    todo.append(t)
        return seen

    def matched(p: int, q: int) -> bool:
        reach = stutter(p, q)
        for a, p2 in succ[p]:
            if a == tau and (p2, q) in rel:
                continue
            if not any(any(b == a and (p2, q3) in rel for b, q3 in succ[q2]) for q2 in reach):
                return False
        return True

    changed = True
    while changed:
        changed = False
        for p, q in sorted(rel):
            if (p, q) in rel and not (matched(p, q) and matched(q, p)):
                rel.discard((p, q))
                rel.discard((q, p))
                changed = True
    return _relation_to_blocks(n, rel)


def naive_traces(lts: LTS, max_length: int, *, ignore_status: bool = False) -> set[tuple[str, ...]]:
    """All weak traces of length at most ``max_length`` (end pseudo-actions count).

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS, OK
    >>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)], status=[0, 0, OK])
    >>> sorted(naive_traces(lts, 2))
    [(), ('a',), ('a', 'ok')]
    """
    check_lts(lts)
    succ = lts.successors()
    labels = lts.labels
    status = lts.status.tolist()
    out: set[tuple[str, ...]] = set()
    # explore (state, trace) pairs; tau moves keep the trace
    todo: list[tuple[int, tuple[str, ...]]] = [(lts.initial, ())]
    seen = set(todo)
    while todo:
        s, w = todo.pop()
        out.add(w)
        if status[s] != RUNNING and len(w) < max_length:
            end = "ended" if ignore_status else ("ok" if status[s] == OK else "abort")
            out.add((*w, end))
        for a, t in succ[s]:
            w2 = w if labels[a] == TAU else (*w, labels[a])
            if len(w2) <= max_length and (t, w2) not in seen:
                seen.add((t, w2))
                todo.append((t, w2))
    return out
