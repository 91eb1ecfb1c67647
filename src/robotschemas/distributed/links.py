"""Ports across nodes: a slot's home lends it to a node whose processes wait for it.

Every slot lives on the node that created it (its *home*).  A node that runs an instance
with a port on a slot homed elsewhere has a :class:`Mirror` of it (one per slot and
node), and the home has an :class:`Export` to that node.  A mirror *wants* the slot
while a process of its node waits on it (a reader registered on an input mirror, a
writer on an output mirror), and the home *lends* it to a node that wants it:

* to a node that **reads** it, when it is full: the value travels (``lend``); the home's
  slot holds a :class:`Lent` marker meanwhile, so it stays full for the home's writers;
  the node's reader takes it (a step on that node) and the mirror says ``taken``: the
  home's slot is empty again;
* to a node that **writes** it, when it is empty: the room travels (``room``); the home's
  slot stays empty for the home's readers; the node's writer fills it (a step on that
  node) and the mirror sends the value home (``filled``).

So each process takes its step on its own node, at once and atomically, and a slot never
holds two values.  A mirror that no longer wants the slot gives the lease back
(``unwant``).  A process *at the home* that starts waiting on a lent slot (a port used
on both sides at once) makes the home call the lease back first (``recall``), so it
sees the slot as it is; the home lends only while none of its own processes wait on the
slot.  The node kernel sends the messages (:meth:`LeaseHost.lease_send`,
:meth:`LeaseHost.lease_call`); this module keeps the state.

Examples
--------
>>> str(Lent(3, "bell")), str(AWAY)
('3 (lent to node bell)', '(its room is on another node)')
"""

from __future__ import annotations

from typing import Any, Protocol

from ..expressions import Value, format_value
from ..kernel._core import EMPTY, Slot, Watcher

__all__ = ["AWAY", "Export", "Exports", "LeaseHost", "Lent", "Mirror"]


class LeaseHost(Protocol):
    """What exports and mirrors ask of their node's kernel."""

    lent_room: dict[int, Export]

    def lease_send(self, node: str, kind: str, body: dict[str, Any]) -> None: ...

    def lease_call(self, node: str, kind: str, body: dict[str, Any]) -> dict[str, Any]: ...

    def poke(self, w: Watcher) -> None: ...

    def poke_all(self, ws: list[Any]) -> None: ...


class Lent:
    """At a slot's home: the value of a full slot that a reader on ``node`` holds."""

    __slots__ = ("node", "value")

    def __init__(self, value: Value, node: str) -> None:
        self.value = value
        self.node = node

    def __str__(self) -> str:
        return f"{format_value(self.value)} (lent to node {self.node})"


class _Away:
    __slots__ = ()

    def __str__(self) -> str:
        return "(its room is on another node)"

    __repr__ = __str__


#: at a node: the content of an output mirror that holds no room (its writers wait)
AWAY: Any = _Away()


class _Watched(list[Any]):
    """A slot's list of readers or writers that tells ``owner`` when one comes or goes."""

    __slots__ = ("owner",)

    def __init__(self, owner: Any, items: list[Any]) -> None:
        super().__init__(items)
        self.owner = owner

    def append(self, w: Any) -> None:
        super().append(w)
        self.owner.waiters_changed(w, True)

    def remove(self, w: Any) -> None:
        super().remove(w)
        self.owner.waiters_changed(w, False)


class Export(Watcher):
    """At a slot's home: the slot's lease to one node (``reads``: the node reads it).

    Invariant: ``lent`` is true exactly while the node holds the lease (a value, or
    room); then the home's slot holds a :class:`Lent` value (``reads``), or is empty and
    listed in the host's ``lent_room``.  The home lends only while ``wanted``."""

    __slots__ = ("exports", "idx", "lent", "node", "wanted")

    def __init__(self, exports: Exports, node: str) -> None:
        self.queued = False
        self.exports = exports
        self.idx = exports.idx
        self.node = node
        self.wanted = False
        self.lent = False

    def step(self) -> None:
        ex = self.exports
        if self.lent or not self.wanted or ex.local_demand():
            return
        slot = ex.slot
        host = ex.host
        if ex.reads:
            v = slot.value
            if v is EMPTY or type(v) is Lent:
                return
            slot.value = Lent(v, self.node)
            self.lent = True
            host.lease_send(self.node, "lend", {"i": self.idx, "v": v})
        else:
            if slot.value is not EMPTY or id(slot) in host.lent_room:
                return
            host.lent_room[id(slot)] = self
            self.lent = True
            host.lease_send(self.node, "room", {"i": self.idx})

    def used(self, v: Value | None) -> None:
        """The node used the lease: it took the value (``v`` None) or filled the slot
        with ``v``."""
        if not self.lent:
            return
        self.lent = False
        ex = self.exports
        slot = ex.slot
        if ex.reads:
            slot.value = EMPTY
            ex.host.poke_all(slot.writers)
        else:
            ex.host.lent_room.pop(id(slot), None)
            slot.value = v
            ex.host.poke_all(slot.readers)
        ex.offer()

    def back(self) -> None:
        """The lease comes back unused: the slot is as it was when it was lent."""
        if not self.lent:
            return
        self.lent = False
        ex = self.exports
        slot = ex.slot
        if ex.reads:
            v = slot.value
            if type(v) is Lent:
                slot.value = v.value
            ex.host.poke_all(slot.readers)
        else:
            ex.host.lent_room.pop(id(slot), None)
            ex.host.poke_all(slot.writers)
        ex.offer()


