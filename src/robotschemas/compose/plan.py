"""Compositional minimisation of a plan: bottom-up over its assemblages and networks.

An assemblage hides its inside, so its meaning can be built from its components' meanings:
each component is explored alone (an *open* system, :mod:`.open_lts`), minimised, and
composed with its siblings two at a time (:mod:`.product`), minimising after every step
(:mod:`.reduce`); only then is the next level up built.  A component that is itself an
assemblage or a network, or an instance of a definition whose body is one, is built the
same way first.

What is composed, and what is explored whole
    A network or an assemblage (after any chain of instances of non-recursive
    definitions) is taken apart unless one of these holds, in which case it is explored
    whole, as the explorer does, and the reason is kept in
    :attr:`CompositionalExploration.notes`: its components share subterms (a Definition 7
    scope), an ``EXISTS`` inside looks at the siblings, two components share one slot (a
    merged port), or a connection joins two ports of one component.  ``##`` and ``#``
    (which kill) and sequential operators are always explored whole.

The order of composition (a heuristic)
    Among the parts of one composition, the pair joined next is the one whose product
    *completes* the most connection groups (a group is complete when its source and all
    its targets are in the pair: its transfers become internal steps and its ports
    disappear); then the one sharing the most groups at all; then the one with the
    smallest product of state counts; the earliest pair on a tie.  So a chain of relays
    is joined as a balanced tree (neighbours first, the smallest pairs first), and a hub
    with identical workers absorbs one worker at a time, each hidden completely when it
    joins, so that the workers' states merge by symmetry.  The heuristic only looks at
    the wiring and the sizes: a hub split into two parts that no connection joins (a
    dispatcher and a collector) is joined last, after the workers; keep such a hub in
    one definition.

The values on connections
    A component explored alone is offered, on a connected input, every value its
    sources can write (found from their LTSs, again until nothing new appears) and, on
    an exposed input, the domain the level above gives it (at the root: the port's
    declared domain, as the explorer uses).

Examples
--------
>>> from robotschemas.compose.plan import compose_text
>>> text = "port x0, x1, x2\\nRelay(a)(b) = IN[a]<v> :; OUT[b, v]\\n" \\
...        "P = [Relay(x0)(x1) as r0, Relay(x1)(x2) as r1] expose { r0.x0 as x0, r1.x2 as x2 }"
>>> r = compose_text(text, "P", timed=False)
>>> r.lts.num_states, r.complete, r.notes
(127, True, [])
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .._limits import deep_recursion
from ..errors import RSRuntimeError, RSValueError, Span
from ..expressions import Value, evaluate
from ..semantics.compile import Compiler
from ..semantics.core import Ctx, Node, State
from ..semantics.explore import Exploration, explore
from ..semantics.lower import Conc, Inst, Leaf, Lowered
from ..semantics.lts import LTS, RUNNING
from ..syntax import ast as A
from ..syntax.model import Model
from .open_lts import (
    TAU_ACTION,
    TICK_ACTION,
    Action,
    NotCompositional,
    Open,
    ValueSet,
    from_exploration,
    relabel,
    restrict_open,
    value_set,
)
from .product import Wiring, product
from .reduce import reduce_open

#: how often the parts of one composition are explored again because a source writes
#: values its targets were not offered (a counter in a loop, v + 1 each round, would
#: never settle; such a composition is explored whole)
MAX_VALUE_ROUNDS = 16

__all__ = ["MAX_VALUE_ROUNDS", "CompositionalExploration", "Step", "close", "compose_text",
           "compositional", "finish"]


@dataclass(frozen=True)
class Step:
    """One product: the parts' sizes, the product's and the minimised one's."""

    what: str
    left: int
    right: int
    states: int
    transitions: int
    reduced: int


@dataclass
class CompositionalExploration(Exploration):
    """What :func:`compositional` found: the minimised LTS (as an :class:`Exploration`
    whose states are classes of states), with how it was built."""

    notes: list[str] = field(default_factory=list)
    steps: list[Step] = field(default_factory=list)
    leaves: list[tuple[str, int]] = field(default_factory=list)
    describer: Any = None

    def describe(self, state: int) -> str:
        return str(self.describer(state)) if self.describer is not None else f"s{state}"

    @property
    def largest(self) -> int:
        """The most states any one exploration or product had."""
        return max([s.states for s in self.steps] + [n for _, n in self.leaves] + [0])


