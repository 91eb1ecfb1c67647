"""Operator processes: ``;`` ``:`` ``:;`` ``::``, networks, assemblages, ``##``, ``#``, and
instances of defined schemas (SPEC section 4, decided as in docs/design.md).

* ``P ; Q`` starts Q when P ends, whatever P's status; Q gets the caller's names only.
* ``P : Q`` starts Q with P's bindings in scope when P ends ok; aborts at once otherwise.
* ``P :; Q`` is ``P : (Q ; P :; Q)`` and ``P :: Q`` is ``P : (Q, P :: Q)``, run as loops:
  each P sees the names of the previous Ps (they are in scope of the recursive copy), the
  copies of Q of ``::`` run concurrently on the composite's own ports, and ``::`` ends
  (abort) once P has aborted and every copy of Q has ended.
* Concurrent compositions start all components together, transfer on connections in one
  step each and end as the SPEC says (``##``: with P's status, killing Q; ``#``: with
  the status of the side(s) that ended by themselves, ok iff all of them are ok).
* Bindings of a composite are the union of its parts' (later ones win); a killed part
  keeps the bindings it had set.
"""

from __future__ import annotations

from typing import Any

from ..errors import RSRuntimeError
from ..expressions import Value, format_value
from ._core import ABORT, EMPTY, KILLED, OK, Binds, Ctx, Proc, Slot, Watcher, merge
from ._leaves import XScope

__all__ = ["AsyncLoopProc", "ConcProc", "InstanceProc", "SeqProc", "SyncLoopProc",
           "Transfer", "begin_instance", "spawn"]

#: nested zero-time starts of instances before a run-time unguarded recursion is reported
MAX_ZERO_TIME_DEPTH = 80
#: restarts of a recurring operator without any step in between before it is reported
MAX_ZERO_TIME_LOOPS = 1000


def spawn(bp: Any, parent: Any, ports: dict[str, Slot], env: dict[str, Value],
          cx: Ctx) -> Proc:
    """Create and start a process; it may have ended at once (look at ``status``)."""
    p: Proc = bp.cls(bp, parent, ports, env, cx)
    p.start()
    p.starting = False
    return p


class _OneAtATime(Proc):
    """A process that runs one part at a time, ``cur`` (sequences and ``:;``)."""

    __slots__ = ()
    cur: Proc

    def halt_children(self, cause: str) -> None:
        self.cur.kill(cause)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        if not self.cur.status:
            self.cur.waits(out)


class SeqProc(_OneAtATime):
    """``P ; Q`` or ``P : Q``."""

    __slots__ = ("cur", "lbinds", "phase")

    def start(self) -> None:
        self.phase = 0
        self.lbinds: Binds = {}
        c = spawn(self.bp.left, self, self.ports, self.env, self.cx)
        self.cur = c
        if c.status:
            self._handover(c)

    def _handover(self, c: Proc) -> None:
        lb = c.binds
        env = self.env
        if self.bp.op == ":":
            if c.status != OK:  # ABORT, or KILLED (which the whole inherits)
                self.end(c.status, dict(lb))
                return
            if lb:
                env = {**env, **lb}
        self.phase = 1
        self.lbinds = lb
        r = spawn(self.bp.right, self, self.ports, env, self.cx)
        self.cur = r
        if r.status:
            self.end(r.status, merge(lb, r.binds))

    def children_ended(self, children: list[Proc]) -> None:
        self.child_ended(children[0])

    def child_ended(self, c: Proc) -> None:
        if self.status or c is not self.cur:
            return
        if self.phase == 0:
            self._handover(c)
        else:
            self.end(c.status, merge(self.lbinds, c.binds))

    def current_binds(self) -> Binds:
        cur = self.cur.current_binds() if not self.cur.status else self.cur.binds
        return merge(self.lbinds, cur) if self.phase else dict(cur)

