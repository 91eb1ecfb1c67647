"""Helpers shared by the semantics tests: exploring terms, hand-built LTSs, an exact
(isomorphism) comparison, and small path enumerations.

Nothing here computes an expected value from the implementation: the expected LTSs of
the tests are written by hand with :func:`lts`, and :func:`isomorphic` checks that the
explored LTS is exactly that one (same number of states, same statuses, the same
labelled transitions up to renaming of states).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Mapping, Sequence

from robotschemas.equivalence import compare
from robotschemas.loader import explore_term
from robotschemas.semantics.explore import Exploration
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING, TAU, TICK

__all__ = [
    "ABORT",
    "OK",
    "PORTS",
    "RUNNING",
    "TAU",
    "TICK",
    "explore",
    "isomorphic",
    "lts",
    "reachable_by",
    "strongly_equal",
]

#: the default program of the hand-worked cases: every port has the domain {0, 1}
PORTS = "port a, b, c, d, x, y, z"


def explore(term: str, timed: bool, program: str = PORTS, **options: object) -> Exploration:
    """The on-the-fly exploration of ``term`` (in ``program``)."""
    return explore_term(program, term, timed=timed, **options)


def lts(
    states: Mapping[str, str] | Sequence[str],
    edges: Iterable[tuple[str, str, str]],
    ok: Iterable[str] = (),
    abort: Iterable[str] = (),
    initial: str | None = None,
) -> LTS:
    """A hand-written LTS over named states (the first state is initial unless
    ``initial`` says otherwise); states in ``ok``/``abort`` get that status."""
    names = list(states)
    index = {n: i for i, n in enumerate(names)}
    if initial is not None:  # move the initial state to 0
        names.remove(initial)
        names.insert(0, initial)
        index = {n: i for i, n in enumerate(names)}
    ok_set, abort_set = set(ok), set(abort)
    for n in ok_set | abort_set:
        assert n in index, f"unknown state {n!r}"
    status = [OK if n in ok_set else ABORT if n in abort_set else RUNNING for n in names]
    triples = []
    for s, label, t in edges:
        assert s in index and t in index, f"unknown state in edge {(s, label, t)}"
        triples.append((index[s], label, index[t]))
    return LTS.from_edges(len(names), triples, status=status)


def _edges(g: LTS) -> set[tuple[int, str, int]]:
    return set(g.transitions())


def isomorphic(actual: LTS, expected: LTS) -> bool:
    """Whether the two LTSs are the same up to renaming states: same number of states,
    statuses, and the same set of (source, label, target) triples, initial to initial.
    Backtracking search; meant for the small LTSs of hand-worked cases."""
    n = actual.num_states
    if n != expected.num_states:
        return False
    ea, ee = _edges(actual), _edges(expected)
    if len(ea) != len(ee):
        return False
    out_a: list[list[tuple[str, int]]] = [[] for _ in range(n)]
    out_e: list[list[tuple[str, int]]] = [[] for _ in range(n)]
    in_a: list[list[str]] = [[] for _ in range(n)]
    in_e: list[list[str]] = [[] for _ in range(n)]
    for s, lab, t in ea:
        out_a[s].append((lab, t))
        in_a[t].append(lab)
    for s, lab, t in ee:
        out_e[s].append((lab, t))
        in_e[t].append(lab)

    def signature(g: LTS, outs: list[list[tuple[str, int]]], ins: list[list[str]],
                  s: int) -> tuple[object, ...]:
        return (int(g.status[s]), tuple(sorted(lab for lab, _ in outs[s])),
                tuple(sorted(ins[s])))

    sig_a = [signature(actual, out_a, in_a, s) for s in range(n)]
    sig_e = [signature(expected, out_e, in_e, s) for s in range(n)]
    if sorted(map(repr, sig_a)) != sorted(map(repr, sig_e)):
        return False
    # order the actual states by BFS from the initial state, so neighbours come early
    order: list[int] = []
    seen = {actual.initial}
    queue = deque([actual.initial])
    while queue:
        s = queue.popleft()
        order.append(s)
        for _, t in out_a[s]:
            if t not in seen:
                seen.add(t)
                queue.append(t)
    order.extend(s for s in range(n) if s not in seen)
    mapping: dict[int, int] = {}
    used: set[int] = set()

    def consistent(s: int, m: int) -> bool:
        for lab, t in out_a[s]:
            if t in mapping and (m, lab, mapping[t]) not in ee:
                return False
        for lab, t in out_e[m]:
            back = [x for x, y in mapping.items() if y == t]
            if back and (s, lab, back[0]) not in ea:
                return False
        # incoming edges from already mapped states
        for x, y in mapping.items():
            for lab, t in out_a[x]:
                if t == s and (y, lab, m) not in ee:
                    return False
        return True

    def search(i: int) -> bool:
        if i == len(order):
            return all((mapping[s], lab, mapping[t]) in ee for s, lab, t in ea)
        s = order[i]
        candidates = [expected.initial] if s == actual.initial else range(n)
        for m in candidates:
            if m in used or sig_e[m] != sig_a[s]:
                continue
            if not consistent(s, m):
                continue
            mapping[s] = m
            used.add(m)
            if search(i + 1):
                return True
            del mapping[s]
            used.discard(m)
        return False

    return search(0)


def describe_lts(g: LTS) -> str:
    """A readable dump, for assertion messages."""
    stat = {RUNNING: "", OK: " ok", ABORT: " abort"}
    lines = [f"{s}{stat[int(g.status[s])]}" for s in range(g.num_states)]
    lines += [f"  {s} -{lab}-> {t}" for s, lab, t in sorted(g.transitions())]
    return "\n".join(lines)


def assert_lts(actual: LTS, expected: LTS) -> None:
    """The explored LTS is exactly the hand-made one (isomorphic), which implies strong
    bisimilarity; the message shows both on failure."""
    assert isomorphic(actual, expected), (
        f"explored:\n{describe_lts(actual)}\nexpected:\n{describe_lts(expected)}")
    assert compare(actual, expected, "strong").equal


def strongly_equal(a: LTS, b: LTS) -> bool:
    return compare(a, b, "strong").equal


def reachable_by(g: LTS, labels: Sequence[str]) -> set[int]:
    """The states reached by exactly this sequence of labels (tau included, nothing
    skipped)."""
    succ = g.successors()
    current = {g.initial}
    for text in labels:
        a = g.label_id(text)
        current = {t for s in current for b, t in succ[s] if b == a}
    return current


def tick_counts_at(exp: Exploration, port: str, limit: int = 40) -> set[int]:
    """Every number of ticks that some path has taken when ``port``'s slot becomes
    full (an output slot is only ever filled by the process itself)."""
    g = exp.lts
    j = exp.ports.index(port)
    succ = g.successors()
    tick = g.label_id(TICK)

    def full(s: int) -> bool:
        return exp.states[s][1][j] is not None

    found: set[int] = set()
    start = (g.initial, 0)
    seen = {start}
    todo = [start]
    while todo:
        s, k = todo.pop()
        for a, t in succ[s]:
            k2 = k + 1 if a == tick else k
            if k2 > limit:
                continue
            if not full(s) and full(t):
                found.add(k)
            if (t, k2) not in seen:
                seen.add((t, k2))
                todo.append((t, k2))
    return found
