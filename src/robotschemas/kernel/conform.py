"""Is a recorded run a behaviour of the program's semantics?  (``rs conform``)

A kernel trace maps to the LTS labels of docs/semantics.md: the environment's writes of
top-level inputs are ``p?v``, its reads of top-level outputs ``q!v``, visible transfers
on network connections ``c.v`` (named as the analyser names them), and one ``tick`` for
every time-unit boundary that passes before an event (or before the run's end); every
other event is internal (``tau``).  Starting, ending and killing take no step.

The check walks the analyser's own semantics (the compiled node graph of
``semantics/compile.py``, timed) along that label sequence, on the fly: the set of LTS
states the run can be in, closed under ``tau``; a label no state allows is the first
step that is not a behaviour.  Finally the run's status (ok, abort; running or stuck)
must be the status of some state reached.  Walking on the fly needs no bound on the
whole state space, so plans with ``::`` or recursion can be checked as long as the
states reachable along the trace stay within ``max_states``.

Examples
--------
>>> from .run import run
>>> src = "port a, b\\nRelay = IN[a]<v> : OUT[b, v]"
>>> r = run(src, "Relay", inputs=["a=1@2"])
>>> c = conforms(src, "Relay", r.trace)
>>> c.conforms, c.labels
(True, ['tick', 'tick', 'a?1', 'b!1'])
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .._limits import deep_recursion
from ..errors import RSRuntimeError
from ..expressions import Value, format_value
from ..loader import read_source, resolve_target
from ..semantics.compile import Compiler
from ..semantics.core import ENDED, LAZY, TAU, Ctx, Node, State
from ..semantics.lts import OK, TICK
from ..semantics.sequential import ZeroTimeLoop
from ..syntax import ast as A
from ..syntax.model import Model
from ._trace import Trace

__all__ = ["Conformance", "LabelStep", "conforms", "trace_labels"]

RootState = tuple[State, tuple[Value | None, ...]]


@dataclass(frozen=True)
class LabelStep:
    """One observable label of a run, with the event it comes from and its time."""

    label: str
    event: int  # index into the trace's events (-1: a tick before the run's end)
    time: float


@dataclass
class Conformance:
    """The verdict: ``conforms`` is True, False, or None (inconclusive)."""

    conforms: bool | None
    labels: list[str]
    checked: int
    message: str
    failed_at: int | None = None  # index into ``labels``
    event: dict[str, Any] | None = None
    time: float | None = None
    possible: list[str] = field(default_factory=list)
    #: the statuses the semantics allows after the whole trace (when it got there)
    reached: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {"conforms": self.conforms, "message": self.message, "labels": len(self.labels),
                "checked": self.checked, "failed_at": self.failed_at,
                "label": self.labels[self.failed_at] if self.failed_at is not None
                and self.failed_at < len(self.labels) else None,
                "time": self.time, "event": self.event, "possible": self.possible}


def label_value(v: Value) -> str:
    """A value as labels write it (``1.0`` is the number 1, as RS compares numbers).

    >>> label_value(1.0), label_value(True), label_value("red"), label_value(0.5)
    ('1', 'true', 'red', '0.5')
    """
    if isinstance(v, float) and v.is_integer():
        return format_value(int(v))
    return format_value(v)


def trace_labels(trace: Trace) -> tuple[list[LabelStep], str, float]:
    """The observable labels of ``trace``, its final status and its end time."""
    events = trace.events()
    out: list[LabelStep] = []
    ticks = 0
    ended = False
    status = str(trace.header.get("status", "running"))
    end_time = float(trace.header.get("time", 0.0))

    def tick_to(t: float, where: int) -> None:
        nonlocal ticks
        n = math.floor(t + 1e-9)
        while ticks < n:
            ticks += 1
            out.append(LabelStep(TICK, where, float(ticks)))

    for i, e in enumerate(events):
        kind = e["kind"]
        if kind == "stop":
            if not ended:
                tick_to(e["t"], -1)
            ended = True
            continue
        if kind == "input":
            label = f"{e['port']}?{label_value(e['value'])}"
        elif kind == "output":
            label = f"{e['port']}!{label_value(e['value'])}"
        elif kind == "transfer" and e["visible"]:
            label = f"{e['via']}.{label_value(e['value'])}"
        else:
            continue
        if not ended:
            tick_to(e["t"], i)
        out.append(LabelStep(label, i, float(e["t"])))
    if not ended:
        tick_to(end_time, -1)
    return out, status, end_time


class _Walker:
    """The analyser's LTS of one term, explored only along a trace."""

    def __init__(self, node: Node, model: Model, compiler: Compiler, max_states: int,
                 max_live: int | None = None, timeout: float | None = None) -> None:
        self.node = node
        self.max_live = max_live if compiler.may_grow else None
        self.deadline = None if timeout is None else time.monotonic() + timeout
        self.why = ""  # why the last closure gave up
        self.ctx = Ctx(timed=True)
        self.ins, self.outs = node.ins, node.outs
        self.ports = node.ins + node.outs
        self.nin = len(node.ins)
        self.domains = {p: tuple(model.domain(p)) for p in node.ins}
        self.uses_exists = compiler.uses_exists
        self.max_states = max_states
        self._moves: dict[RootState, list[tuple[str, RootState]]] = {}
        self.base_env = dict(compiler.base_env)

    def initial(self) -> set[RootState]:
        empty: tuple[Value | None, ...] = (None,) * len(self.ports)
        return {(f, empty) for f in self.node.start(dict(self.base_env), self.ctx)}

    def moves(self, rs: RootState) -> list[tuple[str, RootState]]:
        found = self._moves.get(rs)
        if found is not None:
            return found
        ts, slots = rs
        out: list[tuple[str, RootState]] = []
        if ts[0] is not ENDED:
            view = {p: v for p, v in zip(self.ports, slots, strict=True) if v is not None}
            ctx = self.ctx
            if self.uses_exists:
                alive: set[str] = set()
                ts[0].alive_schemas(ts, alive)
                ctx.alive = [frozenset(alive)]
            steps = ts[0].steps(ts, view, ctx)
            index = {p: i for i, p in enumerate(self.ports)}
            for label, ns, eff, _ in steps:
                if eff:
                    ls = list(slots)
                    for p, v in eff:
                        ls[index[p]] = v
                    out.append((label, (ns, tuple(ls))))
                else:
                    out.append((label, (ns, slots)))
            if max((s[3] for s in steps), default=LAZY) == LAZY:
                out.extend((TICK, (ns, slots)) for ns in ts[0].tick(ts, ctx))
        if len(self._moves) > 4 * self.max_states:
            self._moves.clear()
        self._moves[rs] = out
        return out

    def closure(self, states: set[RootState]) -> set[RootState] | None:
        """``states`` closed under tau; None (with :attr:`why`) past a bound."""
        seen = set(states)
        todo = deque(states)
        while todo:
            s = todo.popleft()
            if self.deadline is not None and time.monotonic() > self.deadline:
                self.why = "the time bound (--timeout) was reached"
                return None
            ts = s[0]
            if self.max_live is not None and ts[0] is not ENDED \
                    and ts[0].live(ts) > self.max_live:
                self.why = (f"a state of the semantics along this run has "
                            f"more than {self.max_live} live instances (--max-live)")
                return None
            for label, t in self.moves(s):
                if label == TAU and t not in seen:
                    seen.add(t)
                    if len(seen) > self.max_states:
                        self.why = (f"more than {self.max_states} states "
                                    "are reachable without a visible label (raise "
                                    "--max-states)")
                        return None
                    todo.append(t)
        return seen

    def after(self, states: set[RootState], label: str) -> set[RootState]:
        out: set[RootState] = set()
        port, sep, text = _split(label)
        if sep == "?" and port in self.domains:
            i = self.ins.index(port)
            values = [d for d in self.domains[port] if label_value(d) == text]
            for ts, slots in states:
                if ts[0] is ENDED or slots[i] is not None:
                    continue
                for d in values:
                    ls = list(slots)
                    ls[i] = d
                    out.add((ts, tuple(ls)))
            return out
        if sep == "!" and port in self.outs:
            j = self.nin + self.outs.index(port)
            for ts, slots in states:
                v = slots[j]
                if v is not None and label_value(v) == text:
                    ls = list(slots)
                    ls[j] = None
                    out.add((ts, tuple(ls)))
            return out
        for s in states:
            for lab, t in self.moves(s):
                if lab == label:
                    out.add(t)
        return out

    def observable(self, states: set[RootState]) -> list[str]:
        labels: set[str] = set()
        for s in states:
            ts, slots = s
            for lab, _ in self.moves(s):
                if lab != TAU:
                    labels.add(lab)
            for j, v in enumerate(slots):
                if j >= self.nin and v is not None:
                    labels.add(f"{self.ports[j]}!{label_value(v)}")
                elif j < self.nin and v is None and ts[0] is not ENDED:
                    labels.update(f"{self.ports[j]}?{label_value(d)}"
                                  for d in self.domains[self.ports[j]])
        return sorted(labels)


