"""Port automata as data (the paper's Definition 1) and their full-state steps
(Definitions 2 and 3).

A :class:`PortAutomaton` has input and output ports with value domains, states, initial
states, final states partitioned into ok and abort ends (Definition 5), and a transition
relation: each :class:`Transition` reads a reduced input tuple (the values it takes from
some input slots) and writes some free outputs.  Time is part of the automaton too:
``ticks`` lists the states a tick leads to (a state with no entry lets time pass
unchanged).

A *full state* is ``(x, q, y)``: the input slot contents, the state, the output slot
contents (``None`` for the paper's ``#``).  :func:`phi` is the full-state transition map
(Definition 2); :func:`env_reads` and :func:`env_writes` are the paper's R and W;
:func:`is_admissible` and :func:`is_behaviour` are Definition 3.

Examples
--------
>>> relay = PortAutomaton(
...     inputs=("a",), outputs=("b",), domains=(("a", (0, 1)), ("b", (0, 1))),
...     initial=("w",), ok=frozenset({"done"}), abort=frozenset(),
...     transitions=(Transition("w", ("got", 0), reads=(("a", 0),)),
...                  Transition("w", ("got", 1), reads=(("a", 1),)),
...                  Transition(("got", 0), "done", writes=(("b", 0),)),
...                  Transition(("got", 1), "done", writes=(("b", 1),))))
>>> [fs for _, fs in phi(relay, ((1,), "w", (None,)))]
[((None,), ('got', 1), (None,))]
>>> is_behaviour(relay, [("in", "a", 1), ("out", "b", 1)])
True
>>> is_behaviour(relay, [("in", "a", 1), ("out", "b", 0)])
False
"""

from __future__ import annotations

import itertools
from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

from ..expressions import Value

__all__ = [
    "Binds",
    "FullState",
    "PortAutomaton",
    "Transition",
    "env_reads",
    "env_writes",
    "initial_full_states",
    "is_admissible",
    "is_behaviour",
    "phi",
]

Slot = Value | None
FullState = tuple[tuple[Slot, ...], Hashable, tuple[Slot, ...]]
Binds = tuple[tuple[str, Value], ...]
Event = tuple[str, str, Value]  # ("in", port, value) or ("out", port, value)


@dataclass(frozen=True)
class Transition:
    """One element of delta: in ``source``, reading ``reads`` (port, value) from input
    slots and writing ``writes`` (port, value) into empty output slots, go to ``target``.

    ``label`` names the step in an LTS (``tau``, or ``c.v`` for a visible transfer inside a
    network); ``urgent`` steps block time (maximal progress), lazy ones do not.
    """

    source: Hashable
    target: Hashable
    reads: tuple[tuple[str, Value], ...] = ()
    writes: tuple[tuple[str, Value], ...] = ()
    label: str = "tau"
    urgent: bool = True


@dataclass(frozen=True, eq=False)
class PortAutomaton:
    """``P = (L, Q, X, Y, tau, tau-bar, delta)`` with ok/abort ends and time steps.

    Invariant: reads name inputs and writes name outputs; final states have no
    transitions and no ticks; ``bindings`` gives the values an end state carries (for
    the parameterization function of ``:||``, Definition 6).
    """

    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    domains: tuple[tuple[str, tuple[Value, ...]], ...]
    initial: tuple[Hashable, ...]
    ok: frozenset[Hashable]
    abort: frozenset[Hashable]
    transitions: tuple[Transition, ...]
    ticks: tuple[tuple[Hashable, Hashable], ...] = ()
    bindings: Mapping[Hashable, Binds] = field(default_factory=dict)
    name: str = ""

    @property
    def final(self) -> frozenset[Hashable]:
        return self.ok | self.abort

    @cached_property
    def states(self) -> tuple[Hashable, ...]:
        seen: dict[Hashable, None] = dict.fromkeys(self.initial)
        for t in self.transitions:
            seen.setdefault(t.source)
            seen.setdefault(t.target)
        for a, b in self.ticks:
            seen.setdefault(a)
            seen.setdefault(b)
        for q in (*self.ok, *self.abort):
            seen.setdefault(q)
        return tuple(seen)

    @cached_property
    def outgoing(self) -> dict[Hashable, list[Transition]]:
        out: dict[Hashable, list[Transition]] = {}
        for t in self.transitions:
            out.setdefault(t.source, []).append(t)
        return out

    @cached_property
    def tick_map(self) -> dict[Hashable, list[Hashable]]:
        out: dict[Hashable, list[Hashable]] = {}
        for a, b in self.ticks:
            out.setdefault(a, []).append(b)
        return out

    def domain(self, port: str) -> tuple[Value, ...]:
        for p, values in self.domains:
            if p == port:
                return values
        return (0, 1)

    def delta(self, q: Hashable, xbar: Mapping[str, Value]) -> list[tuple[Hashable,
                                                                         dict[str, Value]]]:
        """delta(q, x-bar): successors and output tuples for exactly this reduced input."""
        return [(t.target, dict(t.writes)) for t in self.outgoing.get(q, ())
                if dict(t.reads) == dict(xbar)]

    def binds(self, q: Hashable) -> Binds:
        return self.bindings.get(q, ())

    def status(self, q: Hashable) -> str:
        return "ok" if q in self.ok else ("abort" if q in self.abort else "running")


