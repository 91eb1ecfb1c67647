"""``automaton`` blocks run by the kernel: the same transitions as the analyser's
``semantics/automaton_node.py``, taken for real.

A transition ``src[x] -> dst[e] when g : a?v, b!e2, r := e3`` is enabled when its guard
holds, every port it reads has a full slot (a literal read ``a?3`` also needs that value)
and every port it writes has an empty slot; taking it is one step (reads, writes and
results at once).  An expression that fails makes the step end the SI with abort (the
reads and writes evaluated before the failure happen).  When several transitions are
enabled the kernel picks one with the run's seeded generator.  ``tick`` transitions are
taken at time-unit boundaries (the analyser's ``tick``); a state with none, or whose
enabled tick transitions all lead back to it, lets time pass unchanged.  Results survive
a kill.  Deliberate difference: enum constants declared by ``port`` are visible in
automaton expressions (the checker accepts them there).
"""

from __future__ import annotations

from ..errors import RSRuntimeError
from ..expressions import Value, evaluate, format_value
from ..syntax import ast as A
from ..syntax.automaton_table import AutoTrans, automaton_table
from ._core import ABORT, EMPTY, OK, Binds, Proc, Slot
from ._fastexpr import Compiled, compile_expr
from ._operators import begin_instance

__all__ = ["AutoProc", "AutoProgram"]


class AutoProgram:
    """The static part of an automaton block."""

    def __init__(self, decl: A.AutomatonDecl) -> None:
        head = decl.head
        self.name = head.name
        self.params = head.param_names
        self.results = head.result_names
        self.ins = tuple(head.ins or ())
        self.outs = tuple(head.outs or ())
        table = automaton_table(decl).mapped(compile_expr)
        self.initial = table.initial
        self.finals = {s: OK if kind == "ok" else ABORT for s, kind in table.finals.items()}
        self.trans = table.trans
        self.ticking = {s for s, ts in self.trans.items() if any(t.tick for t in ts)}
        #: each state's port transitions and tick transitions, in the table's order
        self.moves = {s: tuple(t for t in ts if not t.tick) for s, ts in self.trans.items()}
        self.ticks = {s: tuple(t for t in ts if t.tick) for s, ts in self.trans.items()}


_Outcome = tuple[str, tuple[Value, ...], list[tuple[int, Value]],
                 list[tuple[str, Value | None]], bool]  # target, args, sets, effects, failed


