"""Leaf nodes: the primitives of SPEC section 4 and basic schemas.

``NULL``/``STOP`` end ok at once, ``ABORT`` ends abort at once, ``INF`` never ends;
``IN[p]<v>`` takes the value in slot p in one (urgent) step; ``OUT[p, e]`` evaluates e
when created and fills the empty slot p in one step; ``DELAY[t]`` ends when t time units
have passed (ceil(t) ticks; untimed: after one non-urgent step); ``RAN`` ends after a
non-urgent step (any delay >= 0); ``EXISTS[s]<si>`` ends (one urgent step) as soon as an SI
of schema s is alive in its scope.  A basic schema declared with ``schema`` and no
automaton is *abstract*: it holds arbitrary result values from its creation (one initial
state per choice), may at any time
take any value from an input slot, write any value of the domain to an empty output slot,
and end ok or abort (all non-urgent).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

from ..errors import RSRuntimeError
from ..expressions import Value, evaluate, format_value
from ..syntax import ast as A
from .core import ABORT, LAZY, OK, TAU, URGENT, Binds, Ctx, Node, State, Step, View, ended

__all__ = [
    "AbortNode",
    "AbstractNode",
    "DelayNode",
    "ExistsNode",
    "InNode",
    "InfNode",
    "NullNode",
    "OutNode",
    "RanNode",
    "eval_or_abort",
]


def eval_or_abort(e: A.Expr, env: Mapping[str, Value], ctx: Ctx) -> Value | None:
    """Evaluate ``e``; on a run-time error record it and return None (caller aborts)."""
    try:
        return evaluate(e, env)
    except RSRuntimeError as err:
        ctx.problem(err)
        return None


class NullNode(Node):
    def __init__(self, name: str = "NULL") -> None:
        self.name = name

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        return [ended(OK)]

    def describe(self, st: State) -> str:
        return self.name


class AbortNode(Node):
    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        return [ended(ABORT)]


class InfNode(Node):
    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        return [(self,)]

    def describe(self, st: State) -> str:
        return "INF"


class InNode(Node):
    def __init__(self, port: str, var: str | None, needed: frozenset[str]) -> None:
        self.port = port
        self.var = var if var is not None and var in needed else None
        self.ins = (port,)
        self.needed = needed

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        return [(self,)]

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        v = view.get(self.port)
        if v is None:
            return []
        binds: Binds = ((self.var, v),) if self.var is not None else ()
        return [(TAU, ended(OK, binds), ((self.port, None),), URGENT)]

    def describe(self, st: State) -> str:
        return f"IN[{self.port}]"


class OutNode(Node):
    def __init__(self, port: str, expr: A.Expr, domain: tuple[Value, ...] = ()) -> None:
        self.port = port
        self.expr = expr
        self.outs = (port,)
        self.domain = domain

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        v = eval_or_abort(self.expr, env, ctx)
        if v is None:
            return [ended(ABORT)]
        if self.domain and v not in self.domain:
            # allowed (the domain says what the environment may write), but worth a note
            ctx.problem(RSRuntimeError(
                f"OUT[{self.port}, ...] writes {format_value(v)}, outside the port's domain "
                f"{{{', '.join(format_value(d) for d in self.domain)}}}", self.expr.span))
        return [(self, v)]

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        if self.port in view:
            return []
        return [(TAU, ended(OK), ((self.port, st[1]),), URGENT)]

    def describe(self, st: State) -> str:
        return f"OUT[{self.port}, {format_value(st[1])}]"


class DelayNode(Node):
    def __init__(self, expr: A.Expr) -> None:
        self.expr = expr

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        t = eval_or_abort(self.expr, env, ctx)
        if t is None:
            return [ended(ABORT)]
        if isinstance(t, bool) or not isinstance(t, int | float):
            ctx.problem(RSRuntimeError(f"DELAY needs a number, got {format_value(t)}",
                                       self.expr.span))
            return [ended(ABORT)]
        if t <= 0:
            return [ended(OK)]
        return [(self, math.ceil(t) if ctx.timed else -1)]

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        if st[1] < 0:  # untimed: may end after any number of steps
            return [(TAU, ended(OK), (), LAZY)]
        return []

    def tick(self, st: State, ctx: Ctx) -> list[State]:
        left = st[1] - 1
        return [ended(OK)] if left <= 0 else [(self, left)]

    def describe(self, st: State) -> str:
        return "DELAY[?]" if st[1] < 0 else f"DELAY[{st[1]} left]"


class RanNode(Node):
    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        return [(self,)]

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        return [(TAU, ended(OK), (), LAZY)]

    def describe(self, st: State) -> str:
        return "RAN"


class ExistsNode(Node):
    """``EXISTS[s]<si>``: in analysis the pointer ``si`` is the schema's name."""

    def __init__(self, target: A.Var, var: str | None, needed: frozenset[str]) -> None:
        self.target = target
        self.var = var if var is not None and var in needed else None
        self.needed = needed

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        name = env.get(self.target.name, self.target.name)
        return [(self, str(name))]

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        if ctx.alive and st[1] in ctx.alive[-1]:
            binds: Binds = ((self.var, st[1]),) if self.var is not None else ()
            return [(TAU, ended(OK, binds), (), URGENT)]
        return []

    def describe(self, st: State) -> str:
        return f"EXISTS[{st[1]}]"


class AbstractNode(Node):
    """A basic schema with no automaton: any behaviour over its ports (see module doc)."""

    def __init__(
        self,
        schema: str,
        ins: Sequence[str],
        outs: Sequence[str],
        out_domains: Sequence[tuple[Value, ...]],
        results: Sequence[tuple[str, tuple[Value, ...]]],
    ) -> None:
        self.schema_name = schema
        self.ins = tuple(ins)
        self.outs = tuple(outs)
        self.out_domains = tuple(out_domains)
        self.results = tuple(name for name, _ in results)
        self.choices = list(itertools.product(*(dom for _, dom in results)))
        self.needed = frozenset(self.results)

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        return [(self, c) for c in self.choices]

    def _binds(self, st: State) -> Binds:
        return tuple(sorted(zip(self.results, st[1], strict=True)))

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        binds = self._binds(st)
        out: list[Step] = [
            (TAU, ended(OK, binds), (), LAZY),
            (TAU, ended(ABORT, binds), (), LAZY),
        ]
        for p in self.ins:
            if p in view:
                out.append((TAU, st, ((p, None),), LAZY))
        for p, dom in zip(self.outs, self.out_domains, strict=True):
            if p not in view:
                out.extend((TAU, st, ((p, v),), LAZY) for v in dom)
        return out

    def kill(self, st: State, ctx: Ctx) -> Binds:
        return self._binds(st)

    def describe(self, st: State) -> str:
        if self.results:
            vals = ", ".join(f"{n}={format_value(v)}" for n, v in self._binds(st))
            return f"{self.schema_name}<{vals}>"
        return str(self.schema_name)