class _Bound(Node):
    """A node started in a given environment (a component of a definition's body)."""

    def __init__(self, inner: Node, env: Mapping[str, Value]) -> None:
        self.inner = inner
        self.env = dict(env)
        self.ins, self.outs = inner.ins, inner.outs

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        return self.inner.start(self.env, ctx)


def _decomposable(n: Lowered, low: Any) -> bool:
    """Whether ``n`` is, through instances of plain definitions, a network or an
    assemblage (only those are taken apart)."""
    seen = 0
    while isinstance(n, Inst) and n.kind in ("defined", "restriction") and seen < 1000:
        if n.recursive or n.tracked:
            return False
        n = low.body(n.schema)
        seen += 1
    return isinstance(n, Conc) and n.kind in ("net", "asm")


def _uses_exists(n: Lowered, low: Any) -> bool:
    return any(isinstance(p, Leaf) and p.prim in ("EXISTS", "LOCATE")
               for p in low.reachable(n))


class _Builder:
    def __init__(self, model: Model, compiler: Compiler, timed: bool, equivalence: str,
                 bounds: dict[str, Any]) -> None:
        self.model, self.compiler, self.timed = model, compiler, timed
        self.low = compiler.lowering
        self.equivalence = equivalence
        self.bounds = bounds
        self.problems: dict[str, Span] = {}
        self.reasons: list[str] = []
        self.notes: list[str] = []
        self.steps: list[Step] = []
        self.leaves: list[tuple[str, int]] = []

    def reduce(self, o: Open, ready: bool) -> Open:
        return reduce_open(o, self.equivalence, ready=ready and self.timed)

    # --------------------------------------------------------------- dispatch
    def build(self, n: Lowered, env: Mapping[str, Value],
              domains: Mapping[str, tuple[Value, ...]], last: bool = True) -> Open:
        """The open LTS of ``n`` (its inputs offered ``domains``), minimised unless
        ``last`` is false (the root minimises once more anyway)."""
        if _decomposable(n, self.low):
            try:
                if isinstance(n, Inst):
                    return self._instance(n, env, domains, last)
                assert isinstance(n, Conc)
                return self._concurrent(n, env, domains, last)
            except NotCompositional as e:
                self.notes.append(f"{_text(n)}: explored whole: {e}")
        o = self._leaf(n, env, domains)
        return self.reduce(o, True) if last else o

    def _leaf(self, n: Lowered, env: Mapping[str, Value],
              domains: Mapping[str, tuple[Value, ...]]) -> Open:
        node = self.compiler.build(n, {})
        doms = {p: tuple(domains.get(p, self.model.domain(p))) for p in node.ins}
        model = replace(self.model, port_domains={**self.model.port_domains, **doms})
        exp = explore(_Bound(node, env), model, timed=self.timed,
                      compiler=self.compiler, **self.bounds)
        for message, span in exp.problems:
            self.problems.setdefault(message, span)
        if not exp.complete and exp.reason and exp.reason not in self.reasons:
            self.reasons.append(exp.reason)
        self.leaves.append((_text(n), exp.lts.num_states))
        return from_exploration(exp, node.ins, node.outs, doms, self.timed)

    # -------------------------------------------------------------- instances
    def _instance(self, n: Inst, env: Mapping[str, Value],
                  domains: Mapping[str, tuple[Value, ...]], last: bool) -> Open:
        ports = dict(n.port_map)  # declared port -> the name used here
        if len(set(ports.values())) != len(ports):
            raise NotCompositional("two of its ports are given one name")
        try:
            body_env = dict(self.compiler.base_env)
            body_env.update((p, evaluate(a, env)) for p, a in zip(n.params, n.args,
                                                                   strict=True))
        except RSRuntimeError as e:
            raise NotCompositional(f"its arguments cannot be evaluated ({e.message})") \
                from None
        body = self.low.body(n.schema)
        inner = self.build(body, body_env, {d: domains[a] for d, a in ports.items()
                                            if a in domains}, last)
        mapping: list[Action | None] = []
        for a in inner.actions:
            if a.kind in ("in", "out"):
                a = Action(a.kind, ports.get(a.port, a.port), a.value)
            mapping.append(a)
        outputs = {ports.get(p, p): v for p, v in inner.outputs.items()}
        return relabel(inner, mapping, outputs)

    # ------------------------------------------------------------ compositions
    def _concurrent(self, n: Conc, env: Mapping[str, Value],
                    domains: Mapping[str, tuple[Value, ...]], last: bool) -> Open:
        if n.scope is not None:
            raise NotCompositional("its components share subterms (Definition 7)")
        if n.scope_exists or _uses_exists(n, self.low):
            raise NotCompositional("an EXISTS inside looks at the siblings")
        roles, wiring, sources = _wiring(n)
        k = len(n.comps)
        doms: list[dict[str, ValueSet]] = []
        for i in range(k):
            d: dict[str, ValueSet] = {}
            for p, role in roles[i].items():
                if role[0] == "ext" and role[2] == "in":
                    d[p] = value_set(domains.get(role[1], self.model.domain(role[1])))
                elif role[0] == "dst":
                    d[p] = value_set(self.model.domain(p))
                elif role[0] == "hidden" and role[2] == "in":
                    d[p] = {}
            doms.append(d)
        opens: list[Open | None] = [None] * k
        todo = set(range(k))
        rounds = 0
        while todo:  # the values on connections: until no source writes a new one
            rounds += 1
            if rounds > MAX_VALUE_ROUNDS:
                raise NotCompositional(f"the values on its connections still grow after "
                                       f"{MAX_VALUE_ROUNDS} rounds")
            for i in sorted(todo):
                opens[i] = self.build(n.comps[i], env,
                                      {p: tuple(v.values()) for p, v in doms[i].items()})
            todo = set()
            for g, (ci, port) in sources.items():
                made = opens[ci].outputs.get(port, {})  # type: ignore[union-attr]
                for cj, target in _targets(roles, g):
                    have = doms[cj][target]
                    new = value_set([*have.values(), *made.values()])
                    if len(new) != len(have):
                        doms[cj][target] = new
                        todo.add(cj)
        parts = [self._translated(opens[i], roles[i], n.hide)  # type: ignore[arg-type]
                 for i in range(k)]
        members = [frozenset({i}) for i in range(k)]
        while len(parts) > 1:
            a, b = _pick(parts, members, wiring)
            x, y = parts[a], parts[b]
            joined = product(x, members[a], y, members[b], wiring, timed=self.timed,
                             max_states=self.bounds["max_states"])
            if not joined.lts.complete:
                self.reasons.append(f"the state bound ({self.bounds['max_states']} "
                                    "states) was reached in a product")
            final = len(parts) == 2
            small = finish(joined, self.timed) if final else self.reduce(joined, True)
            if final and last:
                small = self.reduce(small, True)
            self.steps.append(Step(_text(n), x.num_states, y.num_states, joined.num_states,
                                   joined.lts.num_transitions, small.num_states))
            parts = [p for i, p in enumerate(parts) if i not in (a, b)] + [small]
            members = [m for i, m in enumerate(members) if i not in (a, b)] + [
                members[a] | members[b]]
        if k == 1:
            parts[0] = finish(parts[0], self.timed)
            if last:
                parts[0] = self.reduce(parts[0], True)
        return parts[0]

    def _translated(self, o: Open, roles: Mapping[str, tuple[Any, ...]], hide: bool) -> Open:
        """A component's labels as its composition sees them (module doc of
        :mod:`.product`), minimised again (hiding makes more steps internal)."""
        mapping: list[Action | None] = []
        for a in o.actions:
            if a.kind in ("in", "out"):
                role = roles[a.port]
                if role[0] == "ext":
                    mapping.append(Action(a.kind, role[1], a.value))
                elif role[0] in ("src", "dst"):
                    mapping.append(Action("sync", "", a.value, role[1]))
                else:
                    mapping.append(None)  # a hidden port nobody connects: blocked
            elif a.kind == "vis" and hide:
                mapping.append(TAU_ACTION)
            else:
                mapping.append(a)
        outputs = {roles[p][1]: v for p, v in o.outputs.items() if roles[p][0] == "ext"}
        return self.reduce(relabel(o, mapping, outputs), True)