class AutoProc(Proc):
    """State: ``state`` name and ``args``, result values, parameter environment."""

    __slots__ = ("args", "envs", "penv", "prog", "results", "state", "tick_due")

    def start(self) -> None:
        bp = self.bp
        k = self.cx.k
        prog: AutoProgram = bp.auto
        self.prog = prog
        self.tick_due = 0
        #: the environment of the current state for each parameter list of its
        #: transitions (None: the list does not fit the state's arguments); read-only
        self.envs: dict[tuple[str, ...], dict[str, Value] | None] = {}
        self.results: list[Value | None] = [None] * len(prog.results)
        self.state = ""
        self.args: tuple[Value, ...] = ()
        self.penv: dict[str, Value] | None = None
        params = begin_instance(self)
        if params is None:
            return
        penv = dict(k.base_env)
        penv.update(params)
        self.penv = penv
        init = prog.initial
        try:
            if init is None:
                raise RSRuntimeError(f"automaton {prog.name} has no initial state")
            args = tuple(evaluate(a, penv) for a in init.args)
        except RSRuntimeError as e:
            k.record_error(self, e.message)
            self.end(ABORT, {}, "error")
            return
        ports = self.ports
        for p in prog.ins:
            ports[p].readers.append(self)
        for p in prog.outs:
            ports[p].writers.append(self)
        self._enter(init.name, args)

    # ---------------------------------------------------------------- helpers
    def _binds(self) -> Binds:
        names = tuple(local for _, local in self.bp.result_map) or self.prog.results
        return {n: v for n, v in zip(names, self.results, strict=False) if v is not None}

    def _enter(self, name: str, args: tuple[Value, ...]) -> None:
        self.state, self.args = name, args
        self.envs.clear()
        status = self.prog.finals.get(name)
        if status is not None:
            self.end(status, self._binds())
            return
        k = self.cx.k
        want = 0
        if name in self.prog.ticking and not self._idle(self._tick_outcomes()):
            want = k.clock.last_tick + 1
        if want != self.tick_due:
            if self.tick_due:
                k.clock.cancel_tick(self.tick_due, self)
            self.tick_due = want
            if want:
                k.clock.at_tick(want, self)
        k.poke(self)

    def _env(self, t: AutoTrans[Compiled]) -> dict[str, Value] | None:
        """The parameters and the state's arguments under ``t``'s names (shared by the
        transitions that use the same names: never changed in place)."""
        params = t.params
        envs = self.envs
        if params in envs:
            return envs[params]
        env = None
        if len(params) == len(self.args):
            env = dict(self.penv or {})
            env.update(zip(params, self.args, strict=True))
        envs[params] = env
        return env

    def _try(self, t: AutoTrans[Compiled], ports: dict[str, Slot] | None) -> _Outcome | None:
        """The outcome of taking ``t`` now (None: not enabled).  ``ports`` is None for
        tick transitions, which touch no port."""
        env = self._env(t)
        if env is None:
            return None
        effects: list[tuple[str, Value | None]] = []
        sets: list[tuple[int, Value]] = []
        own = False  # whether ``env`` is this try's own copy (a read binds a name)
        try:
            if t.guard is not None and t.guard(env) is not True:
                return None
            if ports is not None:
                for port, var, lit in t.reads:
                    v = ports[port].value
                    if v is EMPTY:
                        return None
                    if lit is not None and lit(env) != v:
                        return None
                    if var is not None:
                        if not own:
                            env, own = dict(env), True
                        env[var] = v
                    effects.append((port, None))
                for port, _ in t.writes:
                    if ports[port].value is not EMPTY:
                        return None
                for port, e in t.writes:
                    effects.append((port, e(env)))
            for i, e in t.sets:
                sets.append((i, e(env)))
            args = tuple(a(env) for a in t.target_args)
        except RSRuntimeError as err:
            return (err.message, (), [], effects, True)
        return (t.target, args, sets, effects, False)

    def _apply(self, out: _Outcome) -> None:
        target, args, sets, effects, failed = out
        k = self.cx.k
        ports = self.ports
        k.steps += 1
        for port, v in effects:
            if v is None:
                k.take(ports[port], self, port)
            else:
                k.put(ports[port], v, self, port)
        if failed:
            k.record_error(self, target)
            self.end(ABORT, self._binds(), "error")
            return
        for i, v in sets:
            self.results[i] = v
        self._enter(target, args)

    # -------------------------------------------------------------- protocol
    def step(self) -> None:
        if self.status:
            return
        ports = self.ports
        enabled = []
        for t in self.prog.moves.get(self.state, ()):
            o = self._try(t, ports)
            if o is not None:
                enabled.append(o)
        if not enabled:
            return
        self._apply(enabled[0] if len(enabled) == 1 else self.cx.k.choose(enabled))

    def on_tick(self, k: int) -> None:
        if self.status or self.tick_due != k:
            return
        self.tick_due = 0
        enabled = self._tick_outcomes()
        if self._idle(enabled):
            return  # time passes unchanged (and will go on doing so)
        self._apply(enabled[0] if len(enabled) == 1 else self.cx.k.choose(enabled))

    def _tick_outcomes(self) -> list[_Outcome]:
        return [o for t in self.prog.ticks.get(self.state, ())
                for o in (self._try(t, None),) if o is not None]

    def _idle(self, outcomes: list[_Outcome]) -> bool:
        """No tick transition can change anything: the guards and targets depend only
        on the state and the parameters, so this stays true until a port step."""
        return all(not o[4] and o[0] == self.state and o[1] == self.args for o in outcomes)

    def current_binds(self) -> Binds:
        return self._binds()

    def release(self) -> None:
        ports = self.ports
        prog = self.prog
        if self.penv is not None:
            for p in prog.ins:
                readers = ports[p].readers
                if self in readers:
                    readers.remove(self)
            for p in prog.outs:
                writers = ports[p].writers
                if self in writers:
                    writers.remove(self)
        if self.tick_due:
            self.cx.k.clock.cancel_tick(self.tick_due, self)
            self.tick_due = 0
        self.cx.xs.remove(self.bp.schema, self)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        needs = []
        for t in self.prog.trans.get(self.state, ()):
            needs += [f"a value on {p}" for p, _, _ in t.reads]
            needs += [f"room on {p}" for p, _ in t.writes]
        args = f"[{', '.join(format_value(a) for a in self.args)}]" if self.args else ""
        what = ", ".join(dict.fromkeys(needs)) or "nothing it can do"
        out.append((self, f"state {self.state}{args}: {what}"))