def _split(label: str) -> tuple[str, str, str]:
    for sep in ("?", "!"):
        if sep in label:
            port, _, text = label.partition(sep)
            return port, sep, text
    return label, "", ""


def _status_of(ts: State) -> str:
    if ts[0] is ENDED:
        # KILLED (ended by a kill from another context) is an abort
        return "ok" if ts[1] == OK else "abort"
    return "running"


def conforms(program: str | A.Program, name: str | None, trace: Trace, *,
             term: str | None = None, max_states: int = 200_000,
             max_live: int | None = 1_000, timeout: float | None = None,
             file: str | None = None, options: Mapping[str, Any] | None = None
             ) -> Conformance:
    """Whether ``trace`` (recorded by the kernel) is a behaviour of definition ``name``
    (or of ``term``) of ``program``, in the timed semantics.  ``max_states`` bounds the
    states reachable between two labels, ``max_live`` the live instances of one state,
    ``timeout`` the seconds the check may take; passing a bound is inconclusive.  Text
    read from a ``file`` of another notation (a ``.xml`` tree) goes through its front
    end."""
    prog = read_source(file or "<input>", program, options).program \
        if isinstance(program, str) else program
    with deep_recursion():
        return _conforms(prog, name, trace, term, max_states, max_live, timeout)


