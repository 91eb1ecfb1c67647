"""Analysis answers (docs/design.md section 7): hand-worked cases, and a property test
that every answer on generated terms agrees with brute-force enumeration of paths.

Definitions (design 7): a *quiet* state is running and has no transition but ``tick``
self-loops, *stuck* when something in it waits for a port or an instance, *idle* when
everything waits for time alone; *must terminate* means no quiet state is reachable
and the running states form no cycle once ``tick`` self-loops are ignored; an
observable trace skips ``tau``, and ``tick`` too unless the trace is timed.  With
incomplete explorations, answers that a found witness settles are kept, the others are
None (tested in test_operators.py).
"""

from __future__ import annotations

from collections import deque
from itertools import product

import pytest
from hypothesis import assume, given, note, settings
from hypothesis import strategies as st

from robotschemas.errors import RSError, RSRuntimeError
from robotschemas.loader import explore_definition
from robotschemas.semantics.analysis import analyse, parse_trace, trace_possible
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING, TAU, TICK
from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import parse_program

from .helpers import explore, reachable_by

BOTH = pytest.mark.parametrize("timed", [False, True], ids=["untimed", "timed"])


def stuck(g: LTS, s: int) -> bool:
    """Running, and every outgoing transition is a tick self-loop (design 7)."""
    if g.status[s] != RUNNING:
        return False
    return all(lab == TICK and t == s for src, lab, t in g.transitions() if src == s)


# ============================================================ hand-worked cases

PROGRAM = "port a, b, x\nschema S\nX = OUT[b, 1] ; X\nZ = RAN ; Z\n" \
          "W = DELAY[1] ; W\nV = DELAY[1] ; DELAY[1] ; V"

# term -> (can_succeed, can_abort, quiet, must_terminate, length of the way to quiet):
# quiet is None (no quiet state), "stuck" (something waits for a port or an instance
# nothing will provide) or "idle" (alive, waiting for time alone); derived by hand from
# the definitions above:
HAND: dict[str, tuple[bool, bool, str | None, bool, int | None]] = {
    "NULL": (True, False, None, True, None),
    "ABORT": (False, True, None, True, None),
    "INF": (False, False, "idle", False, 0),         # no move at all (or tick self-loop)
    "IN[a]<v>": (True, False, None, True, None),     # waiting for input is not stuck
    "RAN": (True, False, None, True, None),
    "OUT[b, 1]": (True, False, None, True, None),
    "RAN # ABORT": (False, True, None, True, None),
    "(RAN ; ABORT) # OUT[b, 1]": (True, True, None, True, None),
    "(OUT[x, 1], IN[x]<v>)": (True, False, None, True, None),
    # (S, EXISTS): S may end before EXISTS saw it: EXISTS then waits forever
    "(S, EXISTS[S]<i>)": (True, True, "stuck", False, 1),
    # INF with a full (nobody reads it) and b empty: a?, read, write, a?, b! (5 steps);
    # INF waits for nothing but time, and a full input slot waits for nobody: idle
    "IN[a]<v> : (OUT[b, v] ; INF)": (False, False, "idle", False, 5),
    "X": (False, False, None, False, None),          # a relay loop: a cycle, never ends
    "Z": (False, False, None, False, None),          # a tau self-loop (untimed and timed)
    "V": (False, False, None, False, None),          # timed: a two-state tick cycle
    "[OUT[b, 0] ; OUT[b, 1]]": (False, False, "stuck", False, 1),  # hidden slot stays full
    "[OUT[b, 0] ; OUT[b, 1]] # INF": (False, False, "stuck", False, 1),  # INF and a wait
}


@BOTH
@pytest.mark.parametrize("term", sorted(HAND))
def test_hand_worked_answers(term: str, timed: bool) -> None:
    r = explore(term, timed, PROGRAM)
    a = analyse(r)
    succeed, abort, quiet, must, trace_len = HAND[term]
    assert r.complete and a.complete
    assert (a.can_succeed, a.can_abort, a.can_get_stuck, a.can_idle, a.must_terminate) == (
        succeed, abort, quiet == "stuck", quiet == "idle", must)
    if trace_len is None:
        assert a.stuck_trace is None and a.stuck == []
        assert a.idle_trace is None and a.idle == []
    else:
        found, way = (a.stuck, a.stuck_trace) if quiet == "stuck" else (a.idle, a.idle_trace)
        assert way is not None and len(way) == trace_len
        # the trace leads to a quiet state
        assert any(stuck(r.lts, s) for s in reachable_by(r.lts, way))
        assert found and all(stuck(r.lts, s) for s in found)