class _Loop(_OneAtATime):
    """Shared state of the recurring operators."""

    __slots__ = ("acc", "cur", "envi", "mark", "phase", "zero")

    def _begin(self) -> None:
        self.envi = self.env
        self.acc: Binds = {}
        self.mark = -1
        self.zero = 0
        self.phase = 0

    def _guard(self) -> bool:
        """False (and the loop aborts) when it restarts forever without a step."""
        k = self.cx.k
        if k.steps == self.mark:
            self.zero += 1
            if self.zero > MAX_ZERO_TIME_LOOPS:
                k.record_error(self, f"'{self.bp.op}' restarts forever without any step "
                               "(unguarded recursion at run time)")
                self.halt_children("killed")
                self.end(ABORT, self.acc, "error")
                return False
        else:
            self.mark = k.steps
            self.zero = 0
        return True

    def _run_p(self) -> None:
        while True:
            if not self._guard():
                return
            p = spawn(self.bp.left, self, self.ports, self.envi, self.cx)
            self.cur = p
            self.phase = 0
            if not p.status:
                return
            if not self._after_p(p):
                return

    def _after_p(self, p: Proc) -> bool:
        raise NotImplementedError


class SyncLoopProc(_Loop):
    """``P :; Q`` = ``P : (Q ; P :; Q)``."""

    __slots__ = ()

    def start(self) -> None:
        self._begin()
        self._run_p()

    def _after_p(self, p: Proc) -> bool:
        """After P ended: True when the loop goes on at once (Q ended at once)."""
        binds = p.binds
        if binds:
            self.acc.update(binds)
        if p.status != OK:
            self.end(p.status, self.acc)
            return False
        if binds:
            # no process that can still read it holds the loop's own environment (the
            # previous P and Q have ended), so it is updated in place after the first copy
            if self.envi is self.env:
                self.envi = {**self.env, **binds}
            else:
                self.envi.update(binds)
        q = spawn(self.bp.right, self, self.ports, self.envi, self.cx)
        self.cur = q
        self.phase = 1
        if not q.status:
            return False
        if q.binds:
            self.acc.update(q.binds)
        return True

    def children_ended(self, children: list[Proc]) -> None:
        self.child_ended(children[0])

    def child_ended(self, c: Proc) -> None:
        if self.status or c is not self.cur:
            return
        if self.phase == 0:
            if not self._after_p(c):
                return
        elif c.binds:
            self.acc.update(c.binds)
        self._run_p()

    def current_binds(self) -> Binds:
        cur = self.cur.binds if self.cur.status else self.cur.current_binds()
        return merge(self.acc, cur)

class AsyncLoopProc(_Loop):
    """``P :: Q`` = ``P : (Q, P :: Q)``: every success of P starts a fresh Q and P."""

    __slots__ = ("p_aborted", "p_status", "qs")

    def start(self) -> None:
        self._begin()
        self.qs: dict[Proc, None] = {}
        self.p_aborted = False
        self.p_status = ABORT
        self._run_p()

    def _after_p(self, p: Proc) -> bool:
        self.acc = merge(self.acc, p.binds)
        if p.status != OK:
            self.p_aborted = True
            self.p_status = p.status
            self._maybe_end(p.status)
            return False
        if p.binds:
            self.envi = {**self.envi, **p.binds}
        q = spawn(self.bp.right, self, self.ports, self.envi, self.cx)
        if q.status:
            self.acc = merge(self.acc, q.binds)
        else:
            self.qs[q] = None
        return True

    def _maybe_end(self, last: int) -> None:
        """End once P has aborted and every Q has ended: as the nested networks of
        ``P : (Q, P :: Q)`` do, KILLED only if what ended last was killed so."""
        if self.p_aborted and not self.qs:
            self.end(KILLED if last == KILLED else ABORT, self.acc)

    def children_ended(self, children: list[Proc]) -> None:
        if self.status:
            return
        restart = False
        for c in children:
            if c is self.cur and not self.p_aborted and self.phase == 0:
                restart = self._after_p(c) or restart
            elif c in self.qs:
                del self.qs[c]
                self.acc = merge(self.acc, c.binds)
        if self.status:
            return
        if restart:
            self._run_p()
        else:
            killed = all(c.status == KILLED for c in children)
            self._maybe_end(KILLED if killed else ABORT)

    def current_binds(self) -> Binds:
        out = dict(self.acc)
        for q in self.qs:
            out.update(q.current_binds())
        if not self.p_aborted and not self.cur.status:
            out.update(self.cur.current_binds())
        return out

    def halt_children(self, cause: str) -> None:
        if not self.p_aborted:
            self.cur.kill(cause)
        for q in list(self.qs):
            q.kill(cause)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        if not self.p_aborted and not self.cur.status:
            self.cur.waits(out)
        for q in self.qs:
            q.waits(out)