def _conforms(prog: A.Program, name: str | None, trace: Trace, term: str | None,
              max_states: int, max_live: int | None, timeout: float | None
              ) -> Conformance:
    if name is None and term is None:
        name = trace.header.get("definition")
        if name is None:
            term = trace.header.get("term")
    model, target = resolve_target(prog, name, term)
    compiler = Compiler(model)
    node = compiler.term(target)
    steps, status, _ = trace_labels(trace)
    labels = [s.label for s in steps]
    events = trace.events()
    walker = _Walker(node, model, compiler, max_states, max_live, timeout)
    try:
        current = walker.closure(walker.initial())
        if current is None:
            return Conformance(None, labels, 0, walker.why)
        for i, step in enumerate(steps):
            nxt = walker.closure(walker.after(current, step.label))
            if nxt is None:
                return Conformance(None, labels, i, walker.why, i, time=step.time)
            if not nxt:
                possible = walker.observable(current)
                event = events[step.event] if step.event >= 0 else None
                hint = _hint(step.label, walker, possible)
                return Conformance(
                    False, labels, i,
                    f"step {i + 1} ({step.label} at t={step.time:g}) is not possible here"
                    + hint, i, event, step.time, possible)
            current = nxt
    except (ZeroTimeLoop, RSRuntimeError) as e:
        return Conformance(None, labels, 0, f"the semantics cannot be "
                           f"explored: {e}")
    except RecursionError:
        return Conformance(None, labels, 0, "the states of the semantics "
                           "along this run nest too deeply to explore")
    want = "running" if status in ("running", "stuck") else status
    # the run's environment reads every output as soon as it is written, so at the end
    # no output waits to be read; a counterexample of rs verify is a run of the
    # semantics, whose environment may leave outputs unread (docs/properties.md)
    eager = not isinstance(trace.header.get("counterexample"), dict)
    nout = len(walker.outs) if eager else 0
    reached = {_status_of(ts) for ts, slots in current
               if not nout or all(v is None for v in slots[-nout:])}
    if want not in reached:
        return Conformance(False, labels, len(steps),
                           f"after every label the run was {status}, but the semantics "
                           f"is then {' or '.join(sorted(reached))}", len(steps),
                           possible=walker.observable(current),
                           reached=tuple(sorted(reached)))
    return Conformance(True, labels, len(steps),
                       f"the run is a behaviour of the semantics ({len(steps)} labels, "
                       f"{sum(1 for s in steps if s.label == TICK)} ticks)",
                       reached=tuple(sorted(reached)))


def _hint(label: str, walker: _Walker, possible: Sequence[str]) -> str:
    port, sep, text = _split(label)
    if sep == "?" and port in walker.domains and not any(
            label_value(d) == text for d in walker.domains[port]):
        dom = ", ".join(label_value(d) for d in walker.domains[port])
        return f"; {text} is not in the domain of port {port} ({{{dom}}})"
    shown = ", ".join(possible[:12]) + (" ..." if len(possible) > 12 else "")
    return f"; possible: {shown or 'nothing'}"
