"""Explore a term's LTS on the fly (docs/semantics.md), within explicit bounds.

A state of the LTS is ``(process state, external slots)``.  Its transitions are the
process's steps (``tau``, visible transfers ``c.v``), the environment's moves (``p?v``
writes an empty external input slot, ``q!v`` reads a full external output slot) and, in
timed mode, ``tick`` when no urgent internal step is enabled (maximal progress).  Ended
states (ok or abort) have no transitions but the environment's reads of what is left
in their output slots.

:func:`successors` gives that LTS on the fly: the initial state and a function from a
state to its moves.  :func:`explore` (breadth-first, the whole LTS) and the property
checker of ``robotschemas.verify`` both use it.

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
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .._limits import deep_recursion
from ..errors import RSRuntimeError, Span
from ..expressions import Value, format_value
from ..syntax.model import Model
from .compile import Compiler
from .core import ENDED, LAZY, TAU, Ctx, Node, State
from .lts import ABORT, LTS, OK, RUNNING, TICK
from .sequential import ZeroTimeLoop

__all__ = ["CREATING", "DEEP", "Exploration", "Successors", "Unexpandable", "describe_root",
           "explore", "root_status", "successors"]

RootState = tuple[State, tuple[Value | None, ...]]
Move = tuple[str, RootState]
DEEP = "a state is nested too deeply to expand (an unbounded recursion)"


class _Creating:
    def __repr__(self) -> str:
        return "CREATING"


#: marks the pseudo-state of a process created in one of several ways
CREATING = _Creating()
Progress = Callable[[int, int, int], None]  # states, transitions, frontier


class Unexpandable(Exception):  # a signal between two drivers, not an error
    """A state that a bound keeps from being expanded (``reason`` says which)."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


@dataclass(frozen=True)
class Successors:
    """The LTS of one compiled term, on the fly.

    ``moves(state)`` lists ``(label, target)`` for every transition of ``state``; it
    raises :class:`Unexpandable` when a bound (live instances, nesting) keeps the
    state from being expanded, and :class:`~robotschemas.errors.RSRuntimeError` for a
    zero-time loop.  ``ctx.problems`` collects the run-time errors met so far.
    """

    initial: RootState
    moves: Callable[[RootState], list[Move]]
    ports: tuple[str, ...]
    ctx: Ctx


def successors(node: Node, model: Model, *, timed: bool = True,
               max_live: int | None = 1_000, compiler: Compiler | None = None) -> Successors:
    """The initial state of ``node``'s LTS and its successor function (module doc)."""
    ctx = Ctx(timed=timed)
    uses_exists = bool(compiler and compiler.uses_exists)
    ins, outs = node.ins, node.outs
    ports = ins + outs
    nin = len(ins)
    nports = len(ports)
    domains = [tuple(model.domain(p)) for p in ins]
    env = dict(compiler.base_env) if compiler else dict(model.enum_constants)
    try:
        firsts = node.start(env, ctx)
    except ZeroTimeLoop as e:
        raise RSRuntimeError(e.message) from None
    empty: tuple[Value | None, ...] = (None,) * nports
    # several ways to be created: a pseudo-state "being created" leads to each by tau
    root: RootState = (firsts[0], empty) if len(firsts) == 1 else ((CREATING, tuple(
        firsts)), empty)
    writes = [list(zip(dom, [f"{p}?{format_value(v)}" for v in dom], strict=True))
              for p, dom in zip(ins, domains, strict=True)]
    port_index = {p: i for i, p in enumerate(ports)}
    read_labels: dict[tuple[int, Value], str] = {}

    def read_label(j: int, v: Value) -> str:
        text = read_labels.get((j, v))
        if text is None:
            text = read_labels[(j, v)] = f"{ports[j]}!{format_value(v)}"
        return text

    check_live = max_live is not None and (compiler is None or compiler.may_grow)
    live_limit = max_live if max_live is not None else 0

    def moves(rs: RootState) -> list[Move]:
        ts, slots = rs
        head = ts[0]
        out: list[Move] = []
        push = out.append
        if head is CREATING:
            for f in ts[1]:
                push((TAU, (f, slots)))
            return out
        ticks: list[State] | tuple[()] = ()
        # an ended process takes no step, but what it wrote can still be read (below)
        if head is not ENDED:
            if check_live and head.live(ts) > live_limit:
                raise Unexpandable(f"the live-instance bound ({max_live} instances) was "
                                   "reached")
            view = {p: v for p, v in zip(ports, slots, strict=True) if v is not None}
            if uses_exists:
                alive: set[str] = set()
                head.alive_schemas(ts, alive)
                ctx.alive = [frozenset(alive)]
            try:
                steps = head.steps(ts, view, ctx)
                urgent = False
                for st in steps:
                    if st[3] != LAZY:
                        urgent = True
                        break
                ticks = head.tick(ts, ctx) if timed and not urgent else ()
            except ZeroTimeLoop as e:
                raise RSRuntimeError(e.message) from None
            except RecursionError:
                raise Unexpandable(DEEP) from None
            for label, ns, eff, _ in steps:
                if eff:
                    ls = list(slots)
                    for p, v in eff:
                        ls[port_index[p]] = v
                    push((label, (ns, tuple(ls))))
                else:
                    push((label, (ns, slots)))
            for i in range(nin):
                if slots[i] is None:
                    for v, text in writes[i]:
                        ls = list(slots)
                        ls[i] = v
                        push((text, (ts, tuple(ls))))
        for j in range(nin, nports):
            v = slots[j]
            if v is not None:
                ls = list(slots)
                ls[j] = None
                push((read_label(j, v), (ts, tuple(ls))))
        for ns in ticks:
            push((TICK, (ns, slots)))
        return out

    return Successors(root, moves, ports, ctx)


