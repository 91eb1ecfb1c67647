"""Definition 7 at run time: identical terms in different components of one concurrent
scope are ONE schema instance.  Which SIs are created, attached, killed for all holders
and resolved is the rule book's round (``semantics.rules.share_round``), which the
analyser's ``semantics/sharing.py`` applies to its states and this module to running
processes.

A :class:`ScopeProc` keeps a table of shared SIs, keyed by the shared subterm and the
values of its free names.  An activation (a :class:`RefProc`) takes no step: like the
analyser, the scope *normalises* after the step that activated it (and at its own
start, which includes its normalisation), repeating the round until it does nothing:

1. create the first SI that new activations ask for (all its activations co-create
   it, on the slots of the first of their components);
2. kill for every context a running SI that fewer contexts hold than at the end of the
   last step (one of them was killed); the others see it end ``KILLED``;
3. end the activations of SIs that have ended with their status and (renamed)
   bindings.

Holder counts are committed when the kernel has settled the whole step.  When the scope
ends, shared SIs still running are killed with it.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from ..expressions import Value
from ..semantics.rules import (
    MAX_SHARE_RESOLVES,
    Holder,
    SharedSI,
    share_loop_message,
    share_round,
)
from ._core import ABORT, KILLED, Binds, Ctx, Proc, Slot
from ._operators import ConcProc, spawn

__all__ = ["Entry", "RefProc", "ScopeProc"]

class Entry:
    """One shared SI; it is the SI's parent (the SI belongs to the scope)."""

    __slots__ = ("count", "creators", "done", "key", "refs", "scope", "seen", "si", "status")

    def __init__(self, scope: ScopeProc, key: object, creators: frozenset[int]) -> None:
        self.scope = scope
        self.key = key
        self.creators = creators
        self.refs: list[RefProc] = []  # attached, alive
        self.count = 0  # attached contexts when the last step was settled
        self.done = False  # the SI has ended
        self.status = 0  # the outcome its contexts see (KILLED if killed for all)
        self.seen = False  # its end has been seen: later activations are new ones
        self.si: Proc | None = None

    @property
    def depth(self) -> int:
        return self.scope.depth

    def children_ended(self, children: list[Proc]) -> None:
        self.child_ended(children[0])

    def child_ended(self, child: Proc) -> None:
        self.done = True
        self.status = child.status
        self.scope.mark()

    def replace_child(self, old: Proc, new: Proc) -> None:
        if self.si is old:
            self.si = new

    def view(self) -> SharedSI:
        return SharedSI(not self.done, self.seen, self.creators, self.count)


#: the kinds of scope whose ending waits for their normalisation
DEFERRING = ("#", "net", "asm")