def test_delay_loop_is_idle_when_timed_and_a_cycle_when_untimed() -> None:
    # W = DELAY[1] ; W: timed, the restarted DELAY is the same state, so its only move is
    # a tick self-loop: quiet, and idle (it waits for time alone).  Untimed, the DELAY
    # ends by a lazy tau that leads back to the same state: a cycle, not quiet.
    a = analyse(explore_definition(PROGRAM, "W", timed=True))
    assert (a.can_get_stuck, a.can_idle, a.must_terminate) == (False, True, False)
    a = analyse(explore_definition(PROGRAM, "W", timed=False))
    assert (a.can_get_stuck, a.can_idle, a.must_terminate) == (False, False, False)


def test_idle_trace_of_the_docstring_shape() -> None:
    r = explore("IN[a]<v> : (OUT[b, v] ; INF)", False, PROGRAM)
    trace = analyse(r).idle_trace
    assert trace is not None
    # a?v, read, write b, a?w, read b (in some order of the last two)
    assert trace[0].startswith("a?") and trace[1:3] == ["tau", "tau"]
    assert sorted(t[:2] for t in trace[3:]) == ["a?", "b!"]


TRACES = [
    ("IN[a]<v> : OUT[b, v]", ["a?1", "b!1"], True),
    ("IN[a]<v> : OUT[b, v]", ["a?1", "b!0"], False),
    ("IN[a]<v> : OUT[b, v]", ["b!1"], False),
    ("IN[a]<v> : OUT[b, v]", [], True),
    ("IN[a]<v> : OUT[b, v]", ["a?1", "a?0", "b!1"], True),   # a written again, unread
    ("IN[a]<v> : OUT[b, v]", ["a?1", "b!1", "a?0"], False),  # ended: takes no input
    ("IN[a]<v> : OUT[b, v]", ["a?1", "a?0", "a?1"], False),  # the slot is full
    ("(OUT[x, 1], IN[x]<v> : OUT[b, v])", ["x.1", "b!1"], True),
    ("(OUT[x, 1], IN[x]<v> : OUT[b, v])", ["b!1"], False),   # the transfer is visible
    ("[OUT[x, 1], IN[x]<v> : OUT[b, v] as o] expose { o.b as b }", ["b!1"], True),
    ("OUT[b, 0] ; OUT[b, 1]", ["b!1"], False),
    ("OUT[b, 0] ; OUT[b, 1]", ["b!0", "b!1"], True),
]


@BOTH
@pytest.mark.parametrize(("term", "trace", "expected"), TRACES)
def test_trace_possible_hand_cases(term: str, trace: list[str], expected: bool,
                                   timed: bool) -> None:
    r = explore(term, timed, PROGRAM)
    assert trace_possible(r.lts, trace) is expected
    assert analyse(r, trace=trace).trace_possible is expected


def test_timed_traces_count_every_tick() -> None:
    r = explore("DELAY[2] ; OUT[b, 1]", True, PROGRAM)
    g = r.lts
    assert trace_possible(g, ["tick", "tick", "b!1"], timed=True)
    assert not trace_possible(g, ["tick", "b!1"], timed=True)
    assert not trace_possible(g, ["b!1"], timed=True)
    assert trace_possible(g, ["b!1"], timed=False)  # untimed traces skip ticks
    assert analyse(r, trace=["tick", "b!1"], timed_trace=True).trace_possible is False
    assert analyse(r, trace=["tick", "tick", "b!1"], timed_trace=True).trace_possible is True


def test_unknown_label_is_not_possible() -> None:
    g = explore("OUT[b, 1]", False, PROGRAM).lts
    assert not trace_possible(g, ["c!1"])
    assert not trace_possible(g, ["b!2"])


def test_state_bound_on_a_finite_term() -> None:
    # IN[a]<v> : OUT[b, v] has 18 states; breadth first, the first 5 are the IN states
    # and the two OUTs (no ok state yet), so nothing is settled
    r = explore("IN[a]<v> : OUT[b, v]", False, PROGRAM, max_states=5)
    a = analyse(r)
    assert not r.complete and r.reason is not None and "state bound" in r.reason
    assert (a.can_succeed, a.can_abort, a.can_get_stuck, a.must_terminate) == (
        None, None, None, None)
    assert analyse(r, trace=["a?1", "b!1"]).trace_possible is None
    # with a few more states an ok state is found: "can succeed" is settled
    r = explore("IN[a]<v> : OUT[b, v]", False, PROGRAM, max_states=12)
    a = analyse(r)
    assert not r.complete and a.can_succeed is True and a.must_terminate is None
    assert analyse(r, trace=["a?1", "b!1"]).trace_possible is True


