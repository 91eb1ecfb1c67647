"""Questions a plan's author asks of its LTS: can it succeed, abort, get stuck; must it
terminate; is a given observable trace possible.

Definitions (docs/design.md explains the choices):

* a *quiet* state is running and has no transition other than ``tick`` self-loops:
  nothing will ever happen in it again but time passing.  It is *stuck* when some
  process in it waits for a port (an ``IN`` for a value, an ``OUT`` for room, an
  automaton for the ports of its transitions) or for an instance (``EXISTS``) that
  nothing will provide: a deadlock.  It is *idle* when every process in it waits for
  nothing but time (``INF``, a ``DELAY`` that restarts as itself): alive by design;
* *must terminate*: no quiet state (stuck or idle) is reachable and, ignoring ``tick``
  self-loops (time passing while a process waits), the running states form no cycle;
* an observable trace skips ``tau``; ``tick`` is skipped too unless ``timed`` is set, and
  then every tick must be written.

Answers found from an incomplete exploration are kept where they are conclusive (a
reachable ok state shows that the plan *can* succeed) and are ``None`` (inconclusive)
where the unexplored part could change them.

Examples
--------
>>> from robotschemas.loader import explore_term
>>> a = analyse(explore_term("port p, q", "IN[p]<v> : OUT[q, v] ; INF", timed=False))
>>> a.can_succeed, a.can_get_stuck, a.can_idle, a.must_terminate, a.idle_trace
(False, False, True, False, ['p?0', 'tau', 'tau', 'p?0', 'q!0'])
>>> a = analyse(explore_term("port c", "[OUT[c, 1] ; OUT[c, 2]]", timed=False))
>>> a.can_get_stuck, a.can_idle, a.stuck_trace
(True, False, ['tau'])
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import RSError
from .automaton_node import AutomatonNode
from .core import Node
from .explore import Exploration, RootState
from .leaves import ExistsNode, InNode, OutNode
from .lts import ABORT, LTS, OK, RUNNING, TAU, TICK

__all__ = ["Analysis", "analyse", "parse_trace", "shortest_paths", "split_quiet",
           "stuck_states", "trace_possible", "waits_for_more_than_time"]

#: processes that, in a quiet state, wait for something other than time
WAITERS = (InNode, OutNode, ExistsNode, AutomatonNode)


@dataclass
class Analysis:
    states: int
    transitions: int
    complete: bool
    can_succeed: bool | None
    can_abort: bool | None
    can_get_stuck: bool | None
    must_terminate: bool | None
    stuck: list[int]
    stuck_trace: list[str] | None
    trace_possible: bool | None = None
    reason: str | None = None
    stuck_state: int | None = None  # the stuck state that ``stuck_trace`` leads to
    #: quiet states in which nothing waits for more than time (see the module doc)
    idle: list[int] = field(default_factory=list)
    can_idle: bool | None = None
    idle_trace: list[str] | None = None
    idle_state: int | None = None

    def to_json(self) -> dict[str, object]:
        return {
            "can_succeed": self.can_succeed,
            "can_abort": self.can_abort,
            "can_get_stuck": self.can_get_stuck,
            "must_terminate": self.must_terminate,
            "stuck_trace": self.stuck_trace,
            "trace_possible": self.trace_possible,
            "complete": self.complete,
            "reason": self.reason,
            "states": self.states,
            "transitions": self.transitions,
            "stuck_states": len(self.stuck),
            "can_idle": self.can_idle,
            "idle_trace": self.idle_trace,
            "idle_states": len(self.idle),
        }


def stuck_states(lts: LTS, frontier: set[int] | frozenset[int] = frozenset()) -> list[int]:
    """The quiet states: running states whose only transitions are tick self-loops (or
    none at all); :func:`split_quiet` tells the stuck from the idle ones."""
    n = lts.num_states
    busy = np.zeros(n, dtype=bool)
    tick = lts.label_id(TICK)
    real = ~((lts.lab == tick) & (lts.src == lts.dst)) if tick >= 0 else np.ones(
        lts.num_transitions, dtype=bool)
    busy[lts.src[real]] = True
    out = [int(s) for s in np.nonzero(~busy & (lts.status == RUNNING))[0]]
    return [s for s in out if s not in frontier]


def waits_for_more_than_time(state: RootState) -> bool:
    """Whether some process of an explored ``state`` waits for a port or an instance
    (:data:`WAITERS`), rather than for time alone.

    >>> from robotschemas.loader import explore_term
    >>> e = explore_term("port c", "[INF, IN[c]<v>]", timed=True)  # c is hidden
    >>> [waits_for_more_than_time(s) for s in e.states]
    [True]
    >>> e = explore_term("port c", "INF", timed=True)
    >>> [waits_for_more_than_time(s) for s in e.states]
    [False]
    """
    todo: list[object] = [state[0]]
    while todo:
        x = todo.pop()
        if not isinstance(x, tuple) or not x:
            continue
        if isinstance(x[0], WAITERS):
            return True
        todo.extend(y for y in (x[1:] if isinstance(x[0], Node) else x)
                    if isinstance(y, tuple))
    return False


def split_quiet(exp: Exploration, quiet: list[int]) -> tuple[list[int], list[int]]:
    """``(stuck, idle)``: the quiet states of ``exp`` in which something waits for a
    port or an instance, and those in which everything waits for time alone (an
    exploration without its states, which cannot be told apart, counts them stuck)."""
    if len(exp.states) < exp.lts.num_states:
        return list(quiet), []
    stuck: list[int] = []
    idle: list[int] = []
    for s in quiet:
        (stuck if waits_for_more_than_time(exp.states[s]) else idle).append(s)
    return stuck, idle


def shortest_paths(lts: LTS) -> tuple[list[int], list[int]]:
    """BFS from the initial state: (parent state, label id) per state (-1 for none)."""
    n = lts.num_states
    parent = [-1] * n
    via = [-1] * n
    seen = [False] * n
    seen[lts.initial] = True
    succ = lts.successors()
    queue = deque([lts.initial])
    while queue:
        s = queue.popleft()
        for a, t in succ[s]:
            if not seen[t]:
                seen[t] = True
                parent[t] = s
                via[t] = a
                queue.append(t)
    return parent, via


def _path(lts: LTS, parent: list[int], via: list[int], target: int) -> list[str]:
    out: list[str] = []
    s = target
    while s != lts.initial and parent[s] >= 0:
        out.append(lts.labels[via[s]])
        s = parent[s]
    return out[::-1]


def _has_cycle(lts: LTS) -> bool:
    """A cycle among running states, ignoring tick self-loops (iterative DFS)."""
    n = lts.num_states
    tick = lts.label_id(TICK)
    succ: list[list[int]] = [[] for _ in range(n)]
    status = lts.status
    for s, a, t in zip(lts.src.tolist(), lts.lab.tolist(), lts.dst.tolist(), strict=True):
        if a == tick and s == t:
            continue
        if status[s] == RUNNING and status[t] == RUNNING:
            succ[s].append(t)
    color = [0] * n  # 0 new, 1 on stack, 2 done
    for root in range(n):
        if color[root]:
            continue
        stack = [(root, 0)]
        color[root] = 1
        while stack:
            s, i = stack[-1]
            if i < len(succ[s]):
                stack[-1] = (s, i + 1)
                t = succ[s][i]
                if color[t] == 1:
                    return True
                if color[t] == 0:
                    color[t] = 1
                    stack.append((t, 0))
            else:
                color[s] = 2
                stack.pop()
    return False


def parse_trace(text: str) -> list[str]:
    """``"a?1, b!0"`` -> ``["a?1", "b!0"]`` (labels as docs/semantics.md writes them)."""
    items = [t.strip() for t in text.replace(";", ",").split(",")]
    labels = [t.replace(" ", "") for t in items if t]
    for t in labels:
        if t == TAU:
            raise RSError("'tau' is not observable; leave it out of the trace")
    return labels


def trace_possible(lts: LTS, trace: Sequence[str], timed: bool = False) -> bool:
    """Whether the observable ``trace`` is a trace of ``lts`` (see the module doc)."""
    hidden = {TAU} if timed else {TAU, TICK}
    hidden_ids = {lts.label_id(h) for h in hidden} - {-1}
    succ = lts.successors()

    def closure(states: set[int]) -> set[int]:
        todo = list(states)
        seen = set(states)
        while todo:
            s = todo.pop()
            for a, t in succ[s]:
                if a in hidden_ids and t not in seen:
                    seen.add(t)
                    todo.append(t)
        return seen

    current = closure({lts.initial})
    for label in trace:
        a = lts.label_id(label)
        if a < 0:
            return False
        current = closure({t for s in current for b, t in succ[s] if b == a})
        if not current:
            return False
    return True


def analyse(exp: Exploration, trace: Sequence[str] | None = None,
            timed_trace: bool = False) -> Analysis:
    """Answer the questions of the module doc for an exploration."""
    lts = exp.lts
    complete = exp.complete
    stuck, idle = split_quiet(exp, stuck_states(lts, exp.frontier))
    parent, via = shortest_paths(lts)
    target = min(stuck, key=lambda s: _depth(parent, s)) if stuck else None
    stuck_trace = _path(lts, parent, via, target) if target is not None else None
    resting = min(idle, key=lambda s: _depth(parent, s)) if idle else None
    has_ok = bool(np.any(lts.status == OK))
    has_abort = bool(np.any(lts.status == ABORT))
    can_succeed = True if has_ok else (False if complete else None)
    can_abort = True if has_abort else (False if complete else None)
    # an exploration without its states (a compositional LTS: its states are classes)
    # cannot tell a stuck state from an idle one: both answers are then left open
    untold = bool(stuck) and len(exp.states) < lts.num_states
    can_get_stuck = None if untold else (True if stuck else (False if complete else None))
    if stuck or idle:
        must: bool | None = False
    elif not complete:
        must = None
    else:
        must = not _has_cycle(lts)
    result = Analysis(lts.num_states, lts.num_transitions, complete, can_succeed, can_abort,
                      can_get_stuck, must, stuck, stuck_trace, reason=exp.reason,
                      stuck_state=target, idle=idle,
                      can_idle=None if untold else (True if idle else (False if complete
                                                                       else None)),
                      idle_trace=_path(lts, parent, via, resting) if resting is not None
                      else None, idle_state=resting)
    if trace is not None:
        found = trace_possible(lts, trace, timed_trace)
        result.trace_possible = True if found else (False if complete else None)
    return result


def _depth(parent: list[int], s: int) -> int:
    d = 0
    while parent[s] >= 0:
        s = parent[s]
        d += 1
    return d