class ScopeProc(ConcProc):
    """A concurrent composition that owns a table of shared SIs."""

    __slots__ = ("comp_cx", "comp_ports", "deferred", "dirty", "epoch", "fresh",
                 "outer_seen", "resolves", "table", "touched")

    def _setup(self, inner: Ctx) -> None:
        self.table: dict[object, Entry] = {}
        self.comp_ports: list[dict[str, Slot]] = []
        self.comp_cx: list[Ctx] = []
        self.fresh: list[RefProc] = []  # activations not attached yet
        self.dirty = False
        self.touched = False
        self.deferred: list[Proc] | None = None  # ends waiting for the normalisation
        # the zero-time limit on shared SIs: resolution passes of this scope in this step
        # since an enclosing scope last resolved (``rules.MAX_SHARE_RESOLVES``)
        self.resolves = 0
        self.epoch = 0  # resolution passes of this scope so far
        self.outer_seen = 0  # the enclosing scopes' passes when ``resolves`` was counted

    def _cx(self, i: int, inner: Ctx, ports: dict[str, Slot]) -> Ctx:
        shares = dict(inner.shares)
        shares[self.bp.scope_id] = (self, frozenset((i,)))
        cx = Ctx(inner.k, inner.hidden, inner.xs, shares, inner.owner)
        self.comp_ports.append(ports)
        self.comp_cx.append(cx)
        return cx

    def _started(self) -> None:
        """The start of a scope includes its normalisation and what follows from it,
        as the analyser's start of a term does: ``NULL # ((ABORT, ABORT) : INF)`` sees
        its right side end abort (the shared ABORT) at the same time as NULL."""
        ConcProc._started(self)
        if not self.status and (self.dirty or self.deferred):
            self.cx.k.settle_inside(self)

    def mark(self) -> None:
        k = self.cx.k
        if not self.dirty:
            self.dirty = True
            k.dirty.append(self)
        if not self.touched:
            self.touched = True
            k.touched.append(self)

    def activate(self, ref: RefProc) -> None:
        self.fresh.append(ref)
        self.mark()

    # ------------------------------------------------------------- settling
    def _settle(self, ended_now: list[Proc]) -> None:
        """A ``#`` scope or a network decides how it ends only after it has
        normalised, as the analyser does: a shared SI it creates in this step may end
        other parts in this same step, and which parts end together decides a ``#``
        (``(NULL # ABORT) # ABORT``, whose two ABORTs are one SI, ends abort) and
        whether a network ended only by kills from another context (``KILLED``).  Until
        then the parts that ended wait in ``deferred``; the kernel's settle calls
        :meth:`resettle` once the scope has normalised and the ends and decisions
        inside it are in.  ``##`` decides at once (only P's end matters)."""
        if self.bp.kind in DEFERRING and self.dirty and ended_now and not self.status:
            if self.deferred is None:
                self.deferred = []
                self.cx.k.deferred.append(self)
            self.deferred.extend(ended_now)
            return
        ConcProc._settle(self, ended_now)

    def children_ended(self, children: list[Proc]) -> None:
        if self.deferred:  # parts that ended earlier in this same step
            children = self.deferred + children
            self.deferred = []
        ConcProc.children_ended(self, children)

    def resettle(self) -> None:
        ended, self.deferred = self.deferred or [], None
        if not self.status:
            self._settle(ended)

    # ----------------------------------------------------------- normalising
    def _holders(self, fresh: list[RefProc]) -> dict[object, Holder]:
        count: dict[object, int] = {}
        where: dict[object, frozenset[int]] = {}
        for e in self.table.values():
            for r in e.refs:
                count[e.key] = count.get(e.key, 0) + 1
                where[e.key] = where.get(e.key, frozenset()) | r.comps
        for r in fresh:
            count[r.key] = count.get(r.key, 0) + 1
            where[r.key] = where.get(r.key, frozenset()) | r.comps
        return {k: Holder(n, where[k]) for k, n in count.items()}

    def normalise(self) -> None:
        """Repeat the rule book's round until it does nothing."""
        self.dirty = False
        while True:
            if self.status:
                return
            fresh = [r for r in self.fresh if not r.status]
            holders = self._holders(fresh)
            view = {k: e.view() for k, e in self.table.items()}
            r = share_round(view, holders, sorted(holders, key=repr))
            if r.create is not None:
                mine = [x for x in fresh if x.key == r.create]
                self.fresh = [x for x in self.fresh if x.key != r.create]
                e = self._create(r.create, r.creators)
                for x in mine:
                    x.entry = e
                    e.refs.append(x)
                # its co-creators hold it from now on: one of them killed later in this
                # same step kills it for every context (as in the analyser)
                e.count = len(e.refs)
                continue
            self.fresh = []
            for x in fresh:  # every other activation attaches to its key's SI
                e = self.table[x.key]
                x.entry = e
                e.refs.append(x)
            for key in r.kill:
                self._kill_for_all(self.table[key], "killed")
            for key in r.resolve:
                e = self.table[key]
                si = e.si
                assert si is not None
                refs, e.refs = e.refs, []
                for x in refs:
                    if not x.status:
                        x.end(e.status, x.mapped(si.binds), "shared")
            if r.resolve:  # the ends are seen: activations from now on are new ones
                for e in self.table.values():
                    if e.done:
                        e.seen = True
                if self._count_resolve() > MAX_SHARE_RESOLVES:
                    self.cx.k.record_error(self, share_loop_message())
                    self._finish(ABORT)
                    return
            if not (r.kill or r.resolve):
                return

    def _count_resolve(self) -> int:
        """Count one resolution pass.  As in the analyser, where a scope nested in
        another normalises again whenever the enclosing one resolves inside it, the
        count of a nested scope starts again when an enclosing scope resolves: a loop
        through both is the outermost scope's to stop."""
        outer = 0
        p: Any = self.parent
        while True:
            if isinstance(p, Entry):
                p = p.scope
            if not isinstance(p, Proc):
                break
            if isinstance(p, ScopeProc):
                outer += p.epoch
            p = p.parent
        if outer != self.outer_seen:
            self.outer_seen = outer
            self.resolves = 0
        self.epoch += 1
        self.resolves += 1
        return self.resolves

    def commit(self) -> None:
        """The step is settled: remember how many contexts hold each shared SI."""
        self.touched = False
        self.resolves = 0
        for e in self.table.values():
            if e.done:
                e.seen = True
            else:
                e.count = len(e.refs)

    def _create(self, key: Any, members: frozenset[int]) -> Entry:
        key_id, values = key
        env: dict[str, Value] = dict(self.cx.k.base_env)
        env.update((n, v) for n, v in zip(self.bp.fvs[key_id], values, strict=True)
                   if v is not None)
        e = Entry(self, key, members)
        self.table[key] = e
        first = min(members)
        base = self.comp_cx[first]
        shares = dict(base.shares)
        shares[self.bp.scope_id] = (self, members)
        cx = Ctx(base.k, base.hidden, base.xs, shares, base.owner)
        si = spawn(self.bp.inner[key_id], e, self.comp_ports[first], env, cx)
        e.si = si
        if si.status:
            e.done = True
            e.status = si.status
        else:
            self.cx.k.settle_inside(si)  # if it ends there, its end reaches e.child_ended
        return e

    def _kill_for_all(self, e: Entry, cause: str) -> None:
        si = e.si
        assert si is not None
        si.kill(cause)
        e.done = True
        e.status = KILLED
        e.count = 0

    def kill_shared(self, e: Entry, cause: str) -> None:
        """Teardown: kill ``e`` and end every context holding it, at once."""
        si = e.si
        assert si is not None
        if e.done:
            return
        self._kill_for_all(e, cause)
        refs, e.refs = e.refs, []
        for r in refs:
            r.end(KILLED, r.mapped(si.binds), cause)

    def _running_entries(self) -> list[Entry]:
        return [e for e in self.table.values() if e.si is not None and not e.si.status]

    def _extra_binds(self) -> Binds:
        out: Binds = {}
        for e in self._running_entries():  # the scope ends: shared SIs end with it
            assert e.si is not None
            e.si.kill("killed")
            e.done = True
            out.update((n, v) for n, v in e.si.binds.items() if not n.startswith("__r"))
        return out

    def current_binds(self) -> Binds:
        out = ConcProc.current_binds(self)
        for e in self._running_entries():
            assert e.si is not None
            out.update((n, v) for n, v in e.si.current_binds().items()
                       if not n.startswith("__r"))
        return out

    def children(self) -> Iterator[Proc]:
        yield from ConcProc.children(self)
        for e in self._running_entries():
            assert e.si is not None
            yield e.si

    def halt_children(self, cause: str) -> None:
        ConcProc.halt_children(self, cause)
        for e in self._running_entries():
            assert e.si is not None
            e.si.kill(cause)
            e.done = True

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        ConcProc.waits(self, out)
        for e in self._running_entries():
            assert e.si is not None
            e.si.waits(out)


class RefProc(Proc):
    """An activation of a shared subterm: attached to its SI after normalisation."""

    __slots__ = ("comps", "entry", "key", "scope")

    def start(self) -> None:
        bp = self.bp
        scope, comps = self.cx.shares[bp.scope_id]
        self.scope: ScopeProc = scope
        self.comps: frozenset[int] = comps
        self.key = (bp.key_id, tuple(self.env.get(v) for v in bp.fv))
        self.entry: Entry | None = None
        scope.activate(self)

    def mapped(self, binds: Binds) -> Binds:
        return {mine: binds[theirs] for theirs, mine in self.bp.result_map if theirs in binds}

    def current_binds(self) -> Binds:
        e = self.entry
        if e is None or e.si is None:
            return {}
        si = e.si
        return self.mapped(si.binds if si.status else si.current_binds())

    def kill(self, cause: str = "killed") -> None:
        if self.status:
            return
        self.binds = self.current_binds()
        self.status = ABORT
        e = self.entry
        if e is not None and self in e.refs:
            e.refs.remove(self)
            if cause == "stopped":
                e.scope.kill_shared(e, cause)
            else:
                e.scope.mark()  # normalisation kills the SI for every context

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        pass  # the shared SI reports its own waits