class Exports:
    """At a slot's home: its leases to the nodes that use it, all in one direction
    (``reads``: they read it).  It watches the home's own waiters on the slot: while one
    waits, nothing is lent, and one that comes while the slot is lent calls the lease
    back first."""

    __slots__ = ("by_node", "host", "idx", "reads", "slot")

    def __init__(self, host: LeaseHost, slot: Slot, idx: int, reads: bool) -> None:
        self.host = host
        self.slot = slot
        self.idx = idx
        self.reads = reads
        self.by_node: dict[str, Export] = {}
        if reads:
            slot.readers = _Watched(self, slot.readers)
        else:
            slot.writers = _Watched(self, slot.writers)

    def local_demand(self) -> bool:
        ws = self.slot.readers if self.reads else self.slot.writers
        return any(type(w) is not Export for w in ws)

    def export(self, node: str) -> Export:
        e = self.by_node.get(node)
        if e is None:
            e = self.by_node[node] = Export(self, node)
            (self.slot.readers if self.reads else self.slot.writers).append(e)
        return e

    def drop(self, node: str) -> None:
        e = self.by_node.pop(node, None)
        if e is not None:
            e.back()
            ws = self.slot.readers if self.reads else self.slot.writers
            list.remove(ws, e)

    def offer(self) -> None:
        """Let the exports look again (the slot or the demand changed)."""
        ws = [e for e in self.by_node.values() if e.wanted and not e.lent]
        if ws:
            self.host.poke_all(ws)

    def waiters_changed(self, w: Any, added: bool) -> None:
        if type(w) is Export:
            return
        if added:
            for e in list(self.by_node.values()):
                if e.lent:
                    self.recall(e)
        else:
            self.offer()

    def recall(self, e: Export) -> None:
        """Call the lease back from ``e``'s node, so the home's own waiter sees the slot
        as it is (the node may have used it meanwhile: its answer comes after that)."""
        answer = self.host.lease_call(e.node, "recall", {"i": self.idx})
        if e.lent and answer.get("back"):
            e.back()


class Mirror(Watcher):
    """At a node: its copy of a slot homed on ``home`` (``reads``: its processes read
    it).  The mirror's ``slot`` is what those processes use; this watcher tells the home
    what they want and what they did with the lease.

    Invariant: ``holding`` is true while this node holds the lease; an input mirror's
    slot is empty when it holds none, an output mirror's slot holds :data:`AWAY`;
    ``wants`` is what the home was last told."""

    __slots__ = ("dead", "holding", "home", "host", "idx", "reads", "slot", "users", "wants")

    def __init__(self, host: LeaseHost, home: str, idx: int, reads: bool, name: str) -> None:
        self.queued = False
        self.host = host
        self.home = home
        self.idx = idx
        self.reads = reads
        self.holding = False
        self.wants = False
        self.users = 0  # instances of this node that use the slot
        self.dead = False  # the home was lost
        self.slot = slot = Slot(name)
        if reads:
            slot.writers.append(self)  # poked when a reader here takes the value
            slot.readers = _Watched(self, [])
        else:
            slot.value = AWAY
            slot.readers.append(self)  # poked when a writer here fills the slot
            slot.writers = _Watched(self, [])

    def demand(self) -> bool:
        ws = self.slot.readers if self.reads else self.slot.writers
        return bool(ws) and self.users > 0

    def waiters_changed(self, w: Any, added: bool) -> None:
        self.host.poke(self)

    def flush(self) -> None:
        """Tell the home what a process here did with the lease."""
        slot = self.slot
        if self.reads:
            if self.holding and slot.value is EMPTY:
                self.holding = False
                self.host.lease_send(self.home, "taken", {"i": self.idx})
        else:
            v = slot.value
            if v is not EMPTY and v is not AWAY:
                slot.value = AWAY
                self.holding = False
                self.host.lease_send(self.home, "filled", {"i": self.idx, "v": v})

    def step(self) -> None:
        if self.dead:
            return
        self.flush()
        want = self.demand()
        if want == self.wants:
            return
        self.wants = want
        body = {"i": self.idx, "reads": self.reads}
        if want:
            self.host.lease_send(self.home, "want", body)
        else:
            body.update(self.give_back())
            self.host.lease_send(self.home, "unwant", body)

    def give_back(self) -> dict[str, Any]:
        """Give the lease back (what the answer says: ``back``, and the value)."""
        if not self.holding:
            return {}
        self.holding = False
        slot = self.slot
        if self.reads:
            out = {"back": True, "v": slot.value}
            slot.value = EMPTY
            return out
        slot.value = AWAY
        return {"back": True}

    def lend(self, v: Value) -> bool:
        """The home lent the value ``v`` (False: not wanted any more, give it back)."""
        if not self.reads or self.holding or self.dead or not self.demand():
            return False
        self.slot.value = v
        self.holding = True
        self.host.poke_all(self.slot.readers)
        return True

    def room(self) -> bool:
        """The home lent the room of its empty slot (False: give it back)."""
        if self.reads or self.holding or self.dead or not self.demand():
            return False
        self.slot.value = EMPTY
        self.holding = True
        self.host.poke_all(self.slot.writers)
        return True

    def recall(self) -> dict[str, Any]:
        """The home calls the lease back (its own process waits on the slot)."""
        self.flush()
        self.wants = False  # the home forgets it: it is told again when still wanted
        out = self.give_back()
        if self.demand():
            self.host.poke(self)
        return out
