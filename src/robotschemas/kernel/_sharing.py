"""Definition 7 at run time: identical terms in different components of one concurrent
scope are ONE schema instance (decided as the analyser's ``semantics/sharing.py``).

A :class:`ScopeProc` keeps a table of shared SIs, keyed by the shared subterm and the
values of its free names.  The first activation (a :class:`RefProc`) creates the SI, on
the slots of the component it occurs in; later activations attach and end when it ends,
with its status and (renamed) bindings; an activation after the end ends at once with
that outcome, except in the component that created the SI, where it creates a new one
(``A ; A`` is two instances).  Killing any context that holds the SI kills it for every
context.  When the scope ends, shared SIs still running are killed with it.
"""

from __future__ import annotations

from typing import Any

from ..expressions import Value
from ._core import ABORT, Binds, Ctx, Proc, Slot
from ._operators import ConcProc, spawn

__all__ = ["Entry", "RefProc", "ScopeProc"]


class Entry:
    """One shared SI; it is the SI's parent (the SI belongs to the scope)."""

    __slots__ = ("creator", "depth", "key", "refs", "scope", "si")

    def __init__(self, scope: ScopeProc, key: object, creator: int) -> None:
        self.scope = scope
        self.key = key
        self.creator = creator
        self.depth = scope.depth
        self.refs: list[RefProc] = []
        self.si: Proc | None = None

    def children_ended(self, children: list[Proc]) -> None:
        self.scope.entry_ended(self)


class ScopeProc(ConcProc):
    """A concurrent composition that owns a table of shared SIs."""

    __slots__ = ("comp_cx", "comp_ports", "table")

    def _setup(self, inner: Ctx) -> None:
        self.table: dict[object, Entry] = {}
        self.comp_ports: list[dict[str, Slot]] = []
        self.comp_cx: list[Ctx] = []

    def _cx(self, i: int, inner: Ctx, ports: dict[str, Slot]) -> Ctx:
        shares = dict(inner.shares)
        shares[self.bp.scope_id] = (self, i)
        cx = Ctx(inner.k, inner.hidden, inner.xs, shares, inner.owner)
        self.comp_ports.append(ports)
        self.comp_cx.append(cx)
        return cx

    def activate(self, ref: RefProc, key: object, comp: int) -> None:
        e = self.table.get(key)
        if e is None or (e.si is not None and e.si.status and comp == e.creator):
            e = self._create(key, comp)
        si = e.si
        assert si is not None
        ref.entry = e
        if si.status:
            ref.end(si.status, ref.mapped(si.binds))
        else:
            e.refs.append(ref)

    def _create(self, key: Any, comp: int) -> Entry:
        key_id, values = key
        env: dict[str, Value] = dict(self.cx.k.base_env)
        env.update((n, v) for n, v in zip(self.bp.fvs[key_id], values, strict=True)
                   if v is not None)
        e = Entry(self, key, comp)
        self.table[key] = e
        e.si = spawn(self.bp.inner[key_id], e, self.comp_ports[comp], env, self.comp_cx[comp])
        return e

    def entry_ended(self, e: Entry) -> None:
        """The shared SI ended by itself: every context holding it sees the end."""
        si = e.si
        assert si is not None
        refs, e.refs = e.refs, []
        for r in refs:
            r.end(si.status, r.mapped(si.binds))

    def kill_shared(self, e: Entry, cause: str) -> None:
        """A context holding ``e`` was killed: the SI is killed for every context."""
        si = e.si
        assert si is not None
        if si.status:
            return
        si.kill(cause)
        refs, e.refs = e.refs, []
        for r in refs:
            r.end(ABORT, r.mapped(si.binds), cause)

    def _running_entries(self) -> list[Entry]:
        return [e for e in self.table.values() if e.si is not None and not e.si.status]

    def _extra_binds(self) -> Binds:
        out: Binds = {}
        for e in self._running_entries():  # defensive: normally killed with the refs
            assert e.si is not None
            e.si.kill("killed")
            out.update((n, v) for n, v in e.si.binds.items() if not n.startswith("__r"))
        return out

    def current_binds(self) -> Binds:
        out = ConcProc.current_binds(self)
        for e in self._running_entries():
            assert e.si is not None
            out.update(e.si.current_binds())
        return out

    def halt_children(self, cause: str) -> None:
        ConcProc.halt_children(self, cause)
        for e in self._running_entries():
            assert e.si is not None
            e.si.kill(cause)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        ConcProc.waits(self, out)
        for e in self._running_entries():
            assert e.si is not None
            e.si.waits(out)


class RefProc(Proc):
    """An activation of a shared subterm; attached to the SI until it ends."""

    __slots__ = ("entry",)

    def start(self) -> None:
        bp = self.bp
        scope, comp = self.cx.shares[bp.scope_id]
        key = (bp.key_id, tuple(self.env.get(v) for v in bp.fv))
        self.entry: Entry | None = None
        scope.activate(self, key, comp)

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
        binds = self.current_binds()
        self.status = ABORT
        self.binds = binds
        e = self.entry
        if e is None:
            return
        if self in e.refs:
            e.refs.remove(self)
        e.scope.kill_shared(e, cause)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        pass  # the shared SI reports its own waits