class Transfer(Watcher):
    """One connection group: copies a full source slot into every (empty) target."""

    __slots__ = ("label", "owner", "src", "targets", "visible")

    def __init__(self, owner: Proc, label: str, src: Slot, targets: list[Slot],
                 visible: bool) -> None:
        self.queued = False
        self.owner = owner
        self.label = label
        self.src = src
        self.targets = targets
        self.visible = visible

    def step(self) -> None:
        if self.owner.status:
            return
        v = self.src.value
        if v is EMPTY:
            return
        for t in self.targets:
            if t.value is not EMPTY:
                return
        self.owner.cx.k.transfer(self, v)


class ConcProc(Proc):
    """A network, assemblage, ``##`` or ``#`` (``bp.kind``: net, asm, ##, #)."""

    __slots__ = ("comps", "slots", "transfers")

    def start(self) -> None:
        bp = self.bp
        cx = self.cx
        k = cx.k
        slots = [Slot(n) for n in bp.slot_names]
        self.slots = slots
        inner = cx
        if bp.hide:
            inner = Ctx(k, True, XScope(k), cx.shares, cx.owner)
        visible = not inner.hidden
        transfers = []
        for label, src, targets in bp.groups:
            tr = Transfer(self, label, slots[src], [slots[t] for t in targets], visible)
            slots[src].readers.append(tr)
            for t in targets:
                slots[t].writers.append(tr)
            transfers.append(tr)
        self.transfers = transfers
        self.comps: list[Proc] = []
        self._setup(inner)
        ports = self.ports
        for i, cbp in enumerate(bp.comps):
            cports = {p: slots[own] if own >= 0 else ports[outer]
                      for p, own, outer in bp.maps[i]}
            self.comps.append(spawn(cbp, self, cports, self.env, self._cx(i, inner, cports)))
        self._settle([c for c in self.comps if c.status])

    def _setup(self, inner: Ctx) -> None:
        """Hook for scopes (Definition 7)."""

    def _cx(self, i: int, inner: Ctx, ports: dict[str, Slot]) -> Ctx:
        return inner

    def _settle(self, ended_now: list[Proc]) -> None:
        if self.status:
            return
        kind = self.bp.kind
        comps = self.comps
        if kind == "##":
            if comps[0].status:
                self._finish(comps[0].status)
                return
        elif kind == "#" and ended_now:
            # a part killed from another context (KILLED) did not end of its own accord;
            # if only such parts ended, that kill ended the whole too
            own = [c for c in ended_now if c.status != KILLED]
            if not own:
                self._finish(KILLED)
            else:
                self._finish(OK if all(c.status == OK for c in own) else ABORT)
            return
        for c in comps:
            if not c.status:
                return
        if all(c.status == OK for c in comps):
            self._finish(OK)
        elif ended_now and all(c.status == KILLED for c in ended_now):
            self._finish(KILLED)  # the kill that ended the last parts ended the whole
        else:
            self._finish(ABORT)

    def _finish(self, status: int) -> None:
        """End with ``status``, killing every component still running."""
        if any(not c.status for c in self.comps):
            k = self.cx.k
            with k.killing(self, self.bp.kind):
                self.halt_children("killed")
        binds: Binds = {}
        for c in self.comps:
            if c.binds:
                binds.update(c.binds)
        binds.update(self._extra_binds())
        self.end(status, binds)

    def _extra_binds(self) -> Binds:
        return {}

    def children_ended(self, children: list[Proc]) -> None:
        if not self.status:
            self._settle(children)

    def current_binds(self) -> Binds:
        out: Binds = {}
        for c in self.comps:
            out.update(c.binds if c.status else c.current_binds())
        return out

    def halt_children(self, cause: str) -> None:
        for c in self.comps:
            c.kill(cause)

    def release(self) -> None:
        for tr in self.transfers:
            tr.src.readers.remove(tr)
            for t in tr.targets:
                t.writers.remove(tr)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        for c in self.comps:
            if not c.status:
                c.waits(out)


