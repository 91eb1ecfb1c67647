"""Operator processes: ``;`` ``:`` ``:;`` ``::``, networks, assemblages, ``##``, ``#``, and
instances of defined schemas.  How each ends and goes round is the rule book's
(``semantics/rules.py``); this module applies it to running processes.

* ``P ; Q`` and ``P : Q`` ask :func:`~robotschemas.semantics.rules.after_first` what to
  do when P ends; once Q runs and the context needs none of P's bindings, Q takes the
  sequence's place (a *tail handover*, as the analyser's state becomes Q's), so
  ``X = DELAY[1] ; OUT[x, 1] ; X`` runs in bounded stack and memory.  An instance of a
  defined schema whose body has become another instance (a tail call) hands over the
  same way, keeping only its id to record its end.
* ``P :; Q`` is ``P : (Q ; P :; Q)`` and ``P :: Q`` is ``P : (Q, P :: Q)``, run as loops:
  each P sees the names of the previous Ps (they are in scope of the recursive copy),
  the copies of Q of ``::`` run concurrently on the composite's own ports, and ``::``
  ends as the nested networks of its defining equation do.
* Concurrent compositions start all components together, transfer on connections in
  one step each, and end as :func:`~robotschemas.semantics.rules.concurrent_end` says.
* Bindings of a composite are the union of its parts' (later ones win); a killed part
  keeps the bindings it had set.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from ..errors import RSRuntimeError
from ..expressions import Value, format_value
from ..semantics.rules import (
    MAX_ZERO_TIME_STARTS,
    after_first,
    concurrent_end,
    passes_bindings,
    zero_time_message,
)
from ._core import (
    ABORT,
    EMPTY,
    RUNNING,
    Binds,
    Ctx,
    Proc,
    Slot,
    Watcher,
    XScope,
    merge,
    shift_depth,
)

__all__ = ["AsyncLoopProc", "ConcProc", "InstanceProc", "SeqProc", "SyncLoopProc",
           "Transfer", "begin_instance", "hand_over", "instance_label", "spawn"]


def spawn(bp: Any, parent: Any, ports: dict[str, Slot], env: dict[str, Value],
          cx: Ctx) -> Proc:
    """Create and start a process; it may have ended at once (look at ``status``).
    What is returned is the process that stands for the term: the one started, or the
    part that took its place while it started (a tail handover)."""
    p: Proc = bp.cls(bp, parent, ports, env, cx)
    p.start()
    p.starting = False
    while p.stand_in is not None:
        p = p.stand_in
    return p


def hand_over(old: Proc, new: Proc) -> None:
    """``new`` (a running part of ``old``) takes ``old``'s place in its parent."""
    new.parent = old.parent
    shift_depth(new, old.depth)
    if old.starting:
        old.stand_in = new  # the spawner will keep ``new``
    else:
        old.parent.replace_child(old, new)


class _OneAtATime(Proc):
    """A process that runs one part at a time, ``cur`` (sequences and ``:;``)."""

    __slots__ = ("cur",)
    cur: Proc

    def halt_children(self, cause: str) -> None:
        self.cur.kill(cause)

    def children(self) -> Iterator[Proc]:
        if not self.cur.status:
            yield self.cur

    def replace_child(self, old: Proc, new: Proc) -> None:
        if self.cur is old:
            self.cur = new

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        if not self.cur.status:
            self.cur.waits(out)


class SeqProc(_OneAtATime):
    """``P ; Q`` or ``P : Q``."""

    __slots__ = ("lbinds", "phase")

    def start(self) -> None:
        self.phase = 0
        self.lbinds: Binds = {}
        c: Proc = spawn(self.bp.left, self, self.ports, self.env, self.cx)
        self.cur = c
        if c.status:
            self._handover(c)

    def _handover(self, c: Proc) -> None:
        bp = self.bp
        lb = c.binds
        stop = after_first(bp.op, c.status)
        if stop is not None:
            self.end(stop, dict(lb))
            return
        env = self.env
        if lb and passes_bindings(bp.op):
            env = {**env, **lb}
        self.phase = 1
        keep = bp.keep
        self.lbinds = {n: v for n, v in lb.items() if n in keep} if keep and lb else {}
        r = spawn(bp.right, self, self.ports, env, self.cx)
        self.cur = r
        if r.status:
            self.end(r.status, merge(self.lbinds, r.binds))
        elif not self.lbinds:
            hand_over(self, r)  # tail position: Q stands for the whole from now on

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

    __slots__ = ("acc", "envi", "mark", "phase", "zero")

    def _begin(self) -> None:
        self.envi = self.env
        self.acc: Binds = {}
        self.mark = -1
        self.zero = 0
        self.phase = 0

    def _guard(self) -> bool:
        """One more round: False when it has gone round more than the zero-time limit
        allows since the last step; that round's start then ends abort (recorded as
        an error), as in the analyser, where it is the innermost of the nested
        starts of the defining equation."""
        k = self.cx.k
        if k.steps == self.mark:
            self.zero += 1
            if self.zero > MAX_ZERO_TIME_STARTS:
                k.record_error(self, zero_time_message(f"'{self.bp.op}'"))
                self._round_aborted()
                return False
        else:
            self.mark = k.steps
            self.zero = 1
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

    def _round_aborted(self) -> None:
        raise NotImplementedError