def _wiring(n: Conc) -> tuple[list[dict[str, tuple[Any, ...]]], Wiring,
                              dict[int, tuple[int, str]]]:
    """Each component port's role: ``("ext", outer name, in|out)``, ``("src",
    {group})``, ``("dst", groups)`` or ``("hidden", "", in|out)``; the groups' members;
    each group's source (component, port)."""
    slot_of: dict[int, list[tuple[int, str]]] = {}
    outer_use: dict[str, int] = {}
    for i, m in enumerate(n.maps):
        for p, own, outer in m:
            if own >= 0:
                slot_of.setdefault(own, []).append((i, p))
            else:
                outer_use[outer] = outer_use.get(outer, 0) + 1
    for outer, uses in outer_use.items():
        if uses > 1:
            raise NotCompositional(f"its components share the port {outer}")
    for own, users in slot_of.items():
        if len(users) > 1:
            raise NotCompositional(f"its components share the slot {n.slot_names[own]}")
    participants: dict[int, frozenset[int]] = {}
    names: dict[int, str] = {}
    source: dict[int, int] = {}
    target_groups: dict[int, set[int]] = {}
    sources: dict[int, tuple[int, str]] = {}
    for g, (name, src, targets) in enumerate(n.groups):
        who = [slot_of[src][0][0], *(slot_of[t][0][0] for t in targets)]
        if len(set(who)) != len(who):
            raise NotCompositional("a connection joins two ports of one component")
        participants[g] = frozenset(who)
        names[g] = name
        source[src] = g
        sources[g] = slot_of[src][0]
        for t in targets:
            target_groups.setdefault(t, set()).add(g)
    ins_of = [set(_comp_ins(n, i)) for i in range(len(n.comps))]
    roles: list[dict[str, tuple[Any, ...]]] = []
    for i, m in enumerate(n.maps):
        r: dict[str, tuple[Any, ...]] = {}
        for p, own, outer in m:
            way = "in" if p in ins_of[i] else "out"
            if own < 0:
                r[p] = ("ext", outer, way)
            elif own in source:
                r[p] = ("src", frozenset({source[own]}))
            elif own in target_groups:
                r[p] = ("dst", frozenset(target_groups[own]))
            else:
                r[p] = ("hidden", "", way)
        roles.append(r)
    return roles, Wiring(participants, names, n.hide), sources