class InstanceProc(Proc):
    """An SI of a defined schema (or a restriction): evaluates the arguments, runs the
    body on the slots its context gives it, and binds the body's results."""

    __slots__ = ("body", "params")

    def start(self) -> None:
        bp = self.bp
        k = self.cx.k
        params = begin_instance(self)
        if params is None:
            return
        self.params = params
        env = dict(k.base_env)
        env.update(params)
        ports = self.ports
        body_ports = {d: ports[a] for d, a in bp.port_map}
        k.zdepth += 1
        try:
            if k.zdepth > MAX_ZERO_TIME_DEPTH:
                k.record_error(self, f"'{bp.schema}' restarts itself forever without taking "
                               "a step (unguarded recursion at run time)")
                self.end(ABORT, {}, "error")
                return
            body = spawn(bp.body, self, body_ports, env, self.cx.with_owner(self.id))
        finally:
            k.zdepth -= 1
        self.body = body
        if body.status:
            self.end(body.status, self._map(body.binds))

    def _map(self, binds: Binds) -> Binds:
        return {local: binds[d] for d, local in self.bp.result_map if d in binds}

    def children_ended(self, children: list[Proc]) -> None:
        if not self.status:
            self.end(self.body.status, self._map(self.body.binds))

    def child_ended(self, child: Proc) -> None:
        if not self.status:
            self.end(self.body.status, self._map(self.body.binds))

    def current_binds(self) -> Binds:
        return self._map(self.body.current_binds())

    def halt_children(self, cause: str) -> None:
        self.body.kill(cause)

    def release(self) -> None:
        self.cx.xs.remove(self.bp.schema, self)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        self.body.waits(out)


def begin_instance(proc: Proc) -> dict[str, Value] | None:
    """The common start of a schema instance: evaluate its arguments, record its
    creation and make it visible to EXISTS.  An argument that cannot be evaluated ends
    the instance abort (recorded as an error) and gives None."""
    bp = proc.bp
    k = proc.cx.k
    try:
        env = proc.env
        params = {p: fn(env) for p, fn in bp.arg_fns}
    except RSRuntimeError as e:
        k.record_create(proc, bp.schema, bp.text, bp.site)
        k.record_error(proc, e.message)
        proc.end(ABORT, {}, "error")
        return None
    k.record_create(proc, bp.schema, instance_label(bp.schema, params), bp.site, params)
    proc.cx.xs.add(bp.schema, proc)
    return params


def instance_label(schema: str, params: dict[str, Value]) -> str:
    """``Name[v1, v2]`` with the evaluated arguments.

    >>> instance_label("Jpos", {"i": 1}), instance_label("GT", {})
    ('Jpos[1]', 'GT')
    """
    if not params:
        return schema
    return f"{schema}[{', '.join(_show(v) for v in params.values())}]"


def _show(v: Value) -> str:
    return f'"{v}"' if isinstance(v, str) else format_value(v)