class SyncLoopProc(_Loop):
    """``P :; Q`` = ``P : (Q ; P :; Q)``."""

    __slots__ = ()

    def start(self) -> None:
        self._begin()
        self._run_p()

    def _round_aborted(self) -> None:
        """``P : (Q ; P :; Q)``: the restart ended abort, so the whole does."""
        self.end(ABORT, self.acc, "error")

    def _after_p(self, p: Proc) -> bool:
        """After P ended: True when the loop goes on at once (Q ended at once)."""
        binds = p.binds
        if binds:
            self.acc.update(binds)
        stop = after_first(":", p.status)
        if stop is not None:
            self.end(stop, self.acc)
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
    """``P :: Q`` = ``P : (Q, P :: Q)``: every success of P starts a fresh Q and P.

    Once P has ended otherwise, the whole ends when every copy of Q has ended, as the
    nested networks of the defining equation end (the rule book's network rule applied
    to the parts that ended last, with P's end among those that ended before)."""

    __slots__ = ("p_status", "qs")

    def start(self) -> None:
        self._begin()
        self.qs: dict[Proc, None] = {}
        self.p_status = RUNNING
        self._run_p()

    def _round_aborted(self) -> None:
        """``P : (Q, P :: Q)``: the restart ended abort, as if P had; the copies of Q
        go on, and the whole ends when they have."""
        self.p_status = ABORT
        self._maybe_end([self.cur])

    def _after_p(self, p: Proc) -> bool:
        self.acc = merge(self.acc, p.binds)
        if after_first(":", p.status) is not None:
            self.p_status = p.status
            self._maybe_end([p])
            return False
        if p.binds:
            self.envi = {**self.envi, **p.binds}
        q = spawn(self.bp.right, self, self.ports, self.envi, self.cx)
        if q.status:
            self.acc = merge(self.acc, q.binds)
        else:
            self.qs[q] = None
        return True

    def _maybe_end(self, last: list[Proc]) -> None:
        """End once P has stopped and every Q has ended; ``last``: what ended in this
        step."""
        if self.p_status == RUNNING or self.qs:
            return
        statuses = [self.p_status, *(c.status for c in last if c is not self.cur)]
        ended_now = range(0 if self.cur in last else 1, len(statuses))
        status = concurrent_end("net", statuses, ended_now)
        assert status is not None
        self.end(status, self.acc)

    def children_ended(self, children: list[Proc]) -> None:
        if self.status:
            return
        restart = False
        for c in children:
            if c is self.cur and self.p_status == RUNNING and self.phase == 0:
                restart = self._after_p(c) or restart
            elif c in self.qs:
                del self.qs[c]
                self.acc = merge(self.acc, c.binds)
        if self.status:
            return
        if restart:
            self._run_p()
        else:
            self._maybe_end(children)

    def current_binds(self) -> Binds:
        out = dict(self.acc)
        for q in self.qs:
            out.update(q.current_binds())
        if self.p_status == RUNNING and not self.cur.status:
            out.update(self.cur.current_binds())
        return out

    def children(self) -> Iterator[Proc]:
        if self.p_status == RUNNING and not self.cur.status:
            yield self.cur
        yield from self.qs

    def replace_child(self, old: Proc, new: Proc) -> None:
        if self.cur is old:
            self.cur = new
        elif old in self.qs:
            del self.qs[old]
            self.qs[new] = None

    def halt_children(self, cause: str) -> None:
        if self.p_status == RUNNING:
            self.cur.kill(cause)
        for q in list(self.qs):
            q.kill(cause)

    def waits(self, out: list[tuple[Proc, str]]) -> None:
        if self.p_status == RUNNING and not self.cur.status:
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
        self._started()

    def _setup(self, inner: Ctx) -> None:
        """Hook for scopes (Definition 7)."""

    def _cx(self, i: int, inner: Ctx, ports: dict[str, Slot]) -> Ctx:
        return inner

    def _started(self) -> None:
        self._settle([c for c in self.comps if c.status])

    def _settle(self, ended_now: list[Proc]) -> None:
        if self.status:
            return
        comps = self.comps
        now = {id(c) for c in ended_now}
        status = concurrent_end(self.bp.kind, [c.status for c in comps],
                                [i for i, c in enumerate(comps) if id(c) in now])
        if status is not None:
            self._finish(status)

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

    def children(self) -> Iterator[Proc]:
        return (c for c in self.comps if not c.status)

    def replace_child(self, old: Proc, new: Proc) -> None:
        comps = self.comps
        for i, c in enumerate(comps):
            if c is old:
                comps[i] = new
                return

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
    body on the slots its context gives it, and binds the body's results.

    ``outer`` lists the instances (by id) that this one took the place of: each had
    only this one left to run and nothing to map (a tail call, ``X = ... ; X``), so
    each ends when this one ends, in the same way."""

    __slots__ = ("body", "outer", "params")

    def start(self) -> None:
        bp = self.bp
        k = self.cx.k
        self.outer: list[tuple[int, Proc | None]] = []
        params = begin_instance(self)
        if params is None:
            return
        self.params = params
        env = dict(k.base_env)
        env.update(params)
        if bp.recursive:
            k.zdepth += 1
        try:
            if bp.recursive and k.zdepth > MAX_ZERO_TIME_STARTS:
                k.record_error(self, zero_time_message(f"'{bp.schema}'"))
                self.end(ABORT, {}, "error")
                return
            body = spawn(bp.body, self, self.ports, env, self.cx.with_owner(self.id))
        finally:
            if bp.recursive:
                k.zdepth -= 1
        self.body = body
        if body.status:
            self.end(body.status, self._map(body.binds))
        else:
            self._tail_call(body)

    def _map(self, binds: Binds) -> Binds:
        return {local: binds[d] for d, local in self.bp.result_map if d in binds}

    def _tail_call(self, body: Proc) -> None:
        """If the body is now another instance, and neither maps results, that one
        takes this one's place (keeping this one's id, to end it with it)."""
        if not isinstance(body, InstanceProc) or self.bp.result_map or body.bp.result_map:
            return
        xs = self.cx.xs
        mine: Proc | None = self
        if body.cx.xs is xs and body.bp.schema == self.bp.schema:
            xs.remove(self.bp.schema, self)  # EXISTS still sees one alive: ``body``
            mine = None
        body.outer = [*self.outer, (self.id, mine)]
        self.outer = []
        hand_over(self, body)

    def _end_outer(self, cause: str) -> None:
        outer, self.outer = self.outer, []
        k = self.cx.k
        for pid, proc in reversed(outer):
            if proc is not None:
                proc.status = self.status
                self.cx.xs.remove(proc.bp.schema, proc)
            k.record_end_id(pid, self.status, cause, None)

    def end(self, status: int, binds: Binds, cause: str = "self") -> None:
        if self.status:
            return
        Proc.end(self, status, binds, cause)
        if self.outer:
            self._end_outer(cause)

    def kill(self, cause: str = "killed") -> None:
        if self.status:
            return
        Proc.kill(self, cause)
        if self.outer:
            self._end_outer(cause)

    def children_ended(self, children: list[Proc]) -> None:
        if not self.status:
            self.end(self.body.status, self._map(self.body.binds))

    def child_ended(self, child: Proc) -> None:
        if not self.status:
            self.end(self.body.status, self._map(self.body.binds))

    def children(self) -> Iterator[Proc]:
        if not self.body.status:
            yield self.body

    def replace_child(self, old: Proc, new: Proc) -> None:
        if self.body is old:
            self.body = new
            self._tail_call(new)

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
    creation and make it visible to EXISTS.  From then on its ports are its schema's own
    names (the declared ones), mapped to the slots its context gave it under the names
    the instance uses.  An argument that cannot be evaluated ends the instance abort
    (recorded as an error) and gives None."""
    bp = proc.bp
    k = proc.cx.k
    ports = proc.ports
    proc.ports = {d: ports[a] for d, a in bp.port_map}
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

