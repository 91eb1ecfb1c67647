"""The LTS of a compiled term on the fly: its initial state and successor function.

A state of the LTS is ``(process state, external slots)``.  Its transitions are the
process's steps (``tau``, visible transfers ``c.v``), the environment's moves (``p?v``
writes an empty external input slot, ``q!v`` reads a full external output slot) and, in
timed mode, ``tick`` when no urgent internal step is enabled (maximal progress).  Ended
states (ok or abort) have no transitions but the environment's reads of what is left
in their output slots.

:func:`successors` gives that LTS on the fly: the initial state and a function from a
state to its moves.  :func:`~robotschemas.semantics.explore.explore` (breadth-first,
the whole LTS, over the packed states of :mod:`~robotschemas.semantics.packed`) and
the property checker of ``robotschemas.verify`` both use it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..errors import RSRuntimeError
from ..expressions import Value, format_value
from ..syntax.model import Model
from .compile import Compiler
from .core import ENDED, LAZY, TAU, Ctx, Node, State
from .lts import ABORT, OK, RUNNING, TICK
from .sequential import ZeroTimeLoop

__all__ = ["CREATING", "DEEP", "Move", "RootState", "Successors", "Unexpandable",
           "describe_root", "root_status", "successors"]

RootState = tuple[State, tuple[Value | None, ...]]
Move = tuple[str, RootState]
DEEP = "a state is nested too deeply to expand (an unbounded recursion)"


class _Creating:
    def __repr__(self) -> str:
        return "CREATING"


#: marks the pseudo-state of a process created in one of several ways
CREATING = _Creating()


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
    #: the domains of the input ports (the first ``len(domains)`` of ``ports``)
    domains: tuple[tuple[Value, ...], ...] = ()
    #: whether every move of a part depends only on that part's state and ports (no
    #: EXISTS scope, no live-instance bound): :mod:`.packed` may then cache them
    local: bool = False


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

    return Successors(root, moves, ports, ctx, tuple(domains),
                      not uses_exists and not check_live)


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



def root_status(rs: RootState) -> int:
    """RUNNING, OK or ABORT: the status of an LTS state."""
    ts = rs[0]
    if ts[0] is ENDED:
        return OK if ts[1] == OK else ABORT
    return RUNNING