def test_parse_trace() -> None:
    assert parse_trace("a?1, b!0") == ["a?1", "b!0"]
    assert parse_trace(" a?1 ; b ! 0 ,") == ["a?1", "b!0"]
    assert parse_trace("") == []
    with pytest.raises(RSError):
        parse_trace("a?1, tau")


# ================================================== property: brute force agrees

LEAVES = ["NULL", "ABORT", "INF", "RAN", "DELAY[1]", "DELAY[2]", "OUT[q, 0]", "OUT[q, 1]"]


@st.composite
def plans(draw: st.DrawFn, budget: int = 6, env: frozenset[str] = frozenset()
          ) -> tuple[str, frozenset[str]]:
    """Closed terms over NULL ABORT INF RAN DELAY[1..2] IN[p]<v> OUT[q, e], combined by
    ; : ## # :; and small networks/assemblages; p is only ever an input and q only an
    output.  Returns the text and the names the term binds."""
    if budget <= 1 or draw(st.integers(0, 5)) == 0:
        kind = draw(st.sampled_from([*LEAVES, "IN", "IN", "OUTV"]))
        if kind == "IN":
            var = draw(st.sampled_from(["v", "w"]))
            return f"IN[p]<{var}>", frozenset({var})
        if kind == "OUTV":
            if not env:
                return "OUT[q, 1]", frozenset()
            return f"OUT[q, {draw(st.sampled_from(sorted(env)))}]", frozenset()
        return kind, frozenset()
    op = draw(st.sampled_from([";", ":", "##", "#", ":", "net", "asm", ":;"]))
    split = draw(st.integers(1, budget - 1))
    if op == ":;":  # a guarded recurrence: the left side waits for input
        right, bound = draw(plans(budget - 1, env | {"u"}))
        return f"(IN[p]<u> :; ({right}))", bound | {"u"}
    left, lb = draw(plans(split, env))
    right, rb = draw(plans(budget - split, env | lb if op == ":" else env))
    if op == "net":
        return f"({left}, {right})", lb | rb
    if op == "asm":
        return f"[{left}, {right}]", lb | rb
    return f"({left}) {op} ({right})", lb | rb


def observable(labels: tuple[str, ...], timed: bool) -> tuple[str, ...]:
    hidden = {TAU} if timed else {TAU, TICK}
    return tuple(x for x in labels if x not in hidden)


class Brute:
    """Path enumeration over an explicit LTS, with a budget (``exhausted`` when hit)."""

    def __init__(self, g: LTS, depth: int, budget: int = 20_000) -> None:
        self.g = g
        self.succ: list[list[tuple[str, int]]] = [[] for _ in range(g.num_states)]
        for s, lab, t in g.transitions():
            self.succ[s].append((lab, t))
        self.exhausted = False
        self.budget = budget
        # 1. simple paths (no state twice), tick self-loops left out: reachability,
        #    shortest distances, cycles among running states
        self.reached: dict[int, int] = {}  # state -> shortest path length found
        self.cycle = False
        self._simple([g.initial])
        # 2. all paths up to ``depth`` (tick self-loops included): observable traces
        self.depth = depth
        self.traces: dict[bool, set[tuple[str, ...]]] = {False: set(), True: set()}
        self._paths(g.initial, (), depth)

    def _spend(self) -> bool:
        self.budget -= 1
        if self.budget < 0:
            self.exhausted = True
        return not self.exhausted

    def _simple(self, path: list[int]) -> None:
        s = path[-1]
        if s not in self.reached or len(path) - 1 < self.reached[s]:
            self.reached[s] = len(path) - 1
        for lab, t in self.succ[s]:
            if lab == TICK and t == s:
                continue
            if not self._spend():
                return
            if t in path:
                loop = path[path.index(t):]
                if all(self.g.status[x] == RUNNING for x in loop):
                    self.cycle = True
                continue
            self._simple([*path, t])

    def _paths(self, s: int, labels: tuple[str, ...], left: int) -> None:
        for timed in (False, True):
            self.traces[timed].add(observable(labels, timed))
        if left == 0:
            return
        for lab, t in self.succ[s]:
            if not self._spend():
                return
            self._paths(t, (*labels, lab), left - 1)

    def longest_simple_is_exhaustive(self) -> bool:
        """Whether the depth covered every path of the LTS without tick self-loops
        (then every untimed observable trace has been seen)."""
        if self.cycle or self.exhausted:
            return False
        # acyclic apart from tick self-loops (and loops through ended states, which
        # only read outputs and cannot repeat): the longest path is a simple one
        longest = self._longest(self.g.initial, frozenset())
        return longest <= self.depth

    def _longest(self, s: int, on: frozenset[int]) -> int:
        best = 0
        for lab, t in self.succ[s]:
            if (lab == TICK and t == s) or t in on:
                continue
            best = max(best, 1 + self._longest(t, on | {s}))
        return best


