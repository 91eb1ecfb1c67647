"""Concurrent nodes: networks, assemblages, ``##`` and ``#`` (SPEC sections 3 and 4).

All components start together.  The node owns one slot per connected component port
and one per hidden port (assemblages); every other port is a port of the composite,
merged by name, and reaches the parent's slot.  A connection group transfers the value
of a full source slot to every one of its (empty) target slots in one urgent step,
labelled ``c.v`` in a network and ``tau`` in an assemblage, which also hides its
components' labels.

Ending: a network or assemblage ends when all its components have ended, ok iff all
ended ok; ``P ## Q`` ends when P ends, killing Q, with P's status (if Q ends first P goes
on alone); ``P # Q`` ends when either ends, killing the other, with the status of the
one that ended of its own accord (ok iff all of them were ok when several end in the
same step).  A killed component ends abort at once and keeps the bindings it had set.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..expressions import Value, format_value
from .core import (
    ABORT,
    ENDED,
    KILLED,
    OK,
    RUNNING,
    TAU,
    URGENT,
    Binds,
    Ctx,
    Node,
    State,
    Step,
    View,
    collect,
    ended,
    is_ended,
    merge_binds,
    project,
    refresh,
)
from .rules import concurrent_end

__all__ = ["ABORTED", "AbortedNode", "ConcNode", "PortMap"]

#: how a component port is reached: ("own", slot index) or ("ext", parent port name)
PortMap = dict[str, tuple[str, int | str]]


class AbortedNode(Node):
    """What is left of a network some part of which has ended abort: it runs like the
    remaining part and ends abort whatever that part's status, except ``KILLED`` when
    that part is killed from another context (the network's rule: the kill that ended
    the last parts ended the whole).  One such mark is enough (it absorbs another),
    which keeps ``DELAY[1] :: ABORT`` finite."""

    def _wrap(self, inner: State) -> State:
        if is_ended(inner):
            return ended(KILLED if inner[1] == KILLED else ABORT, inner[2])
        return inner if inner[0] is self else (self, inner)

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        raise TypeError("AbortedNode is never started")

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        inner = st[1]
        return [(lab, self._wrap(ns), eff, urg)
                for lab, ns, eff, urg in inner[0].steps(inner, view, ctx)]

    def tick(self, st: State, ctx: Ctx) -> list[State]:
        inner = st[1]
        return [self._wrap(ns) for ns in inner[0].tick(inner, ctx)]

    def kill(self, st: State, ctx: Ctx) -> Binds:
        inner = st[1]
        return inner[0].kill(inner, ctx)  # type: ignore[no-any-return]

    def describe(self, st: State) -> str:
        inner = st[1]
        return f"aborted({inner[0].describe(inner)})"

    def live(self, st: State) -> int:
        inner = st[1]
        return int(inner[0].live(inner))

    def alive_schemas(self, st: State, out: set[str]) -> None:
        inner = st[1]
        inner[0].alive_schemas(inner, out)

    has_refs = True  # it may hold references: it passes refresh and collect through

    def refresh(self, st: State, ctx: Ctx) -> list[State]:
        return [self._wrap(ns) for ns in refresh(st[1], ctx)]

    def collect_refs(self, st: State, out: dict[Any, int]) -> None:
        collect(st[1], out)


ABORTED = AbortedNode()


class ConcNode(Node):
    """State: ``(self, component_states, owned_slots)``."""

    def __init__(
        self,
        kind: str,  # "net" | "asm" | "##" | "#"
        comps: Sequence[Node],
        port_maps: Sequence[PortMap],
        groups: Sequence[tuple[str, int, tuple[int, ...]]],
        num_slots: int,
        ins: tuple[str, ...],
        outs: tuple[str, ...],
        needed: frozenset[str],
        scope_exists: bool = False,
        has_refs: bool = False,
        reduce: bool = True,
    ) -> None:
        self.kind = kind
        self.has_refs = has_refs
        self.comps = tuple(comps)
        # (component port, owned by this node?, slot index or parent port name)
        self.port_maps: list[list[tuple[str, bool, Any]]] = [
            [(p, m[0] == "own", m[1]) for p, m in pm.items()] for pm in port_maps
        ]
        self._tick_cache: dict[State, list[State]] = {}  # only timed states are ticked
        self.where: list[dict[str, tuple[bool, Any]]] = [
            {p: (own, ref) for p, own, ref in pm} for pm in self.port_maps]
        self._cache: dict[object, list[tuple[str, State, tuple[tuple[int, Value | None], ...],
                                              tuple[tuple[str, Value | None], ...], int]]] = {}
        self.groups = tuple(groups)
        self.num_slots = num_slots
        self.ins = ins
        self.outs = outs
        self.needed = needed
        self.hide = kind == "asm"
        self.scope_exists = scope_exists  # an assemblage whose inside uses EXISTS
        # a component whose ports all reach the parent under the same names can stand
        # for the whole network once the others have ended ok (keeps `::` finite)
        self.collapsible = [
            reduce and kind in ("net", "##") and num_slots == 0
            and all(not own and ref == p for p, own, ref in pm)
            for pm in self.port_maps
        ]

    # ------------------------------------------------------------------- start
    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        options: list[tuple[State, ...]] = [()]
        for c in self.comps:
            firsts = c.start(env, ctx)
            options = [(*o, f) for o in options for f in firsts]
        empty: tuple[Value | None, ...] = (None,) * self.num_slots
        return [self._settle(o, empty, frozenset(), ctx) for o in options]

    # ------------------------------------------------------------------ ending
    def _settle(self, comps: tuple[State, ...], slots: tuple[Value | None, ...],
                were_ended: frozenset[int], ctx: Ctx) -> State:
        """React to components that have just ended (no step of its own)."""
        ended_now = [i for i, c in enumerate(comps) if is_ended(c) and i not in were_ended]
        if not ended_now and self.kind != "##":
            return (self, comps, slots)
        status = concurrent_end(self.kind, [c[1] if is_ended(c) else RUNNING
                                            for c in comps], ended_now)
        if status is not None:
            return self._finish(comps, status, ctx)
        if ended_now and any(self.collapsible):
            alone = self._alone(comps)
            if alone is not None:
                return alone
        return (self, comps, slots)

    def _alone(self, comps: tuple[State, ...]) -> State | None:
        """The one running component, when it can stand for the whole composite."""
        running = [i for i, c in enumerate(comps) if not is_ended(c)]
        if len(running) != 1 or not self.collapsible[running[0]]:
            return None
        if self.kind == "##" and running[0] != 0:
            return None
        aborted = False
        for i, c in enumerate(comps):
            if i == running[0]:
                continue
            if project(c[2], self.needed):
                return None
            if c[1] == KILLED:
                # killed from another context: whether the whole ends KILLED (only such
                # kills ended it) or abort is not known yet, and a mark would say abort
                return None
            # an ended-abort component decides a network's status (the rest then runs
            # "marked aborted"); for `P ## Q` the status of an ended Q does not matter
            aborted = aborted or (c[1] != OK and self.kind == "net")
        alone = comps[running[0]]
        if aborted and alone[0] is not ABORTED:
            return (ABORTED, alone)
        return alone

    def _finish(self, comps: tuple[State, ...], status: int, ctx: Ctx) -> State:
        return ended(status, self._binds(comps, ctx))

    def _binds(self, comps: tuple[State, ...], ctx: Ctx) -> Binds:
        if not self.needed:  # nobody reads them: killing has no other effect here
            return ()
        binds: Binds = ()
        for c in comps:
            binds = merge_binds(binds, c[2] if is_ended(c) else c[0].kill(c, ctx))
        return project(binds, self.needed)

    # ------------------------------------------------------------------- steps
    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        were: frozenset[int] | None = None
        out: list[Step] = []
        for lab, comps, slots, up, urg, changed in self.raw_steps(st, view, ctx):
            if changed < 0 or comps[changed][0] is not ENDED:
                out.append((lab, (self, comps, slots), up, urg))  # nothing has ended
                continue
            if were is None:
                were = frozenset(i for i, c in enumerate(st[1]) if is_ended(c))
            out.append((lab, self._settle(comps, slots, were, ctx), up, urg))
        return out

    def raw_steps(self, st: State, view: View, ctx: Ctx
                  ) -> list[tuple[str, tuple[State, ...], tuple[Value | None, ...],
                                  tuple[tuple[str, Value | None], ...], int, int]]:
        """Steps of the components and transfers, before reacting to ends; the last
        field is the index of the component that moved (-1 for a transfer)."""
        comps, slots = st[1], st[2]
        out: list[tuple[str, tuple[State, ...], tuple[Value | None, ...],
                        tuple[tuple[str, Value | None], ...], int, int]] = []
        pushed = False
        if self.scope_exists:
            alive: set[str] = set()
            for c in comps:
                if not is_ended(c):
                    c[0].alive_schemas(c, alive)
            ctx.alive.append(frozenset(alive))
            pushed = True
        cacheable = not ctx.alive and not ctx.shared
        cache = self._cache
        try:
            for i, cs in enumerate(comps):
                if is_ended(cs):
                    continue
                pm = self.port_maps[i]
                values = tuple([slots[ref] if own else view.get(ref)
                                for _, own, ref in pm])
                key = (i, cs, values, ctx.timed)
                moves = cache.get(key) if cacheable else None
                if moves is None:
                    moves = self._component_moves(i, cs, values, ctx)
                    if cacheable and not cs[0].has_refs:
                        if len(cache) > 400_000:
                            cache.clear()
                        cache[key] = moves
                head, tail = comps[:i], comps[i + 1:]
                for label, ns, own_changes, up, urg in moves:
                    if own_changes:
                        ls = list(slots)
                        for k, v in own_changes:
                            ls[k] = v
                        new_slots = tuple(ls)
                    else:
                        new_slots = slots
                    out.append((label, (*head, ns, *tail), new_slots, up, urg, i))
        finally:
            if pushed:
                ctx.alive.pop()
        for name, src, targets in self.groups:
            v = slots[src]
            if v is None or any(slots[t] is not None for t in targets):
                continue
            ls = list(slots)
            ls[src] = None
            for t in targets:
                ls[t] = v
            label = TAU if self.hide else f"{name}.{format_value(v)}"
            out.append((label, comps, tuple(ls), (), URGENT, -1))
        return out

    def _component_moves(self, i: int, cs: State, values: tuple[Value | None, ...], ctx: Ctx
                         ) -> list[tuple[str, State, tuple[tuple[int, Value | None], ...],
                                         tuple[tuple[str, Value | None], ...], int]]:
        """The steps of component ``i`` in state ``cs`` whose ports hold ``values``,
        with their slot effects split into this node's slots and the parent's ports."""
        pm = self.port_maps[i]
        cview = {p: v for (p, _, _), v in zip(pm, values, strict=True) if v is not None}
        where = self.where[i]
        moves = []
        for lab, ns, eff, urg in cs[0].steps(cs, cview, ctx):
            own_changes: list[tuple[int, Value | None]] = []
            up: list[tuple[str, Value | None]] = []
            for p, v in eff:
                own, ref = where[p]
                if own:
                    own_changes.append((ref, v))
                else:
                    up.append((ref, v))
            label = TAU if self.hide and lab != TAU else lab
            moves.append((label, ns, tuple(own_changes), tuple(up), urg))
        return moves

    # ------------------------------------------------- Definition 7 references
    def refresh(self, st: State, ctx: Ctx) -> list[State]:
        were = frozenset(i for i, c in enumerate(st[1]) if is_ended(c))
        options: list[tuple[State, ...]] = [()]
        for c in st[1]:
            nexts = refresh(c, ctx)
            options = [(*o, n) for o in options for n in nexts]
        if len(options) == 1 and options[0] == st[1]:
            return [st]
        return [self._settle(o, st[2], were, ctx) for o in options]

    def collect_refs(self, st: State, out: dict[Any, int]) -> None:
        for c in st[1]:
            collect(c, out)

    # -------------------------------------------------------------------- time
    def tick(self, st: State, ctx: Ctx) -> list[State]:
        cacheable = not ctx.alive and not ctx.shared
        if cacheable:
            hit = self._tick_cache.get(st)
            if hit is not None:
                return hit
        result = self._tick(st, ctx)
        if cacheable:
            if len(self._tick_cache) > 200_000:
                self._tick_cache.clear()
            self._tick_cache[st] = result
        return result

    def _tick(self, st: State, ctx: Ctx) -> list[State]:
        _, comps, slots = st
        were = frozenset(i for i, c in enumerate(comps) if is_ended(c))
        options: list[tuple[State, ...]] = [()]
        for c in comps:
            nexts = [c] if is_ended(c) else c[0].tick(c, ctx)
            options = [(*o, n) for o in options for n in nexts]
        return [self._settle(o, slots, were, ctx) for o in options]

    def kill(self, st: State, ctx: Ctx) -> Binds:
        return self._binds(st[1], ctx)

    def describe(self, st: State) -> str:
        parts = []
        for c in st[1]:
            if is_ended(c):
                parts.append("ok" if c[1] == OK else "abort")
            else:
                parts.append(c[0].describe(c))
        slots = "".join(f" {format_value(v)}" for v in st[2] if v is not None)
        sep = {"net": ", ", "asm": ", ", "##": " ## ", "#": " # "}[self.kind]
        body = sep.join(parts)
        if self.kind == "asm":
            return f"[{body}]" + (f"{{{slots.strip()}}}" if slots else "")
        return f"({body})" + (f"{{{slots.strip()}}}" if slots else "")

    def live(self, st: State) -> int:
        return sum(int(c[0].live(c)) for c in st[1] if not is_ended(c))

    def alive_schemas(self, st: State, out: set[str]) -> None:
        if self.kind == "asm":
            return  # an assemblage is its own EXISTS scope
        for c in st[1]:
            if not is_ended(c):
                c[0].alive_schemas(c, out)
