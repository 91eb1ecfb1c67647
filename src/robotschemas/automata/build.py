"""Explicit port automata of basic schemas and primitives.

* :func:`from_automaton` expands an ``automaton`` block (states with parameters, reads
  binding variables over the port domains, guards, writes, results) into an explicit
  :class:`PortAutomaton` for given parameter values and port names.
* :func:`primitive` gives the automaton of a primitive process (docs/semantics.md section 2).
* :func:`abstract` gives the automaton of a basic schema declared without an automaton
  (any behaviour over its ports; docs/design.md).
* :func:`automaton` builds one from Python data, for users who prefer Python to RS.

Examples
--------
>>> pa = primitive("OUT", port="q", value=1)
>>> pa.initial, sorted(map(str, pa.ok)), pa.transitions[0].writes
(('out',), ['end'], (('q', 1),))
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Hashable, Iterable, Mapping, Sequence
from typing import Any

from ..errors import RSRuntimeError
from ..expressions import Value, evaluate
from ..syntax import ast as A
from .pa import Binds, PortAutomaton, Transition

__all__ = ["abstract", "automaton", "from_automaton", "primitive"]

MAX_AUTOMATON_STATES = 100_000


def automaton(
    inputs: Sequence[str],
    outputs: Sequence[str],
    transitions: Iterable[tuple[Hashable, Hashable] | tuple[Hashable, Hashable, Mapping[str,
                                                                                        Value],
                                                          Mapping[str, Value]]],
    initial: Iterable[Hashable],
    ok: Iterable[Hashable] = (),
    abort: Iterable[Hashable] = (),
    domains: Mapping[str, Sequence[Value]] | None = None,
    ticks: Iterable[tuple[Hashable, Hashable]] = (),
    bindings: Mapping[Hashable, Mapping[str, Value]] | None = None,
    name: str = "",
) -> PortAutomaton:
    """A port automaton from Python data.

    ``transitions`` are ``(source, target)`` internal steps or ``(source, target, reads,
    writes)`` with reads/writes as ``{port: value}``.

    >>> pa = automaton(["a"], [], [("s", "t", {"a": 1}, {})], initial=["s"], ok=["t"])
    >>> [(t.source, t.target, t.reads) for t in pa.transitions]
    [('s', 't', (('a', 1),))]
    """
    trans = []
    for item in transitions:
        if len(item) == 2:
            trans.append(Transition(item[0], item[1]))
        else:
            s, t, reads, writes = item
            trans.append(Transition(s, t, tuple(sorted(reads.items())),
                                    tuple(sorted(writes.items()))))
    doms = domains or {}
    ports = (*inputs, *outputs)
    return PortAutomaton(
        tuple(inputs), tuple(outputs),
        tuple((p, tuple(doms.get(p, (0, 1)))) for p in ports),
        tuple(initial), frozenset(ok), frozenset(abort), tuple(trans), tuple(ticks),
        {q: tuple(sorted(b.items())) for q, b in (bindings or {}).items()}, name)


def _doms(ports: Sequence[str], domains: Mapping[str, Sequence[Value]] | None
          ) -> tuple[tuple[str, tuple[Value, ...]], ...]:
    d = domains or {}
    return tuple((p, tuple(d.get(p, (0, 1)))) for p in ports)


def primitive(name: str, *, port: str | None = None, value: Value | None = None,
              result: str | None = None, delay: float = 0, timed: bool = True,
              domains: Mapping[str, Sequence[Value]] | None = None) -> PortAutomaton:
    """The automaton of a primitive: ``NULL``/``STOP``, ``ABORT``, ``INF``, ``IN`` (port,
    result), ``OUT`` (port, value), ``DELAY`` (delay, timed), ``RAN``."""
    end = "end"
    if name in ("NULL", "STOP") or (name == "DELAY" and delay <= 0):
        return PortAutomaton((), (), (), (end,), frozenset({end}), frozenset(), ())
    if name == "ABORT":
        return PortAutomaton((), (), (), (end,), frozenset(), frozenset({end}), ())
    if name == "INF":
        return PortAutomaton((), (), (), ("inf",), frozenset(), frozenset(), ())
    if name == "RAN":
        return PortAutomaton((), (), (), ("ran",), frozenset({end}), frozenset(),
                             (Transition("ran", end, urgent=False),))
    if name == "IN":
        assert port is not None
        dom = _doms([port], domains)
        trans = tuple(Transition("in", (end, v), reads=((port, v),)) for v in dom[0][1])
        ends = frozenset((end, v) for v in dom[0][1])
        binds: dict[Hashable, Binds] = (
            {(end, v): ((result, v),) for v in dom[0][1]} if result else {})
        return PortAutomaton((port,), (), dom, ("in",), ends, frozenset(), trans,
                             bindings=binds)
    if name == "OUT":
        assert port is not None and value is not None
        return PortAutomaton((), (port,), _doms([port], domains), ("out",), frozenset({end}),
                             frozenset(), (Transition("out", end, writes=((port, value),)),))
    if name == "DELAY":
        if not timed:
            return PortAutomaton((), (), (), ("wait",), frozenset({end}), frozenset(),
                                 (Transition("wait", end, urgent=False),))
        n = math.ceil(delay)
        ticks = tuple((("left", k), ("left", k - 1) if k > 1 else end) for k in range(n, 0, -1))
        return PortAutomaton((), (), (), (("left", n),), frozenset({end}), frozenset(), (),
                             ticks)
    raise ValueError(f"no explicit automaton for primitive {name!r}")


def abstract(inputs: Sequence[str], outputs: Sequence[str],
             domains: Mapping[str, Sequence[Value]] | None = None,
             results: Sequence[tuple[str, Sequence[Value]]] = ()) -> PortAutomaton:
    """A basic schema with no automaton: any behaviour over its ports (all lazy)."""
    doms = _doms([*inputs, *outputs], domains)
    dmap = dict(doms)
    names = [r for r, _ in results]
    choices = list(itertools.product(*(tuple(v) for _, v in results)))
    trans: list[Transition] = []
    ok: set[Hashable] = set()
    abort: set[Hashable] = set()
    bindings: dict[Hashable, Binds] = {}
    for c in choices:
        run = ("run", c)
        binds = tuple(sorted(zip(names, c, strict=True)))
        ok.add(("ok", c))
        abort.add(("abort", c))
        bindings[("ok", c)] = binds
        bindings[("abort", c)] = binds
        bindings[run] = binds
        trans.append(Transition(run, ("ok", c), urgent=False))
        trans.append(Transition(run, ("abort", c), urgent=False))
        for p in inputs:
            for v in dmap[p]:
                trans.append(Transition(run, run, reads=((p, v),), urgent=False))
        for p in outputs:
            for v in dmap[p]:
                trans.append(Transition(run, run, writes=((p, v),), urgent=False))
    return PortAutomaton(tuple(inputs), tuple(outputs), doms,
                         tuple(("run", c) for c in choices), frozenset(ok), frozenset(abort),
                         tuple(trans), bindings=bindings)


def from_automaton(decl: A.AutomatonDecl, args: Mapping[str, Value] | None = None,
                   port_map: Mapping[str, str] | None = None,
                   result_names: Sequence[str] | None = None,
                   domains: Mapping[str, Sequence[Value]] | None = None,
                   timed: bool = True) -> PortAutomaton:
    """Expand an ``automaton`` block into an explicit port automaton.

    States are ``(name, args, results)``; ``args`` gives the schema's parameter values,
    ``port_map`` renames its declared ports, ``result_names`` names its results as the
    instance binds them (None: the declared names; an empty sequence: bind nothing, as
    an instance without ``<...>``).  An expression that fails makes its transition go to
    an abort end (the SI aborts).  Untimed, ``tick`` transitions become lazy internal
    steps (they may happen after any number of other steps, like DELAY).
    """
    head = decl.head
    pm = dict(port_map or {})
    params = dict(args or {})
    ins = tuple(pm.get(p, p) for p in head.ins or ())
    outs = tuple(pm.get(p, p) for p in head.outs or ())
    doms = _doms([*ins, *outs], domains)
    dmap = dict(doms)
    declared = head.result_names
    rnames = declared if result_names is None else tuple(result_names)
    finals: dict[str, str] = {}
    initial_ref: A.StateRef | None = None
    by_source: dict[str, list[A.AutoTransition]] = {}
    for item in decl.items:
        if isinstance(item, A.AutoInitial):
            initial_ref = item.state
        elif isinstance(item, A.AutoFinal):
            for s in item.states:
                finals[s] = item.kind
        else:
            by_source.setdefault(item.source.name, []).append(item)
    index = {r: i for i, r in enumerate(declared)}
    crash: Hashable = ("<error>",)

    def binds_of(results: tuple[Value | None, ...]) -> Binds:
        return tuple(sorted((n, v) for n, v in zip(rnames, results, strict=False)
                            if v is not None))

    ok: set[Hashable] = set()
    abort: set[Hashable] = {crash}
    bindings: dict[Hashable, Binds] = {}
    trans: list[Transition] = []
    ticks: list[tuple[Hashable, Hashable]] = []
    empty: tuple[Value | None, ...] = (None,) * len(declared)
    if initial_ref is None:
        raise ValueError(f"automaton {head.name} has no initial state")
    start: Hashable = (initial_ref.name, tuple(evaluate(a, params) for a in initial_ref.args),
                       empty)
    todo: list[Any] = [start]
    seen = {start}
    while todo:
        state = todo.pop()
        name, sargs, results = state
        bindings[state] = binds_of(results)
        kind = finals.get(name)
        if kind is not None:
            (ok if kind == "ok" else abort).add(state)
            continue
        for item in by_source.get(name, ()):
            if len(item.source.params) != len(sargs):
                continue
            env: dict[str, Value] = dict(params)
            env.update(zip(item.source.params, sargs, strict=True))
            reads = [a for a in item.actions if isinstance(a, A.ReadAction)]
            is_tick = any(isinstance(a, A.TickAction) for a in item.actions)
            try:
                if item.guard is not None and evaluate(item.guard, env) is not True:
                    continue
            except RSRuntimeError:
                trans.append(Transition(state, crash))
                continue
            options: list[list[tuple[str, Value]]] = [[]]
            for r in reads:
                port = pm.get(r.port, r.port)
                if r.var is None:
                    assert r.value is not None
                    vals: Sequence[Value] = [evaluate(r.value, env)]
                else:
                    vals = dmap.get(port, (0, 1))
                options = [[*o, (port, v)] for o in options for v in vals]
            for chosen in options:
                local = dict(env)
                for r, (_, v) in zip(reads, chosen, strict=True):
                    if r.var is not None:
                        local[r.var] = v
                try:
                    writes = tuple((pm.get(a.port, a.port), evaluate(a.value, local))
                                   for a in item.actions if isinstance(a, A.WriteAction))
                    new_results = list(results)
                    for a in item.actions:
                        if isinstance(a, A.SetAction) and a.name in index:
                            new_results[index[a.name]] = evaluate(a.value, local)
                    target: Hashable = (item.target.name,
                                        tuple(evaluate(e, local) for e in item.target.args),
                                        tuple(new_results))
                except RSRuntimeError:
                    target = crash
                    writes = ()
                if is_tick and timed:
                    ticks.append((state, target))
                elif is_tick:
                    trans.append(Transition(state, target, urgent=False))
                else:
                    trans.append(Transition(state, target, tuple(chosen), writes))
                if target != crash and target not in seen:
                    if len(seen) >= MAX_AUTOMATON_STATES:
                        raise ValueError(f"automaton {head.name} has more than "
                                         f"{MAX_AUTOMATON_STATES} states for these values")
                    seen.add(target)
                    todo.append(target)
    return PortAutomaton(ins, outs, doms, (start,), frozenset(ok), frozenset(abort),
                         tuple(trans), tuple(ticks), bindings, head.name)
