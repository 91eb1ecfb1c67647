"""Questions a plan's author asks of its LTS: can it succeed, abort, get stuck; must it
terminate; is a given observable trace possible.

Definitions (docs/design.md explains the choices):

* a *stuck* state is running and has no transition other than ``tick`` self-loops;
* *must terminate*: no stuck state is reachable and, ignoring ``tick`` self-loops (time
  passing while a process waits), the running states form no cycle;
* an observable trace skips ``tau``; ``tick`` is skipped too unless ``timed`` is set, and
  then every tick must be written.

Answers found from an incomplete exploration are kept where they are conclusive (a
reachable ok state shows that the plan *can* succeed) and are ``None`` (inconclusive)
where the unexplored part could change them.

Examples
--------
>>> from robotschemas.loader import explore_term
>>> a = analyse(explore_term("port p, q", "IN[p]<v> : OUT[q, v] ; INF", timed=False))
>>> a.can_succeed, a.can_get_stuck, a.must_terminate, a.stuck_trace
(False, True, False, ['p?0', 'tau', 'tau', 'p?0', 'q!0'])
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import RSError
from .explore import Exploration
from .lts import ABORT, LTS, OK, RUNNING, TAU, TICK

__all__ = ["Analysis", "analyse", "parse_trace", "shortest_paths", "stuck_states",
           "trace_possible"]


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

    def to_json(self) -> dict[str, object]:
        return {
            "can_succeed": self.can_succeed,
            "can_abort": self.can_abort,
            "can_get_stuck": self.can_get_stuck,
            "must_terminate": self.must_terminate,
            "stuck_trace": self.stuck_trace,
            "trace_possible": self.trace_possible,
            "complete": self.complete,
            "states": self.states,
            "transitions": self.transitions,
            "stuck_states": len(self.stuck),
        }


def stuck_states(lts: LTS, frontier: set[int] | frozenset[int] = frozenset()) -> list[int]:
    """Running states whose only transitions are tick self-loops (or none at all)."""
    n = lts.num_states
    busy = np.zeros(n, dtype=bool)
    tick = lts.label_id(TICK)
    real = ~((lts.lab == tick) & (lts.src == lts.dst)) if tick >= 0 else np.ones(
        lts.num_transitions, dtype=bool)
    busy[lts.src[real]] = True
    out = [int(s) for s in np.nonzero(~busy & (lts.status == RUNNING))[0]]
    return [s for s in out if s not in frontier]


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
    stuck = stuck_states(lts, exp.frontier)
    parent, via = shortest_paths(lts)
    target = min(stuck, key=lambda s: _depth(parent, s)) if stuck else None
    stuck_trace = _path(lts, parent, via, target) if target is not None else None
    has_ok = bool(np.any(lts.status == OK))
    has_abort = bool(np.any(lts.status == ABORT))
    can_succeed = True if has_ok else (False if complete else None)
    can_abort = True if has_abort else (False if complete else None)
    can_get_stuck = True if stuck else (False if complete else None)
    if stuck:
        must: bool | None = False
    elif not complete:
        must = None
    else:
        must = not _has_cycle(lts)
    result = Analysis(lts.num_states, lts.num_transitions, complete, can_succeed, can_abort,
                      can_get_stuck, must, stuck, stuck_trace, reason=exp.reason,
                      stuck_state=target)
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
