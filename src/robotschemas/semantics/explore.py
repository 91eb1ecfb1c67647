"""Explore a term's LTS on the fly (docs/semantics.md), within explicit bounds.

A state of the LTS is ``(process state, external slots)``; its transitions are those
of :mod:`.successors` (the process's steps, the environment's moves, ``tick``).

:func:`successors` (in :mod:`.successors`) gives that LTS on the fly: the initial state
and a function from a state to its moves.  :func:`explore` (breadth-first, the whole
LTS) and the property checker of ``robotschemas.verify`` both use it; :func:`explore`
stores each state as one integer (:mod:`.packed`), which is faster and smaller and gives
the same LTS, state numbers included.

Bounds: ``max_states`` caps the number of states and ``max_live`` the number of live
schema instances in one state; reaching either makes the result *incomplete*, and every
answer computed from it inconclusive (never a result).

Examples
--------
>>> from robotschemas.loader import explore_term
>>> r = explore_term("port a, b", "IN[a]<v> : OUT[b, v]", timed=False)
>>> r.lts.num_states, sorted(r.lts.labels)
(18, ['a?0', 'a?1', 'b!0', 'b!1', 'tau'])
"""

from __future__ import annotations

import gc
import time
from array import array
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TypeVar, overload

import numpy as np

from .._limits import deep_recursion
from ..errors import Span
from ..syntax.model import Model
from .compile import Compiler
from .core import Node
from .lts import LTS
from .packed import Overflow, packed_space
from .successors import (
    CREATING,
    DEEP,
    Move,
    RootState,
    Successors,
    Unexpandable,
    describe_root,
    root_status,
    successors,
)

__all__ = ["CREATING", "DEEP", "Exploration", "Move", "PackedStates", "RootState", "Successors",
           "Unexpandable",
           "describe_root", "explore", "root_status", "successors"]

Progress = Callable[[int, int, int], None]  # states, transitions, frontier
K = TypeVar("K")


@dataclass
class Exploration:
    """The outcome of an exploration: the LTS and how far it got."""

    lts: LTS
    complete: bool
    reason: str | None
    problems: list[tuple[str, Span]] = field(default_factory=list)
    states: Sequence[RootState] = field(default_factory=list)
    ports: tuple[str, ...] = ()
    seconds: float = 0.0
    frontier: set[int] = field(default_factory=set)
    #: stopped by Ctrl-C (``interruptible``): what was explored so far, incomplete
    interrupted: bool = False

    def describe(self, state: int) -> str:
        """A readable description of LTS state ``state``."""
        return describe_root(self.states[state], self.ports)


def explore(
    node: Node,
    model: Model,
    *,
    timed: bool = True,
    max_states: int = 200_000,
    max_live: int | None = 1_000,
    max_transitions: int | None = 20_000_000,
    progress: Progress | None = None,
    compiler: Compiler | None = None,
    timeout: float | None = None,
    interruptible: bool = False,
    packed: bool = True,
) -> Exploration:
    """Breadth-first exploration of the LTS of ``node`` (compiled from ``model``).

    ``packed`` (the default) stores every state as one integer
    (:mod:`~robotschemas.semantics.packed`); ``False`` stores the states of
    :func:`successors` as they are (the reference the packed path is tested against).
    Either way the LTS is the same, state numbers included.  ``timeout`` (seconds) is
    one more bound; with ``interruptible``, Ctrl-C (KeyboardInterrupt) stops the
    exploration like a bound (``interrupted`` is set) instead of propagating.
    """
    with deep_recursion():
        return _explore(node, model, timed, max_states, max_live, max_transitions, progress,
                        compiler, packed, timeout, interruptible)


def _explore(node: Node, model: Model, timed: bool, max_states: int, max_live: int | None,
             max_transitions: int | None, progress: Progress | None,
             compiler: Compiler | None, packed: bool, timeout: float | None = None,
             interruptible: bool = False) -> Exploration:
    if max_states < 1:
        raise ValueError("max_states must be at least 1")
    began = time.perf_counter()
    space = successors(node, model, timed=timed, max_live=max_live, compiler=compiler)
    deadline = None if timeout is None else began + timeout
    bounds = (max_states, max_transitions, progress, deadline, timeout, interruptible)
    if packed:
        try:
            ps = packed_space(space, timed)
            found, keys = _bfs(ps.initial, ps.moves, ps.status, ps.labels, *bounds)
            states: Sequence[RootState] = PackedStates(keys, ps.decode)
        except Overflow:  # more distinct values than the fields hold: start again
            space = successors(node, model, timed=timed, max_live=max_live,
                               compiler=compiler)
            packed = False
    if not packed:
        labels: list[str] = []
        found, states = _bfs(space.initial, _numbered(space.moves, labels), root_status,
                             labels, *bounds)
    lts, complete, reason, frontier, interrupted = found
    problems = list(space.ctx.problems.items())
    return Exploration(lts, complete, reason, problems, states, space.ports,
                       time.perf_counter() - began, frontier, interrupted)


