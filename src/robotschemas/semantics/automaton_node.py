"""Basic schemas given by an ``automaton`` block: their port automaton, run on the fly.

A state is ``name[args]``; a transition ``src[x] -> dst[e] when g : a?v, b!e2, r := e3``
is enabled when its guard holds, every port it reads has a full slot (a literal read
``a?3`` also needs that value) and every port it writes has an empty slot; it takes the
read values, fills the written slots and sets results, all in one urgent internal step
(Definition 2: a reduced input tuple read, free outputs written).  ``tick`` transitions
are taken when time passes (untimed: as lazy internal steps); a state without one lets
time pass unchanged.  Reaching an
``ok`` or ``abort`` state ends the SI with its results; an expression that fails ends it
with abort.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..errors import RSRuntimeError
from ..expressions import Value, evaluate, format_value
from ..syntax import ast as A
from ..syntax.automaton_table import AutoTrans, automaton_table
from .core import ABORT, LAZY, OK, TAU, URGENT, Binds, Ctx, Node, State, Step, View, ended

__all__ = ["AutomatonNode"]


class AutomatonNode(Node):
    """State: ``(self, state_name, state_args, result_values, param_values)``."""

    def __init__(
        self,
        decl: A.AutomatonDecl,
        port_map: Mapping[str, str],
        result_names: Sequence[str],
        needed: frozenset[str],
    ) -> None:
        head = decl.head
        self.schema_name = head.name
        self.decl = decl
        pm = dict(port_map)
        self.ins = tuple(pm.get(p, p) for p in head.ins or ())
        self.outs = tuple(pm.get(p, p) for p in head.outs or ())
        self.params = head.param_names
        declared = head.result_names
        # result i of the schema is bound under result_names[i] (instance names)
        self.result_names = tuple(result_names) or declared
        self.needed = needed
        table = automaton_table(decl).mapped(lambda e: e, lambda p: pm.get(p, p))
        self.initial = table.initial
        self.finals = {s: OK if kind == "ok" else ABORT for s, kind in table.finals.items()}
        self.trans = table.trans

    # ------------------------------------------------------------------ helpers
    def _binds(self, results: tuple[Value | None, ...]) -> Binds:
        return tuple(sorted(
            (n, v) for n, v in zip(self.result_names, results, strict=False)
            if v is not None and n in self.needed))

    def _enter(self, name: str, args: tuple[Value, ...], results: tuple[Value | None, ...],
               params: tuple[Value, ...]) -> State:
        status = self.finals.get(name)
        if status is not None:
            return ended(status, self._binds(results))
        return (self, name, args, results, params)

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        params = tuple(env[p] for p in self.params)
        results: tuple[Value | None, ...] = (None,) * len(self.decl.head.result_names)
        init = self.initial
        if init is None:
            return [ended(ABORT)]
        try:
            args = tuple(evaluate(a, dict(zip(self.params, params, strict=True)))
                         for a in init.args)
        except RSRuntimeError as err:
            ctx.problem(err)
            return [ended(ABORT)]
        return [self._enter(init.name, args, results, params)]

    def _fire(self, t: AutoTrans[A.Expr], st: State, view: View | None, ctx: Ctx
              ) -> tuple[State, tuple[tuple[str, Value | None], ...]] | None:
        _, _name, args, results, params = st
        if len(t.params) != len(args):
            return None
        env: dict[str, Value] = dict(zip(self.params, params, strict=True))
        env.update(zip(t.params, args, strict=True))
        effects: list[tuple[str, Value | None]] = []
        try:
            if t.guard is not None and evaluate(t.guard, env) is not True:
                return None
            if view is not None:
                for port, var, lit in t.reads:
                    v = view.get(port)
                    if v is None:
                        return None
                    if lit is not None and evaluate(lit, env) != v:
                        return None
                    if var is not None:
                        env[var] = v
                    effects.append((port, None))
                for port, _ in t.writes:
                    if port in view:
                        return None
                for port, e in t.writes:
                    effects.append((port, evaluate(e, env)))
            new_results = list(results)
            for i, e in t.sets:
                new_results[i] = evaluate(e, env)
            new_args = tuple(evaluate(a, env) for a in t.target_args)
        except RSRuntimeError as err:
            ctx.problem(err)
            return ended(ABORT, self._binds(results)), tuple(effects)
        return self._enter(t.target, new_args, tuple(new_results), params), tuple(effects)

    # ---------------------------------------------------------------- interface
    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        out: list[Step] = []
        for t in self.trans.get(st[1], ()):
            if t.tick:
                if not ctx.timed:  # untimed: a time step may come after any steps
                    fired = self._fire(t, st, None, ctx)
                    if fired is not None:
                        out.append((TAU, fired[0], (), LAZY))
                continue
            fired = self._fire(t, st, view, ctx)
            if fired is not None:
                out.append((TAU, fired[0], fired[1], URGENT))
        return out

    def tick(self, st: State, ctx: Ctx) -> list[State]:
        ticks = [t for t in self.trans.get(st[1], ()) if t.tick]
        if not ticks:
            return [st]
        out = []
        for t in ticks:
            fired = self._fire(t, st, None, ctx)
            if fired is not None:
                out.append(fired[0])
        return out or [st]

    def kill(self, st: State, ctx: Ctx) -> Binds:
        return self._binds(st[3])

    def describe(self, st: State) -> str:
        args = "[" + ", ".join(format_value(a) for a in st[2]) + "]" if st[2] else ""
        return f"{self.schema_name}.{st[1]}{args}"