def initial_full_states(pa: PortAutomaton) -> list[FullState]:
    empty_x: tuple[Slot, ...] = (None,) * len(pa.inputs)
    empty_y: tuple[Slot, ...] = (None,) * len(pa.outputs)
    return [(empty_x, q, empty_y) for q in pa.initial]


def enabled(pa: PortAutomaton, fs: FullState) -> list[Transition]:
    """Transitions of delta whose reads are in the input slots and writes are free."""
    x, q, y = fs
    xi = {p: i for i, p in enumerate(pa.inputs)}
    yi = {p: i for i, p in enumerate(pa.outputs)}
    out = []
    for t in pa.outgoing.get(q, ()):
        if all(x[xi[p]] is not None and x[xi[p]] == v for p, v in t.reads) and all(
                y[yi[p]] is None for p, _ in t.writes):
            out.append(t)
    return out


def fire(pa: PortAutomaton, fs: FullState, t: Transition) -> FullState:
    x, _, y = fs
    lx, ly = list(x), list(y)
    for p, _ in t.reads:
        lx[pa.inputs.index(p)] = None
    for p, v in t.writes:
        ly[pa.outputs.index(p)] = v
    return (tuple(lx), t.target, tuple(ly))


def phi(pa: PortAutomaton, fs: FullState) -> list[tuple[Transition, FullState]]:
    """The full-state transition map of Definition 2 (with the transition used)."""
    return [(t, fire(pa, fs, t)) for t in enabled(pa, fs)]


def env_reads(pa: PortAutomaton, fs: FullState) -> list[tuple[tuple[str, Value], FullState]]:
    """R: the environment fills one empty input slot; returns (the read, new state)."""
    x, q, y = fs
    out = []
    for j, p in enumerate(pa.inputs):
        if x[j] is None:
            for v in pa.domain(p):
                lx = list(x)
                lx[j] = v
                out.append(((p, v), (tuple(lx), q, y)))
    return out


def env_writes(pa: PortAutomaton, fs: FullState) -> list[tuple[tuple[str, Value], FullState]]:
    """W: the environment empties one full output slot; returns (the write, new state)."""
    x, q, y = fs
    out = []
    for j, p in enumerate(pa.outputs):
        v = y[j]
        if v is not None:
            ly = list(y)
            ly[j] = None
            out.append(((p, v), (x, q, tuple(ly))))
    return out


def is_admissible(pa: PortAutomaton, seq: Sequence[FullState]) -> bool:
    """Definition 3: each full state follows from the previous by phi, R or W."""
    for a, b in itertools.pairwise(seq):
        nexts = [f for _, f in phi(pa, a)] + [f for _, f in env_reads(pa, a)] + [
            f for _, f in env_writes(pa, a)]
        if b not in nexts:
            return False
    return True


def _closure(pa: PortAutomaton, states: Iterable[FullState]) -> set[FullState]:
    todo = list(states)
    seen = set(todo)
    while todo:
        fs = todo.pop()
        for _, nxt in phi(pa, fs):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


def is_behaviour(pa: PortAutomaton, events: Sequence[Event],
                 start: Iterable[FullState] | None = None) -> bool:
    """Whether ``events`` (in order) are the reads and writes of some admissible
    sequence from an initial full state: ``("in", p, v)`` is a read (the environment put
    v into input p), ``("out", q, v)`` a write (the environment took v from output q)."""
    current = _closure(pa, start if start is not None else initial_full_states(pa))
    for kind, port, value in events:
        nxt: set[FullState] = set()
        for fs in current:
            moves = env_reads(pa, fs) if kind == "in" else env_writes(pa, fs)
            nxt.update(f for (p, v), f in moves if p == port and v == value)
        if not nxt:
            return False
        current = _closure(pa, nxt)
    return True