def _comp_ins(n: Conc, i: int) -> tuple[str, ...]:
    c = n.comps[i]
    return c.ins


def _targets(roles: Sequence[Mapping[str, tuple[Any, ...]]], g: int
             ) -> list[tuple[int, str]]:
    return [(j, p) for j, r in enumerate(roles) for p, role in r.items()
            if role[0] == "dst" and g in role[1]]


def _pick(parts: Sequence[Open], members: Sequence[frozenset[int]], wiring: Wiring
          ) -> tuple[int, int]:
    """The next pair to join (module doc: the order of composition)."""
    best: tuple[Any, ...] | None = None
    pick = (0, 1)
    for a in range(len(parts)):
        for b in range(a + 1, len(parts)):
            both = members[a] | members[b]
            complete = shared = 0
            for who in wiring.participants.values():
                if who & members[a] and who & members[b]:
                    shared += 1
                    complete += who <= both
            key = (-complete, -shared, parts[a].num_states * parts[b].num_states, a, b)
            if best is None or key < best:
                best, pick = key, (a, b)
    return pick


def finish(o: Open, timed: bool) -> Open:
    """A whole composition: once every part has ended, it has ended; it then takes no
    step, only the environment's moves on its exposed ports, and time passes over it
    (``tick`` self-loops in timed mode, the invariant of :class:`Open`)."""
    lts = o.lts
    kind = np.asarray([a.kind for a in o.actions] + ["none"])
    ended = lts.status[lts.src] != RUNNING
    keep = ~ended | np.isin(kind[lts.lab], ("in", "out", "mark"))
    out = o
    if timed:
        actions = list(o.actions)
        if TICK_ACTION not in actions:
            actions.append(TICK_ACTION)
        tick = actions.index(TICK_ACTION)
        ends = np.flatnonzero(lts.status != RUNNING)
        keep = keep & ~(ended & (lts.lab == tick))
        src = np.concatenate([lts.src[keep], ends])
        lab = np.concatenate([lts.lab[keep], np.full(ends.shape[0], tick, dtype=np.int64)])
        dst = np.concatenate([lts.dst[keep], ends])
        moved = LTS(tuple(a.text for a in actions), lts.initial, lts.status, src, lab, dst,
                    lts.complete)
        out = Open(moved, tuple(actions), o.initials, o.many, o.outputs, o.describe)
        return restrict_open(out)
    return restrict_open(out, keep)


