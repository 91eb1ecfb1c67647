"""The kernel of one node of a distributed run: the single-process kernel plus messages.

A :class:`NodeKernel` is a :class:`~robotschemas.kernel._kernel.Kernel` (the same
processes, settle order and recording) that also

* serves the messages of the other nodes (:meth:`NodeKernel.serve`): creations, kills,
  ends and stuck reports of placed instances (``remote.py``), leases of slots
  (``links.py``), the token and the ticks of virtual time (``barrier.py``);
* keeps what the whole run shares as one thread of control in virtual time: instance ids
  and the step count travel with every message (``c``), and so does the clock (``vt``);
  in real time each node numbers its instances in its own residue class (``id = index +
  k * nodes``) and counts its own steps;
* sends the trace events it records along with every message it sends (a worker's
  events reach the coordinator in order, through the calls; the coordinator splices
  them into its own record where they come).

The coordinator (node ``main``) holds the plan's root; a worker node runs only the
instances placed on it (``Adopted`` roots), for their holders.
"""

from __future__ import annotations

import contextlib
import math
import random
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from ..errors import RSError
from ..kernel._core import Proc, Slot
from ..kernel._kernel import Kernel
from ..kernel._plan import Plan
from ..kernel._trace import event_dict, unflatten
from ..kernel.api import SchemaSet
from .barrier import LATER, TimeKeeping, attach_barrier
from .links import Exports, Lent, Mirror
from .placement import COORDINATOR, NodePlacement
from .remote import Adopted, Holding, RemoteProc
from .transport import Message, PeerLost, Transport

__all__ = ["NodeKernel"]
#: how often a real-time worker sends its events to the coordinator (seconds)
EVENT_PERIOD = 0.05


