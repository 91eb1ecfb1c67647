"""The paper's constructions on explicit port automata (sections 1, 2 and 6).

* :func:`network` — the network automaton of Definition 4: the product of the
  components' states and the slots of their connected ports, with the connection map of
  docs/semantics.md section 4 (by name by default; fan-out copies to every target in one
  step, fan-in lets any full producer transfer; unconnected same-named ports merge).
* :func:`hide` — assemblage hiding and renaming (``[ ]_e``).
* :func:`sequential` — ``;||``: behaves like P until P ends, then like Q started from an
  initial state (each end state of P is identified with an initial state of Q: starting
  takes no step; our reading of the third case of delta^T, docs/design.md section 7).
* :func:`precondition` — ``:||`` with a parameterization function (Definitions 5-6):
  an ok end of P selects the Q instance (and its initial state) from P's bindings; an
  abort end of P is an abort end of the whole.
* :func:`transcondition` — ``#||``: like the network of P and Q, but when P enters an end
  state the whole ends with P's status and Q is forced to abort.
* :func:`bitranscondition` — ``#``: either ending ends the whole.

End states of composites are canonical ``("end", status, bindings)``.

Examples
--------
>>> from .build import primitive
>>> out = primitive("OUT", port="x", value=1)
>>> inp = primitive("IN", port="x", result="v")
>>> net = network([out, inp])
>>> net.inputs, net.outputs, sorted({t.label for t in net.transitions})
((), (), ['tau', 'x.1'])
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import Any

from ..expressions import Value, format_value
from ..syntax.interface import Interface, Wiring, wire
from .pa import Binds, PortAutomaton, Transition

__all__ = ["bitranscondition", "hide", "network", "precondition", "sequential",
           "transcondition"]

OK_, ABORT_ = "ok", "abort"


def _merge(a: Binds, b: Binds) -> Binds:
    d = dict(a)
    d.update(b)
    return tuple(sorted(d.items()))


def _domains(pas: Sequence[PortAutomaton], ports: Sequence[str]
             ) -> tuple[tuple[str, tuple[Value, ...]], ...]:
    found: dict[str, tuple[Value, ...]] = {}
    for pa in pas:
        for p, values in pa.domains:
            found.setdefault(p, values)
    return tuple((p, found.get(p, (0, 1))) for p in ports)


def _end(status: str, binds: Binds) -> Hashable:
    return ("end", status, binds)


# ------------------------------------------------------------------ products

EndRule = Callable[[Sequence[PortAutomaton], tuple[Hashable, ...], frozenset[int]],
                   str | None]


def _network_end(pas: Sequence[PortAutomaton], qs: tuple[Hashable, ...],
                 now: frozenset[int]) -> str | None:
    if all(q in pa.final for pa, q in zip(pas, qs, strict=True)):
        return OK_ if all(q in pa.ok for pa, q in zip(pas, qs, strict=True)) else ABORT_
    return None


def _trans_end(pas: Sequence[PortAutomaton], qs: tuple[Hashable, ...],
               now: frozenset[int]) -> str | None:
    if qs[0] in pas[0].final:
        return OK_ if qs[0] in pas[0].ok else ABORT_
    return None


def _bitrans_end(pas: Sequence[PortAutomaton], qs: tuple[Hashable, ...],
                 now: frozenset[int]) -> str | None:
    if not now:
        return None
    return OK_ if all(qs[i] in pas[i].ok for i in now) else ABORT_


def _product(pas: Sequence[PortAutomaton], wiring: Wiring, rule: EndRule,
             name: str) -> PortAutomaton:
    """The reachable product of ``pas`` with the slots of their connected ports."""
    slot_of: dict[tuple[int, str], int] = {}
    for g in wiring.groups:
        for at in (g.source, *g.targets):
            slot_of.setdefault(at, len(slot_of))
    groups = [(g.name, slot_of[g.source], tuple(slot_of[t] for t in g.targets))
              for g in wiring.groups]
    ext: dict[tuple[int, str], str] = {}
    for n, ats in (*wiring.ext_ins.items(), *wiring.ext_outs.items()):
        for at in ats:
            ext[at] = n
    inputs, outputs = tuple(wiring.ext_ins), tuple(wiring.ext_outs)
    empty: tuple[Value | None, ...] = (None,) * len(slot_of)

    def binds_of(qs: tuple[Hashable, ...]) -> Binds:
        out: Binds = ()
        for pa, q in zip(pas, qs, strict=True):
            out = _merge(out, pa.binds(q))
        return out

    def settle(qs: tuple[Hashable, ...], slots: tuple[Value | None, ...],
               before: tuple[Hashable, ...] | None) -> Hashable:
        now = frozenset(i for i, (pa, q) in enumerate(zip(pas, qs, strict=True))
                        if q in pa.final and (before is None or before[i] not in pa.final))
        status = rule(pas, qs, now)
        if status is not None:
            return _end(status, binds_of(qs))
        return ("net", qs, slots)

    initial: list[tuple[Hashable, ...]] = [()]
    for pa in pas:
        initial = [(*o, q) for o in initial for q in pa.initial]
    starts = [settle(qs, empty, None) for qs in initial]
    trans: list[Transition] = []
    ticks: list[tuple[Hashable, Hashable]] = []
    ok: set[Hashable] = set()
    abort: set[Hashable] = set()
    bindings: dict[Hashable, Binds] = {}
    todo = list(dict.fromkeys(starts))
    seen = set(todo)

    def visit(target: Hashable) -> None:
        if target not in seen:
            seen.add(target)
            todo.append(target)

    while todo:
        state: Any = todo.pop()
        if state[0] == "end":
            (ok if state[1] == OK_ else abort).add(state)
            bindings[state] = state[2]
            continue
        qs: tuple[Hashable, ...] = state[1]
        slots: tuple[Value | None, ...] = state[2]
        bindings[state] = binds_of(qs)
        for i, (pa, q) in enumerate(zip(pas, qs, strict=True)):
            if q in pa.final:
                continue
            for t in pa.outgoing.get(q, ()):
                ls = list(slots)
                reads: list[tuple[str, Value]] = []
                writes: list[tuple[str, Value]] = []
                possible = True
                for p, v in t.reads:
                    k = slot_of.get((i, p))
                    if k is None:
                        reads.append((ext[(i, p)], v))
                    elif ls[k] is None or ls[k] != v:
                        possible = False
                    else:
                        ls[k] = None
                for p, v in t.writes:
                    k = slot_of.get((i, p))
                    if k is None:
                        writes.append((ext[(i, p)], v))
                    elif ls[k] is not None:
                        possible = False
                    else:
                        ls[k] = v
                if not possible:
                    continue
                qs2 = (*qs[:i], t.target, *qs[i + 1:])
                target = settle(qs2, tuple(ls), qs)
                trans.append(Transition(state, target, tuple(reads), tuple(writes), t.label,
                                        t.urgent))
                visit(target)
        for gname, src, targets in groups:
            sent = slots[src]
            if sent is None or any(slots[k] is not None for k in targets):
                continue
            ls = list(slots)
            ls[src] = None
            for k in targets:
                ls[k] = sent
            target = ("net", qs, tuple(ls))
            trans.append(Transition(state, target, label=f"{gname}.{format_value(sent)}"))
            visit(target)
        options: list[tuple[Hashable, ...]] = [()]
        for pa, q in zip(pas, qs, strict=True):
            nexts = [q] if q in pa.final else pa.tick_map.get(q, [q])
            options = [(*o, n) for o in options for n in nexts]
        tick_targets = [settle(qs2, slots, qs) for qs2 in options]
        if any(t != state for t in tick_targets):  # else: time passes, nothing changes
            for target in dict.fromkeys(tick_targets):
                ticks.append((state, target))
                visit(target)
    return PortAutomaton(inputs, outputs, _domains(pas, (*inputs, *outputs)),
                         tuple(dict.fromkeys(starts)), frozenset(ok), frozenset(abort),
                         tuple(trans), tuple(ticks), bindings, name)


def _wiring(pas: Sequence[PortAutomaton], wiring: Wiring | None) -> Wiring:
    if wiring is not None:
        return wiring
    return wire([Interface(pa.inputs, pa.outputs) for pa in pas])


def network(pas: Sequence[PortAutomaton], wiring: Wiring | None = None,
            name: str = "") -> PortAutomaton:
    """Definition 4's network automaton; ``wiring`` defaults to connection by name."""
    return _product(pas, _wiring(pas, wiring), _network_end, name)


