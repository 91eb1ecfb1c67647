"""Definition 7: identical terms in different components of a concurrent composition
denote ONE schema instance.

The outermost concurrent composition of a chain (nested networks, assemblages, ``##``
and ``#`` flattened) is a *scope*.  A subterm that occurs in two or more of its flattened
components (instances and primitives compared without their result names and labels, so
``Select[phi, N]<x>`` and ``Select[phi, N]<y>`` are identical, as in the paper's (21))
is compiled to a :class:`SharedRef`.  The scope's state holds a table of shared SIs:
the first activation creates the SI, a later one attaches to it and sees its run, its
end and its bindings (if it has ended already, the activation ends at once with that
outcome); an activation in the component that created an SI which has since ended (the
second ``A`` of ``A ; A``) creates a new SI.  When a context holding a reference is
killed while the SI runs, the SI is killed for every context.  All of this takes no
step: after every step the scope *normalises* its state (creates, resolves, kills)
until nothing changes.

A shared SI uses the ports of the component that created it; the compiler shares only
subterms whose ports are ports of every component they occur in.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any

from ..expressions import Value
from .concurrent import ConcNode
from .core import (
    ABORT,
    KILLED,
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
from .rules import (
    MAX_SHARE_RESOLVES,
    Holder,
    SharedSI,
    ZeroTimeLoop,
    share_loop_message,
    share_round,
)

__all__ = ["ScopeNode", "SharedRef"]

Key = tuple[int, tuple[Value | None, ...]]  # shared term id, values of its free names
Entry = tuple[Key, frozenset[int], State, int]  # key, creators, SI state, live refs


class SharedRef(Node):
    """An occurrence of a shared subterm.  State: ``(self, key)`` while attached."""

    has_refs = True

    def __init__(self, scope: int, key_id: int, fv: tuple[str, ...],
                 result_map: tuple[tuple[str, str], ...], needed: frozenset[str],
                 ins: tuple[str, ...], outs: tuple[str, ...]) -> None:
        self.scope = scope
        self.key_id = key_id
        self.fv = fv
        self.result_map = result_map  # (name in the SI's outcome, name here)
        self.needed = needed
        self.ins = ins
        self.outs = outs

    def key(self, env: Mapping[str, Value]) -> Key:
        return (self.key_id, tuple(env.get(v) for v in self.fv))

    def _map(self, binds: Binds) -> Binds:
        d = dict(binds)
        return tuple(sorted((mine, d[theirs]) for theirs, mine in self.result_map
                            if theirs in d and mine in self.needed))

    def _table(self, ctx: Ctx) -> dict[Key, Entry]:
        for scope, table in reversed(ctx.shared):
            if scope == self.scope:
                return table  # type: ignore[no-any-return]
        return {}

    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        return [(self, self.key(env))]

    def refresh(self, st: State, ctx: Ctx) -> list[State]:
        if ctx.resolving is not None and ctx.resolving != self.scope:
            return [st]  # only its own scope resolves it (see ScopeNode._refresh_all)
        entry = self._table(ctx).get(st[1])
        if entry is not None and is_ended(entry[2]):
            ctx.resolutions += 1
            return [ended(entry[2][1], self._map(entry[2][2]))]
        return [st]

    def collect_refs(self, st: State, out: dict[Key, int]) -> None:
        out[st[1]] = out.get(st[1], 0) + 1

    def kill(self, st: State, ctx: Ctx) -> Binds:
        entry = self._table(ctx).get(st[1])
        if entry is None:
            return ()
        si = entry[2]
        return self._map(si[2] if is_ended(si) else si[0].kill(si, ctx))

    def live(self, st: State) -> int:
        return 0  # counted once, in the scope's table

    def describe(self, st: State) -> str:
        return f"&{st[1]!r}"


class ScopeNode(ConcNode):
    """A concurrent composition that owns a table of shared SIs.

    State: ``(self, component_states, owned_slots, entries)``; ``entries`` is sorted by
    key.  ``inner[key_id]`` is the node of shared term ``key_id`` and ``fv[key_id]`` its
    free names; a shared SI uses the port map of the component that created it.
    """

    has_refs = True

    def __init__(self, *args: Any, scope: int, inner: Mapping[int, Node],
                 fvs: Mapping[int, tuple[str, ...]], base_env: Mapping[str, Value],
                 **kw: Any) -> None:
        kw["has_refs"] = True  # a scope takes part in normalisations
        super().__init__(*args, **kw)
        self.scope = scope
        self.inner = dict(inner)
        self.fvs = dict(fvs)
        self.key_ids = frozenset(self.inner)
        self.base_env = dict(base_env)
        self.collapsible = [False] * len(self.comps)

    # ------------------------------------------------------------ normalising
    def _normalise(self, comps: tuple[State, ...], slots: tuple[Value | None, ...],
                   entries: dict[Key, Entry], were: frozenset[int],
                   ctx: Ctx) -> list[State]:
        """Repeat the rule book's round (``rules.share_round``) until it does nothing;
        a creation whose SI can start in several ways forks the state."""
        todo = [(comps, dict(entries), 0)]
        done: list[State] = []
        while todo:
            comps, table, resolves = todo.pop()
            if resolves > MAX_SHARE_RESOLVES:
                ctx.problem(ZeroTimeLoop(share_loop_message()))
                done.append(self._aborted(comps, table, ctx))
                continue
            holders = self._holders(comps, table)
            view = {k: SharedSI(not is_ended(e[2]), e[3] < 0, e[1], max(e[3], 0))
                    for k, e in table.items()}
            r = share_round(view, holders, sorted(holders, key=repr))
            if r.create is not None:
                key = r.create
                key_id, values = key
                env = dict(self.base_env)
                env.update((n, v) for n, v in zip(self.fvs[key_id], values, strict=True)
                           if v is not None)
                with self._pushed(table, ctx):
                    firsts = self.inner[key_id].start(env, ctx)
                count = holders[key].count
                for f in firsts[1:]:
                    t2 = dict(table)
                    t2[key] = (key, r.creators, f, count)
                    todo.append((comps, t2, resolves))
                table[key] = (key, r.creators, firsts[0], count)
                todo.append((comps, table, resolves))
                continue
            for key in r.kill:  # a holder was killed: the SI is killed for every context
                e = table[key]
                with self._pushed(table, ctx):
                    binds = e[2][0].kill(e[2], ctx)
                table[key] = (key, e[1], ended(KILLED, binds), 0)
            resolved = False
            if r.resolve:
                before = ctx.resolutions
                with self._pushed(table, ctx):
                    options = self._refresh_all(comps, table, ctx)
                # an activation that ended and started again can leave the state as it
                # was: the count of resolutions tells that something happened
                if len(options) > 1 or options[0] != (comps, table) \
                        or ctx.resolutions > before:
                    todo.extend((c, t, resolves + 1) for c, t in options[1:])
                    comps, table = options[0]
                    resolved = True
                    resolves += 1
            if r.kill or resolved:
                todo.append((comps, table, resolves))
                continue
            # settled: remember the live reference counts; -1 marks "ended and seen:
            # references that appear from now on are new activations"
            final = {k: (k, e[1], e[2], holders[k].count if k in holders else 0)
                     if not is_ended(e[2]) else (k, e[1], e[2], -1)
                     for k, e in table.items()}
            done.append(self._settle_scope(comps, slots, final, were, ctx))
        return done

    def _aborted(self, comps: tuple[State, ...], table: dict[Key, Entry], ctx: Ctx
                 ) -> State:
        """The scope ended abort by the zero-time limit, with every part killed."""
        with self._pushed(table, ctx):
            binds = self._binds(comps, ctx)
            for e in table.values():
                if not is_ended(e[2]):
                    binds = merge_binds(binds, e[2][0].kill(e[2], ctx))
        return ended(ABORT, project(binds, self.needed))

    def _holders(self, comps: tuple[State, ...], table: dict[Key, Entry]) -> dict[Key, Holder]:
        """The live references to this scope's shared SIs: how many, and where (those
        inside a shared SI sit in the SI's creators)."""
        where: dict[Key, set[int]] = {}
        counts: dict[Key, int] = {}
        mine = self.key_ids
        for i, c in enumerate(comps):
            found: dict[Key, int] = {}
            collect(c, found)
            for key, n in found.items():
                if key[0] in mine:
                    where.setdefault(key, set()).add(i)
                    counts[key] = counts.get(key, 0) + n
        for e in table.values():
            found = {}
            collect(e[2], found)
            for key, n in found.items():
                if key[0] in mine:
                    where.setdefault(key, set()).update(e[1])
                    counts[key] = counts.get(key, 0) + n
        return {k: Holder(counts[k], frozenset(m)) for k, m in where.items()}

    def _refresh_all(self, comps: tuple[State, ...], table: dict[Key, Entry], ctx: Ctx
                     ) -> list[tuple[tuple[State, ...], dict[Key, Entry]]]:
        """Resolve every reference to an ended SI.  Afterwards each ended entry is
        marked settled (-1): a reference to it that appears later is a new activation."""
        options: list[tuple[State, ...]] = [()]
        # only this scope's references: a reference of an outer scope that sits in here
        # is resolved when that scope normalises, so that an activation started in this
        # step after the outer SI ended is a new one, as it is outside a nested scope
        was, ctx.resolving = ctx.resolving, self.scope
        try:
            for c in comps:
                nexts = refresh(c, ctx)
                options = [(*o, n) for o in options for n in nexts]
            results = []
            for o in options:
                t2 = dict(table)
                for k, e in table.items():
                    if is_ended(e[2]):
                        t2[k] = (k, e[1], e[2], -1)
                    else:
                        t2[k] = (k, e[1], refresh(e[2], ctx)[0], e[3])
                results.append((o, t2))
        finally:
            ctx.resolving = was
        return results

    @contextmanager
    def _pushed(self, table: dict[Key, Entry], ctx: Ctx) -> Iterator[None]:
        """Make ``table`` the one this scope's references see, for the block."""
        ctx.shared.append((self.scope, table))
        try:
            yield
        finally:
            ctx.shared.pop()

    def _settle_scope(self, comps: tuple[State, ...], slots: tuple[Value | None, ...],
                      table: dict[Key, Entry], were: frozenset[int], ctx: Ctx) -> State:
        entries = tuple(sorted(table.values(), key=lambda e: repr(e[0])))
        ctx.shared.append((self.scope, table))
        try:
            st = self._settle(comps, slots, were, ctx)
        finally:
            ctx.shared.pop()
        if is_ended(st):
            # the scope ends: every shared SI still running is killed with it
            binds: Binds = st[2]
            with self._pushed(table, ctx):
                for e in entries:
                    if not is_ended(e[2]):
                        binds = merge_binds(binds, e[2][0].kill(e[2], ctx))
            return ended(st[1], project(binds, self.needed))
        return (self, st[1], st[2], entries)

    # ---------------------------------------------------------------- protocol
    def start(self, env: Mapping[str, Value], ctx: Ctx) -> list[State]:
        options: list[tuple[State, ...]] = [()]
        for c in self.comps:
            firsts = c.start(env, ctx)
            options = [(*o, f) for o in options for f in firsts]
        empty: tuple[Value | None, ...] = (None,) * self.num_slots
        out: list[State] = []
        for o in options:
            out.extend(self._normalise(o, empty, {}, frozenset(), ctx))
        return out

    def _table_of(self, st: State) -> dict[Key, Entry]:
        return {e[0]: e for e in st[3]}

    def steps(self, st: State, view: View, ctx: Ctx) -> list[Step]:
        table = self._table_of(st)
        plain = (self, st[1], st[2])
        ctx.shared.append((self.scope, table))
        try:
            raw = [(lab, comps, slots, up, urg, table)
                   for lab, comps, slots, up, urg, _ in self.raw_steps(plain, view, ctx)]
            raw.extend(self._entry_steps(st, view, table, ctx))
        finally:
            ctx.shared.pop()
        were = frozenset(i for i, c in enumerate(st[1]) if is_ended(c))
        out: list[Step] = []
        for lab, comps, slots, up, urg, tab in raw:
            for w in self._normalise(comps, slots, tab, were, ctx):
                out.append((lab, w, up, urg))
        return out

    def _entry_steps(self, st: State, view: View, table: dict[Key, Entry], ctx: Ctx
                     ) -> list[tuple[str, tuple[State, ...], tuple[Value | None, ...],
                                     tuple[tuple[str, Value | None], ...], int,
                                     dict[Key, Entry]]]:
        out = []
        _, comps, slots, entries = st
        for e in entries:
            si = e[2]
            if is_ended(si):
                continue
            pm = self.port_maps[min(e[1])]
            where = {p: (own, ref) for p, own, ref in pm}
            cview: dict[str, Value] = {}
            for p in (*si[0].ins, *si[0].outs):
                if p not in where:
                    continue
                own, ref = where[p]
                v = slots[ref] if own else view.get(ref)
                if v is not None:
                    cview[p] = v
            for lab, ns, eff, urg in si[0].steps(si, cview, ctx):
                ls = list(slots)
                up: list[tuple[str, Value | None]] = []
                for p, v in eff:
                    own, ref = where[p]
                    if own:
                        ls[ref] = v
                    else:
                        up.append((ref, v))
                label = "tau" if self.hide and lab != "tau" else lab
                t2 = dict(table)
                t2[e[0]] = (e[0], e[1], ns, e[3])
                out.append((label, comps, tuple(ls), tuple(up), urg, t2))
        return out

    def tick(self, st: State, ctx: Ctx) -> list[State]:
        table = self._table_of(st)
        were = frozenset(i for i, c in enumerate(st[1]) if is_ended(c))
        ctx.shared.append((self.scope, table))
        try:
            options: list[tuple[tuple[State, ...], dict[Key, Entry]]] = [((), table)]
            for c in st[1]:
                nexts = [c] if is_ended(c) else c[0].tick(c, ctx)
                options = [((*o, n), t) for o, t in options for n in nexts]
            for e in st[3]:
                if is_ended(e[2]):
                    continue
                nexts = e[2][0].tick(e[2], ctx)
                new_options = []
                for o, t in options:
                    for n in nexts:
                        t2 = dict(t)
                        t2[e[0]] = (e[0], e[1], n, e[3])
                        new_options.append((o, t2))
                options = new_options
        finally:
            ctx.shared.pop()
        out: list[State] = []
        for o, t in options:
            out.extend(self._normalise(o, st[2], t, were, ctx))
        return out

    def refresh(self, st: State, ctx: Ctx) -> list[State]:
        """An outer scope resolved some of its references inside this one."""
        before = ctx.resolutions
        table = self._table_of(st)
        options: list[tuple[State, ...]] = [()]
        for c in st[1]:
            nexts = refresh(c, ctx)
            options = [(*o, n) for o in options for n in nexts]
        for k, e in list(table.items()):
            if not is_ended(e[2]):
                table[k] = (k, e[1], refresh(e[2], ctx)[0], e[3])
        if len(options) == 1 and options[0] == st[1] and table == self._table_of(st) \
                and ctx.resolutions == before:
            return [st]
        were = frozenset(i for i, c in enumerate(st[1]) if is_ended(c))
        out: list[State] = []
        for o in options:
            out.extend(self._normalise(o, st[2], table, were, ctx))
        return out

    def collect_refs(self, st: State, out: dict[Key, int]) -> None:
        for c in st[1]:  # references of outer scopes that sit inside this one
            collect(c, out)
        for e in st[3]:
            collect(e[2], out)

    def kill(self, st: State, ctx: Ctx) -> Binds:
        table = self._table_of(st)
        with self._pushed(table, ctx):
            binds = self._binds(st[1], ctx)
            for e in st[3]:
                if not is_ended(e[2]):
                    binds = merge_binds(binds, e[2][0].kill(e[2], ctx))
        return project(binds, self.needed)

    def live(self, st: State) -> int:
        n = ConcNode.live(self, (self, st[1], st[2]))
        return n + sum(int(e[2][0].live(e[2])) for e in st[3] if not is_ended(e[2]))

    def alive_schemas(self, st: State, out: set[str]) -> None:
        ConcNode.alive_schemas(self, (self, st[1], st[2]), out)
        if self.kind != "asm":
            for e in st[3]:
                if not is_ended(e[2]):
                    e[2][0].alive_schemas(e[2], out)

    def describe(self, st: State) -> str:
        text = ConcNode.describe(self, (self, st[1], st[2]))
        shared = [e[2][0].describe(e[2]) if not is_ended(e[2]) else
                  ("ok" if e[2][1] == 1 else "abort") for e in st[3]]
        return text + (" shared{" + "; ".join(shared) + "}" if shared else "")

