"""The LTS of a port automaton: its reachable full states and their moves
(docs/semantics.md section 1).

The same conventions as the on-the-fly explorer (``semantics.explore``): delta's steps
carry their own labels, the environment's R and W moves are ``p?v`` and ``q!v``, ``tick``
is possible in timed mode when no urgent step is enabled, an end state only lets the
environment read what is left in output slots, and several initial states hang below a
pseudo-state "being created" by ``tau``.

Examples
--------
>>> from .build import primitive
>>> lts = pa_to_lts(primitive("IN", port="a", result="v", domains={"a": (0, 1)}),
...                 timed=False)
>>> lts.num_states, sorted(lts.labels)
(5, ['a?0', 'a?1', 'tau'])
"""

from __future__ import annotations

from collections import deque
from collections.abc import Hashable

import numpy as np

from ..errors import RSLimitError
from ..expressions import format_value
from ..semantics.lts import ABORT, LTS, OK, RUNNING, TAU, TICK
from .pa import FullState, PortAutomaton, enabled, env_reads, env_writes, fire, initial_full_states

__all__ = ["pa_to_lts"]

_CREATING = ("<creating>",)


def pa_to_lts(pa: PortAutomaton, timed: bool = True, max_states: int = 500_000) -> LTS:
    """Explore the full states of ``pa`` reachable from its initial states."""
    firsts = initial_full_states(pa)
    root: Hashable = firsts[0] if len(firsts) == 1 else _CREATING
    index: dict[Hashable, int] = {root: 0}
    order: list[Hashable] = [root]
    status: list[int] = []
    labels: dict[str, int] = {}
    src: list[int] = []
    lab: list[int] = []
    dst: list[int] = []

    def status_of(node: Hashable) -> int:
        if node is _CREATING:
            return RUNNING
        q = node[1]  # type: ignore[index]
        return OK if q in pa.ok else (ABORT if q in pa.abort else RUNNING)

    status.append(status_of(root))
    queue = deque([0])

    def add(s: int, label: str, target: Hashable) -> None:
        t = index.get(target)
        if t is None:
            if len(order) >= max_states:
                raise RSLimitError(f"more than {max_states} full states")
            t = index[target] = len(order)
            order.append(target)
            status.append(status_of(target))
            queue.append(t)
        a = labels.setdefault(label, len(labels))
        src.append(s)
        lab.append(a)
        dst.append(t)

    while queue:
        s = queue.popleft()
        node = order[s]
        if node is _CREATING:
            for f in firsts:
                add(s, TAU, f)
            continue
        fs: FullState = node  # type: ignore[assignment]
        q = fs[1]
        for (p, v), nxt in env_writes(pa, fs):
            add(s, f"{p}!{format_value(v)}", nxt)
        if q in pa.final:
            continue
        urgent = False
        for t in enabled(pa, fs):
            urgent = urgent or t.urgent
            add(s, t.label, fire(pa, fs, t))
        for (p, v), nxt in env_reads(pa, fs):
            add(s, f"{p}?{format_value(v)}", nxt)
        if timed and not urgent:
            for q2 in pa.tick_map.get(q, [q]):
                add(s, TICK, (fs[0], q2, fs[2]))
    return LTS(
        labels=tuple(sorted(labels, key=labels.__getitem__)),
        initial=0,
        status=np.asarray(status, dtype=np.int8),
        src=np.asarray(src, dtype=np.int64),
        lab=np.asarray(lab, dtype=np.int64),
        dst=np.asarray(dst, dtype=np.int64),
    )
