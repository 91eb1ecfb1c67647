"""Zero-time cycles: reachable cycles of running states without ``tick``, among the
states a search expanded.  On such a run time stops (Zeno behaviour), so time bounds
hold on it vacuously; ``rs verify`` reports them beside the verdict.

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> from .space import explicit
>>> sp = explicit(LTS.from_edges(3, [(0, "a?1", 1), (1, "tau", 2), (2, "tau", 1)],
...                              status=[0, 0, 0]))
>>> for s in range(3):
...     _ = sp.moves(s)
>>> c = zero_time_cycle(sp, environment=False)
>>> [sp.labels[a] for _, a, _ in c.prefix], [sp.labels[a] for _, a, _ in c.cycle]
(['a?1'], ['tau', 'tau'])
"""

from __future__ import annotations

from collections import deque

from ..semantics.lts import RUNNING, TAU, TICK
from .search import Lasso, Step
from .space import Moves, Space

__all__ = ["zero_time_cycle"]


def zero_time_cycle(space: Space, environment: bool) -> Lasso | None:
    """A cycle of running states without ``tick`` (and, unless ``environment``, without
    the environment's ``p?v``/``q!v``), among the states expanded so far, with the
    shortest prefix to it; None when there is none."""
    expanded = space.expanded()
    labels = space.labels

    def counts(a: int) -> bool:
        text = labels[a]
        if text == TICK:
            return False
        return environment or text == TAU or ("?" not in text and "!" not in text)

    graph: dict[int, list[tuple[int, int]]] = {}
    for s, moves in expanded.items():
        if moves is None or space.statuses[s] != RUNNING:
            continue
        graph[s] = [(a, t) for a, t in moves if counts(a) and t in expanded
                    and space.statuses[t] == RUNNING]
    cycle = _find_cycle(graph)
    if cycle is None:
        return None
    start = cycle[0][0]
    return Lasso("lasso", _shortest(expanded, start), cycle)


def _find_cycle(graph: dict[int, list[tuple[int, int]]]) -> list[Step] | None:
    color: dict[int, int] = {}
    for root in sorted(graph):
        if root in color:
            continue
        stack: list[tuple[int, int, int]] = [(root, 0, -1)]  # state, next index, label in
        color[root] = 1
        pos = {root: 0}
        while stack:
            s, i, a_in = stack[-1]
            succ = graph.get(s, [])
            if i < len(succ):
                stack[-1] = (s, i + 1, a_in)
                a, t = succ[i]
                if color.get(t) == 1:
                    j = pos[t]
                    path = [f[0] for f in stack[j:]] + [t]
                    labs = [f[2] for f in stack[j + 1:]] + [a]
                    return [(path[m], labs[m], path[m + 1]) for m in range(len(labs))]
                if t not in color:
                    color[t] = 1
                    pos[t] = len(stack)
                    stack.append((t, 0, a))
                continue
            color[s] = 2
            del pos[s]
            stack.pop()
    return None


def _shortest(expanded: dict[int, Moves | None], target: int) -> list[Step]:
    parent: dict[int, tuple[int, int]] = {0: (-1, -1)}
    queue = deque([0])
    while queue:
        s = queue.popleft()
        if s == target:
            break
        for a, t in expanded.get(s) or ():
            if t not in parent:
                parent[t] = (s, a)
                queue.append(t)
    steps: list[Step] = []
    s = target
    while s in parent and parent[s][0] != -1:
        prev, a = parent[s]
        steps.append((prev, a, s))
        s = prev
    return steps[::-1]