def bfs_depth(g: LTS) -> int:
    dist = {g.initial: 0}
    queue = deque([g.initial])
    succ = g.successors()
    while queue:
        s = queue.popleft()
        for _, t in succ[s]:
            if t not in dist:
                dist[t] = dist[s] + 1
                queue.append(t)
    return max(dist.values())


@settings(max_examples=70, deadline=None)
@given(plans(), st.booleans())
def test_analysis_agrees_with_brute_force(plan: tuple[str, frozenset[str]], timed: bool) -> None:
    text, _ = plan
    program = "port p, q"
    assume(check_program(parse_program(f"{program}\nT = {text}\n")).ok)
    try:
        r = explore(text, timed, program, max_states=300)
    except RSRuntimeError:  # a zero-time loop, reported as such (design 4)
        assume(False)
        raise
    assume(r.complete)
    g = r.lts
    note(f"{text} timed={timed} states={g.num_states}")
    brute = Brute(g, depth=8)
    assume(not brute.exhausted)
    a = analyse(r)
    # every reachable state is found by simple paths, so these are conclusive
    assert set(brute.reached) == set(range(g.num_states))
    assert bfs_depth(g) == max(brute.reached.values())
    statuses = {int(g.status[s]) for s in brute.reached}
    assert a.can_succeed is (OK in statuses)
    assert a.can_abort is (ABORT in statuses)
    stuck_at = [s for s in brute.reached if stuck(g, s)]
    # quiet states are stuck or idle, never both (split_quiet is tested on its own)
    assert sorted(a.stuck + a.idle) == sorted(stuck_at) and not set(a.stuck) & set(a.idle)
    assert a.can_get_stuck is bool(a.stuck) and a.can_idle is bool(a.idle)
    assert a.must_terminate is (not stuck_at and not brute.cycle)
    for found, way in ((a.stuck, a.stuck_trace), (a.idle, a.idle_trace)):
        if found:
            assert way is not None
            assert len(way) == min(brute.reached[s] for s in found)
            assert any(s in found for s in reachable_by(g, way))
        else:
            assert way is None
    # traces: every enumerated observable trace is possible (timed and untimed)
    for timed_trace in (False, True):
        for w in brute.traces[timed_trace]:
            assert trace_possible(g, list(w), timed=timed_trace), w
    # and when the enumeration covered every path, nothing else is (untimed traces)
    if brute.longest_simple_is_exhaustive():
        alphabet = sorted({lab for lab in g.labels if lab not in (TAU, TICK)})
        seen = brute.traces[False]
        for k in (1, 2, 3):
            for w in product(alphabet, repeat=k):
                assert trace_possible(g, list(w)) is (w in seen), w


def test_brute_force_helper_sees_cycles_and_stuck_states() -> None:
    # the checker of the property must itself be able to fail: a two-state cycle, a
    # stuck state and a tick self-loop
    g = LTS.from_edges(4, [(0, "a", 1), (1, "b", 0), (0, "c", 2), (2, TICK, 2),
                           (0, "d", 3)], status=[RUNNING, RUNNING, RUNNING, OK])
    brute = Brute(g, depth=4)
    assert brute.cycle and not brute.exhausted
    assert stuck(g, 2) and not stuck(g, 0) and not stuck(g, 3)
    assert ("a", "b", "a") in brute.traces[False] and ("c",) in brute.traces[False]
    assert ("c", TICK, TICK) in brute.traces[True]
    assert not brute.longest_simple_is_exhaustive()
    acyclic = LTS.from_edges(3, [(0, "a", 1), (1, TAU, 2)], status=[RUNNING, RUNNING, OK])
    brute = Brute(acyclic, depth=4)
    assert not brute.cycle and brute.longest_simple_is_exhaustive()
    assert brute.traces[False] == {(), ("a",)}