def transcondition(p: PortAutomaton, q: PortAutomaton, name: str = "") -> PortAutomaton:
    """``P #|| Q`` (the paper's ``P ## Q``): P's end ends the whole, Q is forced to abort."""
    return _product([p, q], _wiring([p, q], None), _trans_end, name)


def bitranscondition(p: PortAutomaton, q: PortAutomaton, name: str = "") -> PortAutomaton:
    """``P # Q``: whichever ends first ends the whole with its status."""
    return _product([p, q], _wiring([p, q], None), _bitrans_end, name)


# --------------------------------------------------------------------- hiding


def hide(pa: PortAutomaton, expose: dict[str, str], name: str = "") -> PortAutomaton:
    """Assemblage hiding: keep the ports in ``expose`` (renamed to its values), hide the
    rest (a hidden output keeps its slot, which fills once; a hidden input is never
    written); every internal label becomes ``tau``."""
    hidden_outs = [p for p in pa.outputs if p not in expose]
    hidx = {p: i for i, p in enumerate(hidden_outs)}
    inputs = tuple(expose[p] for p in pa.inputs if p in expose)
    outputs = tuple(expose[p] for p in pa.outputs if p in expose)
    empty: tuple[Value | None, ...] = (None,) * len(hidden_outs)
    starts = [(q, empty) for q in pa.initial]
    trans: list[Transition] = []
    ticks: list[tuple[Hashable, Hashable]] = []
    ok: set[Hashable] = set()
    abort: set[Hashable] = set()
    bindings: dict[Hashable, Binds] = {}
    todo = list(starts)
    seen: set[Hashable] = set(starts)
    while todo:
        state = todo.pop()
        q, slots = state
        bindings[state] = pa.binds(q)
        if q in pa.ok:
            ok.add(state)
            continue
        if q in pa.abort:
            abort.add(state)
            continue
        for t in pa.outgoing.get(q, ()):
            if any(p not in expose for p, _ in t.reads):
                continue  # nobody can ever write a hidden input
            ls = list(slots)
            blocked = False
            for p, v in t.writes:
                if p in hidx:
                    if ls[hidx[p]] is not None:
                        blocked = True
                    ls[hidx[p]] = v
            if blocked:
                continue
            target = (t.target, tuple(ls))
            trans.append(Transition(
                state, target, tuple((expose[p], v) for p, v in t.reads),
                tuple((expose[p], v) for p, v in t.writes if p in expose), "tau", t.urgent))
            if target not in seen:
                seen.add(target)
                todo.append(target)
        for q2 in pa.tick_map.get(q, ()):
            target = (q2, slots)
            ticks.append((state, target))
            if target not in seen:
                seen.add(target)
                todo.append(target)
    doms = tuple((expose[p], v) for p, v in pa.domains if p in expose)
    return PortAutomaton(inputs, outputs, doms, tuple(starts), frozenset(ok),
                         frozenset(abort), tuple(trans), tuple(ticks), bindings, name)