@dataclass
class Exploration:
    """The outcome of an exploration: the LTS and how far it got."""

    lts: LTS
    complete: bool
    reason: str | None
    problems: list[tuple[str, Span]] = field(default_factory=list)
    states: list[RootState] = field(default_factory=list)
    ports: tuple[str, ...] = ()
    seconds: float = 0.0
    frontier: set[int] = field(default_factory=set)

    def describe(self, state: int) -> str:
        """A readable description of LTS state ``state``."""
        return describe_root(self.states[state], self.ports)


def describe_root(rs: RootState, ports: tuple[str, ...]) -> str:
    """A readable description of an LTS state: the process, then the full slots."""
    ts, slots = rs
    if ts[0] is ENDED:
        text = "ok" if ts[1] == OK else "abort"
    elif ts[0] is CREATING:
        text = "(being created)"
    else:
        text = ts[0].describe(ts)
    full = [f"{p}={format_value(v)}" for p, v in zip(ports, slots, strict=True)
            if v is not None]
    return text + (f" | {' '.join(full)}" if full else "")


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
) -> Exploration:
    """Breadth-first exploration of the LTS of ``node`` (compiled from ``model``)."""
    with deep_recursion():
        return _explore(node, model, timed, max_states, max_live, max_transitions, progress,
                        compiler)


def _explore(node: Node, model: Model, timed: bool, max_states: int, max_live: int | None,
             max_transitions: int | None, progress: Progress | None,
             compiler: Compiler | None) -> Exploration:
    if max_states < 1:
        raise ValueError("max_states must be at least 1")
    began = time.perf_counter()
    space = successors(node, model, timed=timed, max_live=max_live, compiler=compiler)
    moves_of = space.moves
    root = space.initial
    index: dict[RootState, int] = {root: 0}
    states: list[RootState] = [root]
    status: list[int] = [root_status(root)]
    labels: dict[str, int] = {}
    src: list[int] = []
    lab: list[int] = []
    dst: list[int] = []
    queue = deque([0])
    frontier: set[int] = set()  # states not expanded because a bound was reached
    complete = True
    reason: str | None = None
    count = 0
    index_get, labels_get = index.get, labels.get
    src_append, lab_append, dst_append = src.append, lab.append, dst.append
    states_append, status_append, queue_append = states.append, status.append, queue.append

    def bfs() -> None:
        nonlocal complete, reason, count
        while queue:
            s = queue.popleft()
            try:
                moves = moves_of(states[s])
            except Unexpandable as e:
                complete = False
                reason = e.reason
                frontier.add(s)
                continue
            for label, target in moves:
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
                    status_append(root_status(target))
                    queue_append(t)
                a = labels_get(label)
                if a is None:
                    a = labels[label] = len(labels)
                src_append(s)
                lab_append(a)
                dst_append(t)
            count += 1
            if max_transitions is not None and len(src) > max_transitions:
                # a tick with n RANs running has 2**n successors: few states, but
                # more transitions than memory holds
                complete = False
                reason = f"the transition bound ({max_transitions} transitions) was reached"
                return
            if progress is not None and count % 5000 == 0:
                progress(len(states), len(src), len(queue))
    gc_was_on = gc.isenabled()
    gc.disable()  # states are acyclic tuples: collecting them is wasted work
    try:
        while True:
            try:
                bfs()
                break
            except RecursionError:  # hashing a very deeply nested state
                complete = False
                reason = DEEP
    finally:
        if gc_was_on:
            gc.enable()
    frontier.update(queue)
    names = tuple(sorted(labels, key=labels.__getitem__))
    lts = LTS(
        labels=names,
        initial=0,
        status=np.asarray(status, dtype=np.int8),
        src=np.asarray(src, dtype=np.int64),
        lab=np.asarray(lab, dtype=np.int64),
        dst=np.asarray(dst, dtype=np.int64),
        complete=complete,
    )
    problems = list(space.ctx.problems.items())
    return Exploration(lts, complete, reason, problems, states, space.ports,
                       time.perf_counter() - began, frontier)


def root_status(rs: RootState) -> int:
    """RUNNING, OK or ABORT: the status of an LTS state."""
    ts = rs[0]
    if ts[0] is ENDED:
        return OK if ts[1] == OK else ABORT
    return RUNNING