def close(o: Open, equivalence: str, timed: bool) -> tuple[Open, set[int]]:
    """The plan's root: an ended plan takes no input and lets no time pass (its
    outputs can still be read); several ways to be created lead from a pseudo-state by
    ``tau``; minimised without ready sets (no move at the root waits for a partner).
    Returns the result and its states that a bound kept from being expanded."""
    lts = o.lts
    ended = lts.status[lts.src] != RUNNING
    kind = np.asarray([a.kind for a in o.actions])
    keep = ~(ended & np.isin(kind[lts.lab], ("in", "tick"))) if lts.lab.size else \
        np.zeros(0, dtype=np.bool_)
    o = restrict_open(o, keep)
    if o.many:
        lts = o.lts
        n = lts.num_states
        actions = list(o.actions)
        if TAU_ACTION not in actions:
            actions.append(TAU_ACTION)
        tau = actions.index(TAU_ACTION)
        k = o.initials.shape[0]
        created = LTS(tuple(a.text for a in actions), n,
                      np.concatenate([lts.status, np.zeros(1, dtype=np.int8)]),
                      np.concatenate([lts.src, np.full(k, n, dtype=np.int64)]),
                      np.concatenate([lts.lab, np.full(k, tau, dtype=np.int64)]),
                      np.concatenate([lts.dst, o.initials]), lts.complete)
        inner = o.describe
        o = Open(created, tuple(actions), np.array([n], dtype=np.int64), True, o.outputs,
                 lambda s: "(being created)" if s == n else inner(s))
    o = reduce_open(o, equivalence, ready=False)
    lts = o.lts
    marks = [i for i, a in enumerate(o.actions) if a.kind == "mark"]
    frontier: set[int] = set()
    if marks:
        m = np.isin(lts.lab, marks)
        frontier = set(lts.src[m].tolist())
        o = restrict_open(o, ~m)
    return o, frontier


def compositional(model: Model, term: A.Term, *, timed: bool = True,
                  max_states: int = 200_000, max_live: int | None = 1_000,
                  max_transitions: int | None = 20_000_000,
                  equivalence: str = "branching",
                  compiler: Compiler | None = None) -> CompositionalExploration:
    """The LTS of ``term``, built compositionally and minimised (module doc).

    ``equivalence`` is ``"branching"`` (divergence-preserving branching bisimilarity,
    with ready sets below the root in timed mode: the result is the minimal LTS of the
    plan modulo divergence-preserving branching bisimilarity) or ``"strong"`` (every
    step minimises modulo strong bisimilarity). The bounds apply to every exploration
    and every product one by one; reaching one makes the result incomplete.
    """
    if max_states < 1:
        raise RSValueError("max_states must be at least 1")
    began = time.perf_counter()
    compiler = compiler or Compiler(model)
    root = compiler.lowering.lower(term)
    bounds = {"max_states": max_states, "max_live": max_live,
              "max_transitions": max_transitions}
    b = _Builder(model, compiler, timed, equivalence, bounds)
    if not _decomposable(root, compiler.lowering):
        b.notes.append("the plan is not an assemblage or a network: explored whole")
    with deep_recursion():
        o = b.build(root, dict(compiler.base_env),
                    {p: tuple(model.domain(p)) for p in root.ins}, last=False)
        result, frontier = close(o, equivalence, timed)
    complete = not b.reasons and result.lts.complete
    lts = result.lts
    final = LTS(lts.labels, lts.initial, lts.status, lts.src, lts.lab, lts.dst, complete)
    reason = "; ".join(b.reasons) if b.reasons else None
    return CompositionalExploration(
        final, complete, reason, list(b.problems.items()), [], tuple(root.ins + root.outs),
        time.perf_counter() - began, frontier, notes=b.notes, steps=b.steps,
        leaves=b.leaves, describer=result.describe)


def compose_text(text: str, target: str, **options: Any) -> CompositionalExploration:
    """:func:`compositional` of definition ``target`` (or a term) of program ``text``."""
    from ..loader import parse_text, resolve_target

    program = parse_text(text)
    name = target if target.isidentifier() else None
    model, term = resolve_target(program, name, None if name else target)
    return compositional(model, term, **options)


def _text(n: Lowered) -> str:
    return getattr(n, "text", "") or type(n).__name__