# -------------------------------------------------------------- sequencing


def _chain(p: PortAutomaton, after: Callable[[Hashable], list[Hashable]],
           tag_p: Callable[[Hashable], Hashable],
           q_parts: Sequence[tuple[Hashable, PortAutomaton]],
           inputs: tuple[str, ...], outputs: tuple[str, ...],
           extra_ok: set[Hashable], extra_abort: set[Hashable],
           extra_bindings: dict[Hashable, Binds], name: str) -> PortAutomaton:
    """P's states, then the states of the Q parts, P's end states replaced by
    ``after(end)`` (the initial states they continue in)."""
    trans: list[Transition] = []
    ticks: list[tuple[Hashable, Hashable]] = []
    bindings: dict[Hashable, Binds] = dict(extra_bindings)

    def targets(q: Hashable) -> list[Hashable]:
        return after(q) if q in p.final else [tag_p(q)]

    for t in p.transitions:
        for tgt in targets(t.target):
            trans.append(Transition(tag_p(t.source), tgt, t.reads, t.writes, t.label,
                                    t.urgent))
    for a, b in p.ticks:
        for tgt in targets(b):
            ticks.append((tag_p(a), tgt))
    for q in p.states:
        if q not in p.final:
            bindings[tag_p(q)] = p.binds(q)
    ok, abort = set(extra_ok), set(extra_abort)
    pas = [p]
    for tag, qa in q_parts:
        pas.append(qa)

        def tq(s: Hashable, tag: Hashable = tag) -> Hashable:
            return (tag, s)

        trans.extend(Transition(tq(t.source), tq(t.target), t.reads, t.writes, t.label,
                                t.urgent) for t in qa.transitions)
        ticks.extend((tq(a), tq(b)) for a, b in qa.ticks)
        ok.update(tq(s) for s in qa.ok)
        abort.update(tq(s) for s in qa.abort)
        for s in qa.states:
            pb: Binds = tag[1] if isinstance(tag, tuple) and len(tag) > 1 else ()
            bindings[tq(s)] = _merge(pb, qa.binds(s))
    initial = [s for q0 in p.initial for s in targets(q0)]
    return PortAutomaton(inputs, outputs, _domains(pas, (*inputs, *outputs)),
                         tuple(dict.fromkeys(initial)), frozenset(ok), frozenset(abort),
                         tuple(trans), tuple(ticks), bindings, name)