class NodeKernel(Holding, TimeKeeping, Kernel):
    """One node of a distributed run (see the module doc)."""

    def __init__(self, plan: Plan, schemas: SchemaSet, *, node: str, net: Transport,
                 placement: NodePlacement, nodes: Sequence[str], epoch: float = 0.0,
                 **options: Any) -> None:
        super().__init__(plan, schemas, **options)
        self.node = node
        self.net = net
        net.serve = self.serve
        self.placement = placement
        self.nodes = list(nodes)  # every node of the run, the coordinator first
        self.coord = node == COORDINATOR
        self.sync = not self.realtime  # virtual time: every message is a call
        self.epoch = epoch  # real time: the coordinator's wall-clock start
        index = self.nodes.index(node) + 1
        self.stride = 1 if self.sync else len(self.nodes)
        if self.stride > 1:
            self.next_id = index - self.stride
        if not self.coord:
            self.rng = random.Random(f"{self.seed}:{node}")
            self.max_events = None  # the coordinator counts the run's events
        self.remote: dict[int, RemoteProc] = {}
        self.adopted: dict[int, Adopted] = {}
        self.adopting: tuple[Adopted, int] | None = None
        self.slots: dict[int, Slot] = {}
        self.slot_index: dict[int, int] = {}  # id(slot) -> index, for slots lent out
        self.exports: dict[int, Exports] = {}
        self.mirrors: dict[tuple[str, int], Mirror] = {}
        self.mirror_of: dict[int, Mirror] = {}  # id(mirror slot) -> mirror
        self.lent_room: dict[int, Any] = {}
        self.outbox: list[dict[str, Any]] = []  # a worker's events not sent yet
        self.splices: list[tuple[int, list[dict[str, Any]]]] = []  # the coordinator's
        self.open_kills: dict[int, str] = {}  # id(victims) -> ref, for kills sent open
        self._refs = 0
        self.losses: list[str] = []
        self.gone: set[str] = set()
        self.coordinator_lost = False
        self.seq = 0
        #: what the coordinator knows of each node: [seq, busy, next time, next tick,
        #: deepest pending depth, scopes touched]
        self.board: dict[str, list[Any]] = {}
        self.run_call: Message | None = None  # the token's run, answered at quiescence
        self.finish_call: Message | None = None
        self.remote_events = 0
        self.epoch_due = self.coord and self.realtime

    # ------------------------------------------------------------ running
    async def _main(self) -> None:
        loop = self.loop
        loop.add_reader(self.net.rfd, self._on_pipe)
        attach_barrier(self)
        try:
            if self.coord:
                await super()._main()
            else:
                await self._worker_main()
        finally:
            loop.remove_reader(self.net.rfd)

    async def _worker_main(self) -> None:
        loop = self.loop
        if self.realtime:
            self.on_epoch(["epoch", 0, COORDINATOR, {"epoch": self.epoch}, []])
            self.clock.tick_limit = 0
            loop.call_later(EVENT_PERIOD, self._send_events)
        else:
            self.clock.t0 = loop.time()
        self.start_world(f" on node {self.node}")
        self.clock.host = self
        await self.done
        await self._end_tasks()

    def on_epoch(self, msg: Message) -> dict[str, Any]:
        """Real time: count time from the coordinator's start."""
        self.epoch = msg[3]["epoch"]
        self.clock.t0 = self.loop.time() - (time.time() - self.epoch)
        return {}

    def stop_worker(self) -> None:
        """The run is over for this worker (finished, or its coordinator lost)."""
        if self.finished:
            return
        for adopted in list(self.adopted.values()):
            if adopted.proc is not None and not adopted.proc.status:
                adopted.proc.kill("stopped")
        self.finished = True
        if not self.done.done():
            self.done.set_result(None)

    # ------------------------------------------------------------ messages
    def _on_pipe(self) -> None:
        """The loop's reader of the inbox (messages that come while the loop runs).

        In virtual time a worker that does not hold the token (no ``run`` call to
        answer) must not run its loop: what the messages made ready waits for the
        token, so the worker goes on serving messages in its barrier's idle loop until
        the token comes (else its steps would race with the token holder's)."""
        self.net.drain_pipe()
        inbox = self.net.inbox
        while not inbox.empty():
            msg = inbox.get_nowait()
            self.net.note_liveliness(msg)
            self.serve(msg)
        barrier = self.clock.barrier
        if (self.sync and not self.coord and self.run_call is None and not self.finished
                and barrier is not None):
            barrier.idle()

    def serve(self, msg: Message) -> None:
        kind = msg[0]
        if kind in ("alive", "lost"):
            if kind == "lost":
                self.note_loss(msg[2], "was lost")
            return
        if kind == "reply":
            return  # the answer to a call that gave up waiting
        self.absorb(msg)
        handler = getattr(self, f"on_{kind}", None)
        if handler is None:
            return
        if self.losses and not self.coord and kind != "finish":
            self.handle_losses()
        out = handler(msg)
        if msg[1] and out is not LATER:
            self.answer(msg, out or {})

    def answer(self, msg: Message, body: dict[str, Any]) -> None:
        self.stamp(body, True)
        self.net.reply(msg, body, self.take_events())

    def stamp(self, body: dict[str, Any], board: bool = False) -> None:
        """What travels with every message: the shared counters and the clock (virtual
        time) and, in answers, what this node knows of every node's state."""
        if self.epoch_due:
            self.announce_epoch()
        if self.sync:
            body["c"] = [self.next_id, self.steps]
            body["vt"] = self.loop.time()
        if board:
            self.board[self.node] = self.status_entry()
            body["st"] = self.board

    def absorb(self, msg: Message) -> None:
        """Take in what travels with a message: events, counters, clock, states."""
        if msg[4]:
            self.receive_events(msg[4])
        body = msg[3]
        if self.sync:
            c = body.get("c")
            if c is not None:
                self.next_id, self.steps = c
            vt = body.get("vt")
            if vt is not None:
                self.set_time(vt)
        st = body.get("st")
        if st:
            for n, entry in st.items():
                if n != self.node and (n not in self.board or entry[0] > self.board[n][0]):
                    self.board[n] = entry

    def set_time(self, vt: float) -> None:
        loop: Any = self.loop
        if vt > loop.vtime:
            loop.vtime = vt
            self.clock.last_tick = max(self.clock.last_tick, math.floor(vt))
            self.steps_mark = self.steps

    def call(self, dest: str, kind: str, body: dict[str, Any]) -> dict[str, Any]:
        """Call node ``dest`` and wait for its answer (serving the others meanwhile).

        Raises :class:`PeerLost` if ``dest`` is lost or does not answer in time (and then
        notes the loss, handled at this node's next safe point)."""
        self.stamp(body)
        try:
            msg = self.net.call(dest, kind, body, self.take_events())
        except PeerLost as e:
            self.note_loss(e.node, e.why)
            raise
        self.absorb(msg)
        return msg[3]  # type: ignore[no-any-return]

    def notify(self, dest: str, kind: str, body: dict[str, Any]) -> None:
        """A message that needs no answer: a call in virtual time (the one thread of
        control goes there and back), a plain message in real time."""
        if self.sync:
            self.call(dest, kind, body)
        else:
            if self.epoch_due:
                self.announce_epoch()
            self.net.send(dest, kind, body, 0, self.take_events())

    def announce_epoch(self) -> None:
        """Real time, the coordinator, before its first message of the run: the
        wall-clock instant its time 0 is (every node counts time from it)."""
        self.epoch_due = False
        self.epoch = time.time() - (self.loop.time() - self.clock.t0)
        for n in self.live_workers():
            self.net.send(n, "epoch", {"epoch": self.epoch})

    def status_entry(self) -> list[Any]:
        loop: Any = self.loop
        nxt = loop.next_timer() if self.sync else None
        busy = bool(self.jobs) or loop.ready_count() > 0 or (
            nxt is not None and nxt <= loop.vtime)
        self.seq += 1
        return [self.seq, busy, nxt, self.clock.next_tick(), self.settle_rank(),
                bool(self.touched)]

    def settle_rank(self) -> int:
        """How deep the deepest waiting end, normalisation or decision lies, counted in
        half levels: an instance run here for a holder ranks half a level deeper than
        its depth, since its end becomes its holder's at that depth (-1: none)."""
        best = -1
        for p in (*self.pending, *self.dirty, *self.deferred):
            r = 2 * p.depth + (1 if type(getattr(p, "parent", None)) is Adopted else 0)
            if r > best:
                best = r
        return best

    # -------------------------------------------------------------- events
    def take_events(self) -> list[dict[str, Any]]:
        """A worker's events since its last message (the coordinator keeps its own)."""
        if self.coord:
            return []
        self._convert()
        out, self.outbox = self.outbox, []
        return out

    def _convert(self) -> None:
        flat = self.trace
        if not flat:
            return
        open_lists = {id(v): v for v in self._victims}
        for raw in unflatten(flat):
            e = event_dict(raw)
            e["node"] = self.node
            if raw[0] == "kill" and id(raw[4]) in open_lists:
                self._refs += 1
                ref = f"{self.node}:{self._refs}"
                e["_ref"] = ref
                self.open_kills[id(raw[4])] = ref
            self.outbox.append(e)
        flat.clear()
        self._counted = (0, 0)

    def receive_events(self, events: list[dict[str, Any]]) -> None:
        self.remote_events += len(events)
        if self.coord:
            self.splices.append((len(self.trace), events))
        else:
            self._convert()  # this node's own events came first
            self.outbox.extend(events)

    @contextmanager
    def killing(self, proc: Proc, op: str) -> Iterator[None]:
        with super().killing(proc, op):
            victims = self._victims[-1]
            yield
        ref = self.open_kills.pop(id(victims), None)
        if ref is not None:  # the kill event left with a message: its victims follow
            self.outbox.append({"kind": "_patch", "ref": ref, "victims": list(victims)})

    def _send_events(self) -> None:
        """Real time: a worker sends its events every :data:`EVENT_PERIOD`."""
        if self.finished:
            return
        events = self.take_events()
        if events:
            self.net.send(COORDINATOR, "events", {}, 0, events)
        self.loop.call_later(EVENT_PERIOD, self._send_events)

    def on_events(self, msg: Message) -> dict[str, Any]:
        return {}  # the events were taken in by ``absorb``

    def events_so_far(self) -> int:
        return super().events_so_far() + self.remote_events

    # ----------------------------------------------------------- recording
    def record_create(self, proc: Proc, name: str, label: Any, site: int,
                      args: Any = None) -> None:
        a = self.adopting
        if a is not None and proc.parent is a[0]:
            proc.id = a[1]  # the holder recorded its creation
            self.adopting = None
            return
        if self.stride > 1:
            self.next_id += self.stride - 1
        super().record_create(proc, name, label, site, args)

    def record_end_id(self, pid: int, status: int, cause: str, binds: Any) -> None:
        adopted = self.adopted.get(pid)
        if adopted is not None:
            adopted.cause = cause  # the holder records its end
            return
        super().record_end_id(pid, status, cause, binds)

    # ------------------------------------------------------------- slots
    def slot_id(self, slot: Slot) -> tuple[str, int]:
        """The run-wide name of ``slot``: its home and its index there."""
        m = self.mirror_of.get(id(slot))
        if m is not None:
            return m.home, m.idx
        idx = self.slot_index.get(id(slot))
        if idx is None:
            idx = self.slot_index[id(slot)] = len(self.slots)
            self.slots[idx] = slot
        return self.node, idx

    def mirror(self, home: str, idx: int, reads: bool, name: str) -> Mirror | Slot:
        """The slot an instance run here uses for the port ``(home, idx)``."""
        if home == self.node:
            return self.slots[idx]
        m = self.mirrors.get((home, idx))
        if m is None:
            m = self.mirrors[(home, idx)] = Mirror(self, home, idx, reads, name)
            self.mirror_of[id(m.slot)] = m
            if home in self.gone:
                m.dead = True
        m.users += 1
        return m

    def release_mirrors(self, adopted: Adopted) -> None:
        for m in adopted.mirrors:
            m.users -= 1
            if m.users or m.dead:
                continue
            m.flush()
            body = {"i": m.idx, "reads": m.reads, **m.give_back()}
            m.dead = True
            self.mirrors.pop((m.home, m.idx), None)
            self.mirror_of.pop(id(m.slot), None)
            self.lease_send(m.home, "bye", body)
        adopted.mirrors = []

    def lease_send(self, node: str, kind: str, body: dict[str, Any]) -> None:
        if node in self.gone:
            return
        with contextlib.suppress(PeerLost):  # handled at the next safe point
            self.notify(node, kind, body)

    def lease_call(self, node: str, kind: str, body: dict[str, Any]) -> dict[str, Any]:
        if node in self.gone:
            return {}
        try:
            return self.call(node, kind, body)
        except PeerLost:
            return {}

    def _exports(self, idx: int, reads: bool) -> Exports:
        ex = self.exports.get(idx)
        if ex is None:
            ex = self.exports[idx] = Exports(self, self.slots[idx], idx, reads)
        return ex

    def on_want(self, msg: Message) -> dict[str, Any]:
        body = msg[3]
        e = self._exports(body["i"], body["reads"]).export(msg[2])
        e.wanted = True
        self.poke(e)
        return {}

    def on_unwant(self, msg: Message) -> dict[str, Any]:
        body = msg[3]
        ex = self.exports.get(body["i"])
        if ex is not None and msg[2] in ex.by_node:
            e = ex.by_node[msg[2]]
            e.wanted = False
            if body.get("back"):
                e.back()
        return {}

    def on_bye(self, msg: Message) -> dict[str, Any]:
        self.on_unwant(msg)
        ex = self.exports.get(msg[3]["i"])
        if ex is not None:
            ex.drop(msg[2])
        return {}

    def on_taken(self, msg: Message) -> dict[str, Any]:
        ex = self.exports.get(msg[3]["i"])
        if ex is not None and msg[2] in ex.by_node:
            ex.by_node[msg[2]].used(None)
        return {}

    def on_filled(self, msg: Message) -> dict[str, Any]:
        ex = self.exports.get(msg[3]["i"])
        if ex is not None and msg[2] in ex.by_node:
            ex.by_node[msg[2]].used(msg[3]["v"])
        return {}

    def _mirror_for(self, msg: Message) -> Mirror | None:
        return self.mirrors.get((msg[2], msg[3]["i"]))

    def on_lend(self, msg: Message) -> dict[str, Any]:
        m = self._mirror_for(msg)
        v = msg[3]["v"]
        if m is None or not m.lend(v):
            self.lease_send(msg[2], "unwant", {"i": msg[3]["i"], "back": True, "v": v})
        return {}

    def on_room(self, msg: Message) -> dict[str, Any]:
        m = self._mirror_for(msg)
        if m is None or not m.room():
            self.lease_send(msg[2], "unwant", {"i": msg[3]["i"], "back": True})
        return {}

    def on_recall(self, msg: Message) -> dict[str, Any]:
        m = self._mirror_for(msg)
        return m.recall() if m is not None else {}

    def take(self, slot: Slot, proc: Proc, port: str) -> Any:
        v = slot.value
        if type(v) is Lent:  # a value read here while it is lent (ctx.poll): call it back
            ex = self.exports.get(self.slot_index.get(id(slot), -1))
            if ex is not None:
                for e in list(ex.by_node.values()):
                    if e.lent:
                        ex.recall(e)
            if type(slot.value) is Lent or slot.value is v:
                raise RSError(f"port {port} was read on node {v.node} at the same moment")
        return super().take(slot, proc, port)

    # -------------------------------------------------------------- losses
    def note_loss(self, node: str, why: str) -> None:
        if node in self.gone or node == self.node:
            return
        self.gone.add(node)
        self.net.lost.add(node)
        if node == COORDINATOR:
            self.coordinator_lost = True
        self.losses.append(node)
        if not self.sync and not self.finished:
            self.loop.call_soon(self.handle_losses)

    def handle_losses(self) -> None:
        """Every node lost since the last safe point: its instances end abort, the slots
        lent to it come back, the instances it held here end."""
        while self.losses:
            node = self.losses.pop(0)
            if node == COORDINATOR and not self.coord:
                self.stop_worker()
                return
            for proc in [p for p in self.remote.values() if p.bp.node == node]:
                self.remote_lost(proc, PeerLost(node, "was lost"))
            for ex in self.exports.values():
                ex.drop(node)
            for (home, _), m in self.mirrors.items():
                if home == node:
                    m.dead = True
            self.holder_lost(node)
            self.board.pop(node, None)
        if (self.pending or self.dirty) and self.floor is None and not self.finished:
            self.settle()

    def live_workers(self) -> list[str]:
        return [n for n in self.nodes if n != COORDINATOR and n not in self.gone]
