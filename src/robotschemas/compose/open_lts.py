"""Open systems: the LTS of one part of a plan, explored alone.

A part of an assemblage explored alone is an *open* system: its environment writes its
input slots (``p?v``) and reads its output slots (``q!v``), as the siblings will through
the connections.  An :class:`Open` is such an LTS with what composition needs besides
the states and transitions:

* an :class:`Action` per label, saying what the label means (an internal step, a
  ``tick``, a visible transfer of a nested network, a move of the environment on a port,
  or, inside one composition, a move that still waits for the other ends of a
  connection);
* a *set* of initial states (a process that can be created in several ways has several,
  and whether it has is kept in ``many``: the plan's root then has a pseudo-state "being
  created", as the explorer gives it);
* the values it can write to each output port (what its siblings must accept);
* a description of every state, for messages.

**Ended states.**  Inside a running composition an ended part still has its slots: the
environment (the siblings, through transfers) may still read its outputs and write its
empty inputs, and time passes over it.  So every ended state of an :class:`Open` accepts
the writes of its empty input slots and has a ``tick`` self-loop in timed mode (the
explorer's ended states do neither, as nobody is left at the root; :func:`from_exploration`
adds them, and the plan's root takes them away again).

Examples
--------
>>> Action("in", "p", "1").text, Action("sync", "", "0", frozenset({2, 0})).text
('p?1', '@0+2:0')
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..equivalence._common import reachable_from
from ..errors import RSError
from ..expressions import Value, format_value
from ..semantics.core import ENDED
from ..semantics.explore import CREATING, Exploration
from ..semantics.lts import LTS, OK, TAU, TICK

__all__ = ["FRONTIER", "Action", "NotCompositional", "Open", "ValueSet", "from_exploration",
           "reachable_from", "relabel", "restrict_open"]

IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

#: the label of the self-loop that marks a state a bound kept from being expanded
FRONTIER = "~frontier"
#: the values a part can write to its output ports: value text -> value, per port
ValueSet = dict[str, Value]


class NotCompositional(RSError):
    """A part that composition cannot take apart (a signal: the part is explored whole
    instead, and the reason is kept as a note)."""


@dataclass(frozen=True)
class Action:
    """What a label means.

    ``kind`` is ``tau``, ``tick``, ``vis`` (a visible transfer of a nested network:
    ``port`` holds the whole label), ``in`` / ``out`` (the environment writes / reads
    ``port``), ``sync`` (inside one composition: this part's end of a transfer of one of
    the connection ``groups``, waiting for the other ends) or ``mark`` (a bookkeeping
    self-loop, :data:`FRONTIER`).  ``value`` is the value's text.
    """

    kind: str
    port: str = ""
    value: str = ""
    groups: frozenset[int] = frozenset()

    @property
    def text(self) -> str:
        if self.kind == "in":
            return f"{self.port}?{self.value}"
        if self.kind == "out":
            return f"{self.port}!{self.value}"
        if self.kind == "sync":
            return "@" + "+".join(str(g) for g in sorted(self.groups)) + ":" + self.value
        if self.kind in ("vis", "mark"):
            return self.port
        return self.kind  # tau, tick

    @property
    def interface(self) -> bool:
        """A move some other party takes part in (a port or a pending transfer)."""
        return self.kind in ("in", "out", "sync")


TAU_ACTION = Action("tau")
TICK_ACTION = Action("tick")


@dataclass(frozen=True, eq=False)
class Open:
    """An open LTS (see the module doc).

    Invariant: ``lts.labels[i] == actions[i].text`` and the labels are distinct;
    ``initials`` is sorted, non-empty and ``lts.initial == initials[0]``; every state is
    reachable from ``initials``; an ended state has only ``in``/``out`` moves, marks and
    (timed) a ``tick`` self-loop, except inside one composition, where a transfer between
    two ended parts is still a step.
    """

    lts: LTS
    actions: tuple[Action, ...]
    initials: IntArray
    many: bool
    outputs: Mapping[str, ValueSet]
    describe: Callable[[int], str] = field(repr=False)

    @property
    def num_states(self) -> int:
        return self.lts.num_states


def restrict_open(o: Open, keep_transitions: BoolArray | None = None) -> Open:
    """``o`` with only the transitions ``keep_transitions`` (all when None), cut down to
    the states its initial states reach, and the labels still used."""
    lts = o.lts
    src, lab, dst = lts.src, lts.lab, lts.dst
    if keep_transitions is not None:
        src, lab, dst = src[keep_transitions], lab[keep_transitions], dst[keep_transitions]
    keep = reachable_from(lts.num_states, src, dst, o.initials)
    new_id = np.cumsum(keep, dtype=np.int64) - 1
    old = np.flatnonzero(keep)
    mask = keep[src]
    used = np.zeros(len(lts.labels), dtype=np.bool_)
    used[lab[mask]] = True
    label_id = np.cumsum(used, dtype=np.int64) - 1
    actions = tuple(a for a, u in zip(o.actions, used.tolist(), strict=True) if u)
    initials = np.unique(new_id[o.initials])
    small = LTS(labels=tuple(a.text for a in actions), initial=int(initials[0]),
                status=lts.status[keep].copy(), src=new_id[src[mask]],
                lab=label_id[lab[mask]], dst=new_id[dst[mask]], complete=lts.complete)
    inner = o.describe
    return Open(small, actions, initials, o.many, o.outputs, lambda s: inner(int(old[s])))


def relabel(o: Open, mapping: Sequence[Action | None], outputs: Mapping[str, ValueSet]
            ) -> Open:
    """``o`` with label ``i`` meaning ``mapping[i]`` (None: the move is blocked), labels
    merged by text, and cut down to what stays reachable."""
    index: dict[str, int] = {}
    actions: list[Action] = []
    remap = np.full(len(mapping), -1, dtype=np.int64)
    for i, a in enumerate(mapping):
        if a is None:
            continue
        j = index.get(a.text)
        if j is None:
            j = index[a.text] = len(actions)
            actions.append(a)
        remap[i] = j
    lts = o.lts
    new_lab = remap[lts.lab]
    kept = new_lab >= 0
    moved = LTS(labels=tuple(a.text for a in actions), initial=lts.initial,
                status=lts.status, src=lts.src, lab=np.maximum(new_lab, 0), dst=lts.dst,
                complete=lts.complete)
    return restrict_open(Open(moved, tuple(actions), o.initials, o.many, outputs,
                              o.describe), kept)


# ------------------------------------------------------------------ from a leaf
def _classify(text: str, ins: frozenset[str], outs: frozenset[str]) -> Action:
    if text == TAU:
        return TAU_ACTION
    if text == TICK:
        return TICK_ACTION
    port, sep, value = text.partition("?")
    if sep and port in ins:
        return Action("in", port, value)
    port, sep, value = text.partition("!")
    if sep and port in outs:
        return Action("out", port, value)
    return Action("vis", text)


def value_set(values: Sequence[Value]) -> ValueSet:
    """Values by their text; two different values with one text cannot be told apart
    by labels, so such a part is not composed."""
    out: ValueSet = {}
    for v in values:
        text = format_value(v)
        old = out.get(text)
        if old is not None and (type(old) is not type(v) or old != v):
            raise NotCompositional(f"the values {old!r} and {v!r} have the same label text")
        out[text] = v
    return out


def from_exploration(exp: Exploration, ins: tuple[str, ...], outs: tuple[str, ...],
                     domains: Mapping[str, Sequence[Value]], timed: bool) -> Open:
    """The :class:`Open` of a part explored alone by the explorer.

    ``domains`` are the values its environment was allowed to write to each input (the
    exploration must have used them).  Ended states get the writes of their empty inputs
    and, in timed mode, a ``tick`` self-loop (module doc); states a bound kept from being
    expanded get a :data:`FRONTIER` self-loop.
    """
    lts = exp.lts
    nin = len(ins)
    states = exp.states
    base = len(states)
    src, lab, dst = lts.src.tolist(), lts.lab.tolist(), lts.dst.tolist()
    texts = list(lts.labels)
    label_index = {t: i for i, t in enumerate(texts)}
    status = lts.status.tolist()

    def label(text: str) -> int:
        i = label_index.get(text)
        if i is None:
            i = label_index[text] = len(texts)
            texts.append(text)
        return i

    def move(s: int, text: str, t: int) -> None:
        src.append(s)
        lab.append(label(text))
        dst.append(t)

    outputs: dict[str, ValueSet] = {q: {} for q in outs}
    ended_at: dict[tuple[int, tuple[Value | None, ...]], int] = {}
    todo: list[int] = []
    for s, (ts, slots) in enumerate(states):
        for j, q in enumerate(outs):
            v = slots[nin + j]
            if v is not None:
                outputs[q].update(value_set([v]))
        if ts[0] is ENDED:
            ended_at.setdefault((status[s], slots), s)
            todo.append(s)
    # the ended states' closure under the writes of empty inputs (bindings play no part
    # any more, so an ended state is its status and slots)
    extra: list[tuple[int, tuple[Value | None, ...]]] = []
    writes = [[(f"{p}?{format_value(v)}", v) for v in domains[p]] for p in ins]
    while todo:
        s = todo.pop()
        st, slots = (status[s], states[s][1]) if s < base else extra[s - base]
        for i in range(nin):
            if slots[i] is not None:
                continue
            for text, v in writes[i]:
                key = (st, (*slots[:i], v, *slots[i + 1:]))
                t = ended_at.get(key)
                if t is None:
                    t = ended_at[key] = base + len(extra)
                    extra.append(key)
                    status.append(st)
                    todo.append(t)
                move(s, text, t)
        if timed:
            move(s, TICK, s)
    for k, (st, slots) in enumerate(extra):  # the reads of the added states
        for j in range(nin, len(slots)):
            v = slots[j]
            if v is not None:
                move(base + k, f"{outs[j - nin]}!{format_value(v)}",
                     ended_at[(st, (*slots[:j], None, *slots[j + 1:]))])
    for s in sorted(exp.frontier):
        move(s, FRONTIER, s)
    if states[0][0][0] is CREATING:  # created in several ways: state 0's tau successors
        tau = label_index.get(TAU, -1)
        starts = np.asarray(sorted({t for s, a, t in zip(src, lab, dst, strict=True)
                                    if s == 0 and a == tau}), dtype=np.int64)
        many = True
    else:
        starts = np.zeros(1, dtype=np.int64)
        many = False
    ins_set, outs_set = frozenset(ins), frozenset(outs)
    actions = tuple(Action("mark", FRONTIER) if t == FRONTIER
                    else _classify(t, ins_set, outs_set) for t in texts)

    def describe(s: int) -> str:
        if s < base:
            return exp.describe(s)
        st, slots = extra[s - base]
        full = [f"{p}={format_value(v)}" for p, v in zip(exp.ports, slots, strict=True)
                if v is not None]
        return ("ok" if st == OK else "abort") + (f" | {' '.join(full)}" if full else "")

    whole = LTS(labels=tuple(texts), initial=int(starts[0]),
                status=np.asarray(status, dtype=np.int8),
                src=np.asarray(src, dtype=np.int64), lab=np.asarray(lab, dtype=np.int64),
                dst=np.asarray(dst, dtype=np.int64), complete=exp.complete)
    return restrict_open(Open(whole, actions, starts, many, outputs, describe))