def _ports(*pas: PortAutomaton) -> tuple[tuple[str, ...], tuple[str, ...]]:
    ins = tuple(dict.fromkeys(p for pa in pas for p in pa.inputs))
    outs = tuple(dict.fromkeys(p for pa in pas for p in pa.outputs))
    return ins, outs


def sequential(p: PortAutomaton, q: PortAutomaton, name: str = "") -> PortAutomaton:
    """``P ;|| Q``: Q starts (from an initial state) when P ends, whatever P's status.
    Ports are shared by name; the bindings of the whole are P's and Q's."""
    ends = sorted(p.final, key=repr)
    parts = [(("Q", p.binds(e)), q) for e in ends]
    part_of = {e: ("Q", p.binds(e)) for e in ends}

    def after(end: Hashable) -> list[Hashable]:
        return [(part_of[end], q0) for q0 in q.initial]

    unique: dict[Hashable, tuple[Hashable, PortAutomaton]] = {}
    for tag, qa in parts:
        unique.setdefault(tag, (tag, qa))
    ins, outs = _ports(p, q)
    return _chain(p, after, lambda s: ("P", s), list(unique.values()), ins, outs,
                  set(), set(), {}, name)


def precondition(p: PortAutomaton, make_q: Callable[[Binds], PortAutomaton],
                 name: str = "", ports: tuple[tuple[str, ...], tuple[str, ...]] | None = None
                 ) -> PortAutomaton:
    """``P :||_p Q``: the parameterization function maps an ok end of P, through its
    bindings, to the Q automaton to start; an abort end of P is an abort end of the
    whole (Definition 6).  The ports are the union of P's and Q's (give Q's as
    ``ports`` when P might never end ok, so that no variant of Q is built)."""
    variants: dict[Binds, PortAutomaton] = {}
    for e in sorted(p.ok, key=repr):
        b = p.binds(e)
        if b not in variants:
            variants[b] = make_q(b)
    extra_abort: set[Hashable] = set()
    extra_bindings: dict[Hashable, Binds] = {}

    def after(end: Hashable) -> list[Hashable]:
        b = p.binds(end)
        if end in p.abort:
            a = ("A", end)
            extra_abort.add(a)
            extra_bindings[a] = b
            return [a]
        return [(("Q", b), q0) for q0 in variants[b].initial]

    for e in p.abort:
        after(e)
    ins, outs = _ports(p, *variants.values())
    if ports is not None:  # Q's declared ports, even if P never ends ok
        ins = tuple(dict.fromkeys((*ins, *ports[0])))
        outs = tuple(dict.fromkeys((*outs, *ports[1])))
    parts = [(("Q", b), qa) for b, qa in variants.items()]
    return _chain(p, after, lambda s: ("P", s), parts, ins, outs, set(), extra_abort,
                  extra_bindings, name)