def _numbered(moves: Callable[[RootState], list[Move]], labels: list[str]
              ) -> Callable[[RootState], list[tuple[int, RootState]]]:
    """``moves`` with label numbers (into ``labels``, which grows) for label texts."""
    number: dict[str, int] = {}

    def numbered(rs: RootState) -> list[tuple[int, RootState]]:
        out = []
        for text, target in moves(rs):
            a = number.get(text)
            if a is None:
                a = number[text] = len(labels)
                labels.append(text)
            out.append((a, target))
        return out

    return numbered


#: the LTS, complete, reason, frontier, interrupted
Found = tuple[LTS, bool, str | None, set[int], bool]


def _bfs(root: K, moves_of: Callable[[K], list[tuple[int, K]]],
         status_of: Callable[[K], int], labels: list[str], max_states: int,
         max_transitions: int | None, progress: Progress | None,
         deadline: float | None = None, timeout: float | None = None,
         interruptible: bool = False) -> tuple[Found, list[K]]:
    """Breadth-first search from ``root``: states are numbered in the order they are
    found, so the queue is the list of states from the one being expanded on."""
    index: dict[K, int] = {root: 0}
    states: list[K] = [root]
    status = array("b", [status_of(root)])
    src, lab, dst = array("q"), array("q"), array("q")
    frontier: set[int] = set()  # states not expanded because a bound was reached
    complete = True
    interrupted = False
    reason: str | None = None
    s = 0
    index_get = index.get
    src_append, lab_append, dst_append = src.append, lab.append, dst.append
    states_append, status_append = states.append, status.append

    def search() -> None:
        nonlocal complete, reason, s
        while s < len(states):
            try:
                moves = moves_of(states[s])
            except Unexpandable as e:
                complete = False
                reason = e.reason
                frontier.add(s)
                s += 1
                continue
            for a, target in moves:
                t = index_get(target)
                if t is None:
                    if len(states) >= max_states:
                        complete = False
                        reason = f"the state bound ({max_states} states) was reached"
                        frontier.add(s)
                        continue
                    t = len(states)
                    index[target] = t
                    states_append(target)
                    status_append(status_of(target))
                src_append(s)
                lab_append(a)
                dst_append(t)
            s += 1
            if max_transitions is not None and len(src) > max_transitions:
                # a tick with n RANs running has 2**n successors: few states, but
                # more transitions than memory holds
                complete = False
                reason = f"the transition bound ({max_transitions} transitions) was reached"
                return
            if progress is not None and s % 5000 == 0:
                progress(len(states), len(src), len(states) - s)
            if deadline is not None and time.perf_counter() > deadline:
                complete = False
                reason = f"the time bound ({timeout:g} s) was reached"
                return
    gc_was_on = gc.isenabled()
    gc.disable()  # states are acyclic: collecting them is wasted work
    try:
        while True:
            try:
                search()
                break
            except RecursionError:  # hashing a very deeply nested state
                complete = False
                reason = DEEP
                frontier.add(s)
                s += 1
            except KeyboardInterrupt:
                if not interruptible:
                    raise
                complete, interrupted = False, True
                reason = "interrupted (Ctrl-C)"
                # a state or transition cut short: keep what is whole; state s (its
                # moves may be in part only) and all after it count as unexpanded
                del states[len(status):]
                n = min(len(src), len(lab), len(dst))
                del src[n:], lab[n:], dst[n:]
                break
    finally:
        if gc_was_on:
            gc.enable()
    frontier.update(range(s, len(states)))
    index.clear()  # before the arrays are copied: a lower peak
    names, numbers = _first_use(labels, np.frombuffer(lab, dtype=np.int64))
    lts = LTS(
        labels=names,
        initial=0,
        status=np.frombuffer(status, dtype=np.int8),  # no copy: the arrays are theirs
        src=np.frombuffer(src, dtype=np.int64),
        lab=numbers,
        dst=np.frombuffer(dst, dtype=np.int64),
        complete=complete,
    )
    return (lts, complete, reason, frontier, interrupted), states


def _first_use(labels: list[str], lab: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
    """The labels that occur, numbered in the order of their first transition (a label
    may have been numbered before it occurs, or never occur)."""
    if not len(lab):
        return (), lab.copy()
    used, first = np.unique(lab, return_index=True)
    order = used[np.argsort(first)]
    renumber = np.zeros(len(labels), dtype=np.int64)
    renumber[order] = np.arange(len(order))
    return tuple(labels[i] for i in order), renumber[lab]


class PackedStates(Sequence[RootState]):
    """The states of a packed exploration, unpacked when read."""

    def __init__(self, keys: list[int], decode: Callable[[int], RootState]) -> None:
        self._keys = keys
        self._decode = decode

    def __len__(self) -> int:
        return len(self._keys)

    @overload
    def __getitem__(self, i: int) -> RootState: ...

    @overload
    def __getitem__(self, i: slice) -> list[RootState]: ...

    def __getitem__(self, i: int | slice) -> RootState | list[RootState]:
        if isinstance(i, slice):
            return [self._decode(k) for k in self._keys[i]]
        return self._decode(self._keys[i])
